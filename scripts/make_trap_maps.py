#!/usr/bin/env python3
"""Generated maps with walls, rooms and traps, and Moving AI scenario files for them.

Re-creates tests/data/traps/*.map and *.map.scen (deterministic: fixed seeds). The optimal lengths in
the .scen files come from a Dijkstra with the project's move rules (8-connected, diagonal sqrt 2, no
corner cutting, point robot), so `acotc scen FILE --map MAP --algo optimal` reports 0 mismatches.
Usage: python3 scripts/make_trap_maps.py [OUT_DIR]
"""
import heapq, math, os, random, sys

SQ2 = math.sqrt(2.0)


def blank(w, h):
    return [[False] * w for _ in range(h)]


def rooms(w, h, room, door, seed):
    """A grid of rooms of `room` cells, walls one cell thick, one or two doors per wall."""
    r = random.Random(seed)
    g = blank(w, h)
    for y in range(h):
        for x in range(w):
            if x % room == 0 or y % room == 0:
                g[y][x] = True
    for ry in range(0, h, room):
        for rx in range(0, w, room):
            # a door in the right wall and in the bottom wall of each room (sometimes none: dead ends)
            if rx + room < w and r.random() < 0.8:
                d = r.randrange(1, room - door + 1)
                for k in range(door):
                    if ry + d + k < h:
                        g[ry + d + k][rx + room] = False
            if ry + room < h and r.random() < 0.8:
                d = r.randrange(1, room - door + 1)
                for k in range(door):
                    if rx + d + k < w:
                        g[ry + room][rx + d + k] = False
    return g


def walls(w, h, n, seed):
    """Long walls with gaps, alternating sides (a switch-back)."""
    r = random.Random(seed)
    g = blank(w, h)
    step = w // (n + 1)
    for i in range(n):
        x = step * (i + 1)
        gap = r.randrange(2, 5)
        if i % 2 == 0:
            for y in range(0, h - gap):
                g[y][x] = True
        else:
            for y in range(gap, h):
                g[y][x] = True
    return g


def traps(w, h, n, seed):
    """U-shaped traps opening towards the start side, scattered on a free map."""
    r = random.Random(seed)
    g = blank(w, h)
    for _ in range(n):
        s = r.randrange(6, 14)
        x0, y0 = r.randrange(2, w - s - 2), r.randrange(2, h - s - 2)
        for k in range(s):
            g[y0 + s - 1][x0 + k] = True  # bottom
            g[y0 + k][x0 + s - 1] = True  # right
        if r.random() < 0.5:
            for k in range(s):
                g[y0][x0 + k] = True  # top: a cup opening left
    return g


def free_cells(g):
    return [(x, y) for y, row in enumerate(g) for x, v in enumerate(row) if not v]


def dijkstra(g, s):
    h, w = len(g), len(g[0])
    dist = {s: 0.0}
    q = [(0.0, s)]
    while q:
        d, (x, y) = heapq.heappop(q)
        if d > dist[(x, y)] + 1e-12:
            continue
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if dx == dy == 0:
                    continue
                nx, ny = x + dx, y + dy
                if not (0 <= nx < w and 0 <= ny < h) or g[ny][nx]:
                    continue
                if dx and dy and (g[y][nx] or g[ny][x]):
                    continue
                nd = d + (SQ2 if dx and dy else 1.0)
                if nd < dist.get((nx, ny), math.inf) - 1e-12:
                    dist[(nx, ny)] = nd
                    heapq.heappush(q, (nd, (nx, ny)))
    return dist


def write(out, name, g, queries, seed):
    h, w = len(g), len(g[0])
    with open(os.path.join(out, name + ".map"), "w") as f:
        f.write(f"type octile\nheight {h}\nwidth {w}\nmap\n")
        for row in g:
            f.write("".join("@" if v else "." for v in row) + "\n")
    r = random.Random(seed)
    cells = free_cells(g)
    lines = ["version 1"]
    tries = 0
    while len(lines) - 1 < queries and tries < 100 * queries:
        tries += 1
        s, t = r.choice(cells), r.choice(cells)
        dist = dijkstra(g, s)
        if t not in dist or dist[t] < (w + h) / 4:
            continue
        lines.append(f"{len(lines) // 10}\t{name}.map\t{w}\t{h}\t{s[0]}\t{s[1]}\t{t[0]}\t{t[1]}\t{dist[t]:.8f}")
    with open(os.path.join(out, name + ".map.scen"), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "tests", "data", "traps")
    os.makedirs(out, exist_ok=True)
    write(out, "rooms64", rooms(64, 64, 8, 2, 1), 40, 11)
    write(out, "walls50", walls(50, 50, 6, 2), 40, 12)
    write(out, "traps50", traps(50, 50, 10, 3), 40, 13)
    write(out, "rooms128", rooms(128, 128, 16, 3, 4), 30, 14)


if __name__ == "__main__":
    main()
