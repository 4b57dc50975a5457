# plant_map: a 30 m x 20 m hall drawn by scripts/gen_plant_map.py for vpf
# (not a recording); licence: Apache-2.0, as the rest of vpf.
image: plant_map.pgm
resolution: 0.05
origin: [-1, -1, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
