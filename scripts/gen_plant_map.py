#!/usr/bin/env python3
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""Draws the hall of data/scenarios/plant_map.toml as a ROS map_server map (issue #22).

Writes data/scenarios/maps/plant_map.pgm (P5, 0.05 m per pixel) and plant_map.yaml. The map
is drawn here by hand, not recorded: it is part of vpf, under the project's licence
(Apache-2.0). It looks like a SLAM map: unknown (grey 205) outside the walls, free (254)
inside, occupied (0) walls, pillars, racks, machines, a round tank and a chamfered corner,
and a few one-pixel specks along the walls (lidar noise).

    python3 scripts/gen_plant_map.py     # rewrite both files (deterministic)
"""
import math
import os

RES = 0.05                 # m per pixel
ORIGIN = (-1.0, -1.0)      # world position of the lower-left pixel's corner
W, H = 640, 440            # 32 m x 22 m; the hall's walls span [0, 30] x [0, 20]
UNKNOWN, FREE, OCC = 205, 254, 0

img = [[UNKNOWN] * W for _ in range(H)]  # img[row][col], row 0 = top


def px(x, y):
    """World point -> (col, row) of the pixel that holds it."""
    return int(math.floor((x - ORIGIN[0]) / RES)), H - 1 - int(math.floor((y - ORIGIN[1]) / RES))


def fill(x0, y0, x1, y1, v):
    """Every pixel whose centre lies in [x0, x1] x [y0, y1] (world, metres)."""
    for row in range(H):
        cy = ORIGIN[1] + (H - 1 - row + 0.5) * RES
        if not (y0 <= cy <= y1):
            continue
        for col in range(W):
            cx = ORIGIN[0] + (col + 0.5) * RES
            if x0 <= cx <= x1:
                img[row][col] = v


def fill_if(pred, v):
    for row in range(H):
        cy = ORIGIN[1] + (H - 1 - row + 0.5) * RES
        for col in range(W):
            cx = ORIGIN[0] + (col + 0.5) * RES
            if pred(cx, cy):
                img[row][col] = v


# the hall floor, then its outer walls (0.25 m)
fill(0.0, 0.0, 30.0, 20.0, FREE)
fill(0.0, 0.0, 30.0, 0.25, OCC)
fill(0.0, 19.75, 30.0, 20.0, OCC)
fill(0.0, 0.0, 0.25, 20.0, OCC)
fill(29.75, 0.0, 30.0, 20.0, OCC)
# the partition between the dock area (west) and the production hall (east): 0.3 m thick at
# x = 12, with two 3.5 m doors
fill(11.85, 0.0, 12.15, 3.5, OCC)
fill(11.85, 7.0, 12.15, 12.5, OCC)
fill(11.85, 16.0, 12.15, 20.0, OCC)
# dock area: a storage rack along the north wall and one free-standing rack
fill(2.0, 17.0, 9.0, 18.2, OCC)
fill(4.0, 11.5, 9.0, 12.5, OCC)
# production hall: pillars (0.5 m) on a 6 m grid
for x in (18.0, 24.0):
    for y in (5.0, 15.0):
        fill(x - 0.25, y - 0.25, x + 0.25, y + 0.25, OCC)
# a machine block in the middle of the hall
fill(19.5, 8.5, 22.5, 11.5, OCC)
# a round tank (r = 1 m) and a chamfered north-east corner
fill_if(lambda x, y: (x - 27.5) ** 2 + (y - 10.0) ** 2 <= 1.0, OCC)
fill_if(lambda x, y: x + y >= 47.0 and x <= 30 and y <= 20, OCC)
# lidar specks: single occupied pixels against the walls
for x, y in ((5.0, 0.27), (14.3, 19.73), (29.73, 6.1), (0.27, 9.4), (12.17, 10.0)):
    c, r = px(x, y)
    img[r][c] = OCC

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "..", "data", "scenarios", "maps")
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "plant_map.pgm"), "wb") as f:
    f.write(b"P5\n# plant_map: drawn by scripts/gen_plant_map.py (vpf, Apache-2.0)\n")
    f.write(b"%d %d\n255\n" % (W, H))
    f.write(bytes(v for row in img for v in row))
with open(os.path.join(out, "plant_map.yaml"), "w") as f:
    f.write("# plant_map: a 30 m x 20 m hall drawn by scripts/gen_plant_map.py for vpf\n")
    f.write("# (not a recording); licence: Apache-2.0, as the rest of vpf.\n")
    f.write("image: plant_map.pgm\n")
    f.write("resolution: %g\n" % RES)
    f.write("origin: [%g, %g, 0.0]\n" % ORIGIN)
    f.write("negate: 0\n")
    f.write("occupied_thresh: 0.65\n")
    f.write("free_thresh: 0.196\n")
    f.write("mode: trinary\n")
