#!/usr/bin/env python3
# SPDX-FileCopyrightText: 2026 The vpf authors
# SPDX-License-Identifier: Apache-2.0
"""Writes a family of broken and extreme scenario files for the red-team test (issue #16).

Usage: scripts/gen_hostile_scenarios.py SCENARIO_DIR OUT_DIR [--count N]

Every file is a mutation of a shipped scenario (the small ones; warehouse_1000 is too large
to mutate usefully): one leaf value replaced by an extreme or wrong one (zero, negative,
tiny, huge, NaN, inf, the int64 limits, a wrong type), a table or key removed or duplicated,
degenerate and minute shapes, crowds of robots, extreme worlds and periods, and plain text
damage (a file cut short, a byte flipped). tests/app/hostile_scenarios_test.sh runs each with
`vpfsim --seeds 0 --jobs 1 --no-trajectories` under `ulimit -v 3000000` and a 60 s limit:
every file must either be refused with exit 2 and `file.toml:line:col`, or run its seed to an
outcome with no negative time. Deterministic: the same arguments write the same files.
"""
import math
import random
import sys
import tomllib
from pathlib import Path

BASES = ["narrow_passage", "clutter", "transfer_1", "dynamic_obstacle", "u_trap", "wall"]

# what replaces one leaf value
EXTREMES = [0, -1, 1e-17, 1e-9, 1e308, -1e308, 9223372036854775807, -9223372036854775808,
            1e6, float("nan"), float("inf"), float("-inf"), "x", "", True, [], [0], [1e300, 1e300],
            {"a": 1}]


