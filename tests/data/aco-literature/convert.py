#!/usr/bin/env python3
"""Converts the Antran1998/ACO-Shortest-Path maps (../shared/benchmarks/aco-literature/antran_map*.txt)
into Moving AI files: NAME.map and NAME.map.scen (one query, S → F).

    python3 tests/data/aco-literature/convert.py ../shared/benchmarks/aco-literature tests/data/aco-literature

Input: one row per line, cells separated by spaces: S start, F goal, E free, O obstacle (a stray 0
counts as an obstacle, as that repository's code reads it). Output: `.` for S, F and E, `@` for O and 0;
the .scen line's optimal length is the optimum under Moving AI's rule (8-connected, diagonal √2, no
corner cutting), from a Dijkstra here; the corner-cutting optimum is printed beside it.
"""
import heapq, math, os, sys

SRC, DST = sys.argv[1], sys.argv[2]


def optimum(grid, s, t, corner_cutting):
    h, w = len(grid), len(grid[0])
    free = lambda x, y: 0 <= x < w and 0 <= y < h and not grid[y][x]
    dist = {s: 0.0}
    heap = [(0.0, s)]
    while heap:
        d, (x, y) = heapq.heappop(heap)
        if (x, y) == t:
            return d
        if d > dist[(x, y)]:
            continue
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if (dx, dy) == (0, 0) or not free(x + dx, y + dy):
                    continue
                if dx and dy and not corner_cutting and not (free(x + dx, y) and free(x, y + dy)):
                    continue
                n, nd = (x + dx, y + dy), d + (math.sqrt(2) if dx and dy else 1.0)
                if nd < dist.get(n, math.inf):
                    dist[n] = nd
                    heapq.heappush(heap, (nd, n))
    return math.inf


for name in ("antran_map3", "antran_map7", "antran_map8"):
    rows = [line.split() for line in open(os.path.join(SRC, name + ".txt")) if line.strip()]
    grid, s, t = [], None, None
    for y, row in enumerate(rows):
        grid.append([c in ("O", "0") for c in row])
        for x, c in enumerate(row):
            if c == "S":
                s = (x, y)
            elif c == "F":
                t = (x, y)
    h, w = len(grid), len(grid[0])
    assert all(len(r) == w for r in grid), name
    with open(os.path.join(DST, name + ".map"), "w") as f:
        f.write(f"type octile\nheight {h}\nwidth {w}\nmap\n")
        f.writelines("".join("@" if b else "." for b in r) + "\n" for r in grid)
    no_cut, cut = optimum(grid, s, t, False), optimum(grid, s, t, True)
    with open(os.path.join(DST, name + ".map.scen"), "w") as f:
        f.write("version 1\n")
        f.write(f"0\t{name}.map\t{w}\t{h}\t{s[0]}\t{s[1]}\t{t[0]}\t{t[1]}\t{no_cut:.8f}\n")
    print(f"{name}: {w}x{h}, {s} -> {t}, optimum {no_cut:.4f} without corner cutting, {cut:.4f} with")
