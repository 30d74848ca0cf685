#!/usr/bin/env python3
"""Writes the shipped maps in maps/ (native acotc JSON). Run from the repository root.

The maps are data: this script documents how they were made and re-creates them exactly.
"""
import json, random

W = H = 50


def save(name, grid, start=(2, 2), target=(48, 48), radius=0.0, cell_cm=4.0):
    rows = ["".join("@" if grid[y][x] else "." for x in range(len(grid[0]))) for y in range(len(grid))]
    doc = {"format": "acotc-map", "version": 1, "name": name, "width": len(grid[0]), "height": len(grid),
           "cell_size_cm": cell_cm, "robot_radius": radius, "start": list(start), "target": list(target),
           "rows": rows}
    with open(f"maps/{name}.json", "w") as f:
        f.write(json.dumps(doc, indent=2) + "\n")


def empty():
    return [[False] * W for _ in range(H)]


def rect(g, x0, y0, x1, y1):
    for y in range(y0, y1 + 1):
        for x in range(x0, x1 + 1):
            g[y][x] = True


# Experiments 1 and 2: free space.
save("free50", empty())

# Experiment 3: a cluttered workspace in the spirit of the paper's Fig. 1.
g = empty()
for r in [(8, 5, 11, 24), (16, 0, 19, 12), (4, 30, 22, 33), (26, 9, 44, 12), (29, 18, 32, 42),
          (37, 24, 47, 27), (16, 39, 25, 49), (39, 33, 42, 45), (22, 18, 25, 25), (12, 40, 13, 44),
          (44, 2, 46, 6), (3, 40, 7, 43)]:
    rect(g, *r)
save("cluttered50", g)

# Fig. 12(b): obstacles placed with more randomness (2x2 blocks, seeded).
rnd = random.Random(12)
g = empty()
for _ in range(150):
    x, y = rnd.randrange(0, W - 1), rnd.randrange(0, H - 1)
    if abs(x - 2) + abs(y - 2) > 4 and abs(x - 48) + abs(y - 48) > 4:
        rect(g, x, y, x + 1, y + 1)
save("random50", g)

# A wall with one gap of a single cell: a point robot passes, a robot of radius >= 1 does not.
g = empty()
rect(g, 24, 0, 25, 49)
g[30][24] = g[30][25] = False
save("narrow_gap50", g)

# The target is walled in: no route for any robot.
g = empty()
rect(g, 42, 42, 49, 42)
rect(g, 42, 42, 42, 49)
save("unreachable50", g)

# Mode II under drift: worlds driven with free50 planned (every obstacle hidden).
# Rooms: walls at x = 16, x = 33 and y = 25, doors two cells wide (rooms50_wide: three, so that a
# robot of C-space radius 1.5 passes them on one cell).
for name, door in [("rooms50", 2), ("rooms50_wide", 3)]:
    g = empty()
    rect(g, 16, 0, 16, 49)
    rect(g, 33, 0, 33, 49)
    rect(g, 0, 25, 49, 25)
    for x, y, vertical in [(16, 10, True), (16, 38, True), (33, 12, True), (33, 40, True),
                           (8, 25, False), (25, 25, False), (42, 25, False)]:
        for i in range(door):
            if vertical:
                g[y + i][x] = False
            else:
                g[y][x + i] = False
    save(name, g)

# A trap: an L of walls facing the start, between it and the target.
g = empty()
rect(g, 15, 35, 35, 35)
rect(g, 35, 15, 35, 35)
save("trap50", g)

# A slalom: two long walls open at opposite ends.
g = empty()
rect(g, 0, 17, 43, 17)
rect(g, 6, 33, 49, 33)
save("slalom50", g)