def fmt_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, list):
        return "[" + ", ".join(fmt_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {fmt_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(type(v))


def dump(doc):
    """TOML text of `doc`: top-level scalars, then tables, then arrays of tables."""
    out = []
    tables, arrays = [], []
    for k, v in doc.items():
        if isinstance(v, dict):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((k, v))
        else:
            out.append(f"{k} = {fmt_value(v)}")
    for k, v in tables:
        out.append(f"\n[{k}]")
        out.extend(f"{kk} = {fmt_value(vv)}" for kk, vv in v.items())
    for k, items in arrays:
        for item in items:
            out.append(f"\n[[{k}]]")
            out.extend(f"{kk} = {fmt_value(vv)}" for kk, vv in item.items())
    return "\n".join(out) + "\n"


def leaves(doc, path=()):
    """Paths of every scalar or inline value (into tables and arrays of tables)."""
    for k, v in doc.items():
        if isinstance(v, dict) and path == ():
            yield from leaves(v, path + (k,))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for i, item in enumerate(v):
                yield from leaves(item, path + (k, i))
        else:
            yield path + (k,)


def get_parent(doc, path):
    node = doc
    for p in path[:-1]:
        node = node[p]
    return node


def copy(doc):
    return tomllib.loads(dump(doc))


def robot(name, x, y, goal=None):
    r = {"name": name, "role": "single", "start": {"x": x, "y": y, "theta_deg": 0}}
    if goal is not None:
        r["goal"] = goal
    return r


def structural(base, rng):
    """Named whole-scenario extremes."""
    out = []
    doc = copy(base)
    for table in ["run", "world", "termination", "sensor", "randomization", "robots"]:
        d = copy(base)
        if table in d:
            del d[table]
            out.append((f"no_{table}", dump(d)))
    d = copy(base)
    d["robots"] = []
    out.append(("zero_robots", dump(d)))
    d = copy(base)
    d["robots"] = [robot(f"R{i}", 1.0, 1.0, [2.0, 1.0]) for i in range(3)]
    out.append(("robots_on_one_spot", dump(d)))
    d = copy(base)
    d["world"] = {"min": [0, 0], "max": [1e9, 1e9]}
    out.append(("world_1e9_m", dump(d)))
    d = copy(base)
    d["world"] = {"min": [0, 0], "max": [0.01, 0.01]}
    out.append(("world_1_cm", dump(d)))
    d = copy(base)
    d["world"] = {"min": [5, 5], "max": [0, 0]}
    out.append(("world_inverted", dump(d)))
    d = copy(base)
    d["world"] = {"min": [1e7, 1e7], "max": [1e7 + 10, 1e7 + 5]}
    out.append(("world_far_from_origin", dump(d)))
    for period, t_max in [(1e-17, 200), (1e-6, 200), (1e-4, 1e4), (1.0, 1e7), (0.1, 1e9)]:
        d = copy(base)
        d.setdefault("run", {})["control_period"] = period
        d.setdefault("termination", {})["t_max"] = t_max
        out.append((f"period_{period}_tmax_{t_max}", dump(d)))
    for n in [200, 5000, 100000]:
        d = copy(base)
        side = int(math.sqrt(n)) + 1
        d["world"] = {"min": [0, 0], "max": [side * 2.0 + 4, side * 2.0 + 4]}
        d["robots"] = [robot(f"R{i}", 2 + 2.0 * (i % side), 2 + 2.0 * (i // side),
                             [2.5 + 2.0 * (i % side), 2 + 2.0 * (i // side)]) for i in range(n)]
        d.pop("stations", None)
        d.pop("obstacles", None)
        d.pop("events", None)
        out.append((f"crowd_{n}", dump(d)))
    shapes = [
        ("sliver", {"name": "s", "shape": "polygon",
                    "points": [[5.0, 3.5], [7.0, 3.5], [6.0, 3.5000001]]}),
        ("octagon_2cm", {"name": "o", "shape": "polygon",
                         "points": [[5 + 0.01 * math.cos(k * math.pi / 4),
                                     3 + 0.01 * math.sin(k * math.pi / 4)] for k in range(8)]}),
        ("circle_1mm", {"name": "c", "shape": "circle", "center": [5, 3], "radius": 0.001}),
        ("circle_huge", {"name": "c", "shape": "circle", "center": [5, 3], "radius": 1e12}),
        ("box_1mm", {"name": "b", "shape": "box", "min": [5, 3], "max": [5.001, 3.001]}),
        ("segment_1mm", {"name": "g", "shape": "segment", "points": [[5, 3], [5.001, 3]]}),
        ("segment_zero", {"name": "g", "shape": "segment", "points": [[5, 3], [5, 3]]}),
        ("polygon_far", {"name": "p", "shape": "polygon",
                         "points": [[1e30, 0], [1e30 + 1, 0], [1e30, 1]]}),
        ("polygon_collinear", {"name": "p", "shape": "polygon",
                               "points": [[5, 3], [6, 3], [7, 3], [6, 4]]}),
        ("polygon_clockwise", {"name": "p", "shape": "polygon",
                               "points": [[5, 3], [5, 4], [6, 4], [6, 3]]}),
        ("polygon_nine", {"name": "p", "shape": "polygon",
                          "points": [[5 + math.cos(k * 2 * math.pi / 9),
                                      3 + math.sin(k * 2 * math.pi / 9)] for k in range(9)]}),
    ]
    for name, shape in shapes:
        d = copy(base)
        d["obstacles"] = [shape]
        out.append((f"shape_{name}", dump(d)))
    return out


def text_damage(text, rng, n):
    out = []
    data = text.encode()
    for k in range(n):
        cut = rng.randrange(1, len(data))
        out.append((f"cut_{k}", data[:cut]))
        pos = rng.randrange(len(data))
        flipped = bytearray(data)
        flipped[pos] = rng.choice([0x00, 0x22, 0x5b, 0x5d, 0x3d, 0x0a, 0xff, 0x7b, 0x23])
        out.append((f"flip_{k}", bytes(flipped)))
    return out


def main():
    args = sys.argv[1:]
    count = 400
    if "--count" in args:
        i = args.index("--count")
        count = int(args[i + 1])
        del args[i:i + 2]
    if len(args) != 2:
        sys.exit(__doc__)
    src, dest = Path(args[0]), Path(args[1])
    dest.mkdir(parents=True, exist_ok=True)
    rng = random.Random(16)
    files = []
    for name in BASES:
        text = (src / f"{name}.toml").read_text()
        base = tomllib.loads(text)
        for tag, body in structural(base, rng):
            files.append((f"{name}__{tag}", body.encode()))
        for tag, body in text_damage(text, rng, 4):
            files.append((f"{name}__{tag}", body))
        paths = list(leaves(base))
        for k in range(len(paths) * 2):
            path = rng.choice(paths)
            value = rng.choice(EXTREMES)
            d = copy(base)
            get_parent(d, path)[path[-1]] = value
            tag = "_".join(str(p) for p in path) + f"__{k}"
            files.append((f"{name}__set_{tag}", dump(d).encode()))
        for k in range(4):  # a key removed
            path = rng.choice(paths)
            d = copy(base)
            del get_parent(d, path)[path[-1]]
            files.append((f"{name}__del_{'_'.join(str(p) for p in path)}_{k}", dump(d).encode()))
    # the named extremes, then a sample of the value mutations, up to `count` files
    named = [f for f in files if "__set_" not in f[0]]
    sets = [f for f in files if "__set_" in f[0]]
    rng.shuffle(sets)
    if count <= len(named):  # a smaller family (the fast suite): half of each kind
        chosen = rng.sample(named, count // 2) + sets[:count - count // 2]
    else:
        chosen = named + sets[:count - len(named)]
    for old in dest.glob("*.toml"):
        old.unlink()
    for stem, body in sorted(chosen):
        safe = "".join(c if c.isalnum() or c in "._-" else "_" for c in stem)
        (dest / f"{safe}.toml").write_bytes(body)
    print(f"{len(chosen)} scenarios in {dest}")


if __name__ == "__main__":
    main()
