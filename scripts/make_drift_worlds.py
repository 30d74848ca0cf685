#!/usr/bin/env python3
"""Writes generated Mode II worlds for scripts/mode2_suite.sh: worlds the project ships no copy of.

Usage: scripts/make_drift_worlds.py OUT_DIR [COUNT] [SEED]

For each k in 1..COUNT: OUT_DIR/genK_world.json, 50 x 50 cells of 4 cm with walls and blocks of
random size (start (2,2) and target (48,48) kept clear, a route for a point robot checked), and
OUT_DIR/genK_plan.json, the map the navigator plans on: the same world where each obstacle was
kept with probability one half (the rest are hidden: the robot discovers them). Seeded: the same
SEED writes the same files.
"""
import json
import os
import random
import sys
from collections import deque

W = H = 50
START, TARGET = (2, 2), (48, 48)


def save(path, name, grid):
    rows = ["".join("@" if grid[y][x] else "." for x in range(W)) for y in range(H)]
    doc = {"format": "acotc-map", "version": 1, "name": name, "width": W, "height": H,
           "cell_size_cm": 4.0, "robot_radius": 0.0, "start": list(START), "target": list(TARGET),
           "rows": rows}
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(json.dumps(doc, indent=2) + "\n")
    os.replace(tmp, path)


def reachable(grid):
    """A 4-connected route from START to TARGET (what 8 moves without corner cutting allow too)."""
    seen = {START}
    todo = deque([START])
    while todo:
        x, y = todo.popleft()
        if (x, y) == TARGET:
            return True
        for n in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            if 0 <= n[0] < W and 0 <= n[1] < H and not grid[n[1]][n[0]] and n not in seen:
                seen.add(n)
                todo.append(n)
    return False


def clear_of_ends(x0, y0, x1, y1):
    return all(not (x0 - 4 <= p[0] <= x1 + 4 and y0 - 4 <= p[1] <= y1 + 4) for p in (START, TARGET))


def world(rnd):
    while True:
        shapes = []
        for _ in range(rnd.randint(10, 16)):
            if rnd.random() < 0.5:  # a wall, 1 or 2 cells thick
                long, thick = rnd.randint(6, 18), rnd.randint(1, 2)
                w, h = (long, thick) if rnd.random() < 0.5 else (thick, long)
            else:  # a block
                w, h = rnd.randint(2, 5), rnd.randint(2, 5)
            x0, y0 = rnd.randrange(0, W - w + 1), rnd.randrange(0, H - h + 1)
            if clear_of_ends(x0, y0, x0 + w - 1, y0 + h - 1):
                shapes.append((x0, y0, x0 + w - 1, y0 + h - 1))
        grid = [[False] * W for _ in range(H)]
        for x0, y0, x1, y1 in shapes:
            for y in range(y0, y1 + 1):
                for x in range(x0, x1 + 1):
                    grid[y][x] = True
        if reachable(grid):
            return shapes, grid


def main():
    out = sys.argv[1]
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    rnd = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 2026)
    os.makedirs(out, exist_ok=True)
    for k in range(1, count + 1):
        shapes, grid = world(rnd)
        plan = [[False] * W for _ in range(H)]
        for x0, y0, x1, y1 in shapes:
            if rnd.random() < 0.5:
                for y in range(y0, y1 + 1):
                    for x in range(x0, x1 + 1):
                        plan[y][x] = True
        save(os.path.join(out, f"gen{k}_world.json"), f"gen{k}_world", grid)
        save(os.path.join(out, f"gen{k}_plan.json"), f"gen{k}_plan", plan)


if __name__ == "__main__":
    main()
