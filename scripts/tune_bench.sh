#!/usr/bin/env bash
# Automatic parameter choice over map families: for each family (rooms, mazes) it
# generates maps (fixed seeds), tunes one parameter set on the training maps with `acotc tune`
# (budget: the defaults' own mean time per query on those maps, measured first), then runs the
# defaults and the tuned set with `acotc scen --params` on held-out maps of the same family, and
# prints a Markdown table. docs/BENCHMARKS.md, "Automatic parameter choice".
#
#   scripts/tune_bench.sh            # BIN=target/release/acotc TRIALS=40 QUERIES=30 JOBS=2
#   ROOMS=96 MAZE=81 scripts/tune_bench.sh   # bigger maps of the same families (default 48 and 41)
#   BUDGET=3 scripts/tune_bench.sh           # a budget of 3 × the defaults' own time (default 1)
#   HELD_SEEDS=3 scripts/tune_bench.sh       # the held-out maps run with 3 colony seeds (S, S+1000, S+2000)
#   REUSE=1 OUT=DIR scripts/tune_bench.sh    # keep DIR's tuned files, only run the held-out maps again
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-target/release/acotc}
TRIALS=${TRIALS:-40}
QUERIES=${QUERIES:-30}
JOBS=${JOBS:-2}
SEED=${SEED:-1}
ROOMS=${ROOMS:-48}
MAZE=${MAZE:-41}
BUDGET=${BUDGET:-1}
HELD_SEEDS=${HELD_SEEDS:-1}
OUT=${OUT:-$(mktemp -d /tmp/tune_bench.XXXXXX)}
mkdir -p "$OUT"

python3 - "$OUT" "$QUERIES" "$ROOMS" "$MAZE" <<'PY'
import os, random, sys
sys.path.insert(0, "scripts")
import make_trap_maps as mk

out, queries, rooms_w, maze_w = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])

def maze(w, h, cell, seed):
    """A depth-first maze: corridors `cell` wide, walls one cell thick, some walls opened (loops)."""
    r = random.Random(seed)
    g = [[True] * w for _ in range(h)]
    step = cell + 1
    nx, ny = (w - 1) // step, (h - 1) // step
    def carve(cx, cy):
        x0, y0 = 1 + cx * step, 1 + cy * step
        for y in range(y0, y0 + cell):
            for x in range(x0, x0 + cell):
                g[y][x] = False
    seen, stack = {(0, 0)}, [(0, 0)]
    carve(0, 0)
    while stack:
        cx, cy = stack[-1]
        nbrs = [(cx + dx, cy + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= cx + dx < nx and 0 <= cy + dy < ny and (cx + dx, cy + dy) not in seen]
        if not nbrs:
            stack.pop()
            continue
        bx, by = r.choice(nbrs)
        carve(bx, by)
        # open the wall between the two cells
        x0, y0 = 1 + min(cx, bx) * step, 1 + min(cy, by) * step
        if bx != cx:
            for y in range(y0, y0 + cell):
                g[y][x0 + cell] = False
        else:
            for x in range(x0, x0 + cell):
                g[y0 + cell][x] = False
        seen.add((bx, by))
        stack.append((bx, by))
    # a few extra openings, so that there is more than one way round
    for _ in range(nx * ny // 4):
        cx, cy = r.randrange(nx - 1), r.randrange(ny)
        x0, y0 = 1 + cx * step, 1 + cy * step
        for y in range(y0, y0 + cell):
            g[y][x0 + cell] = False
    return g

families = {
    "rooms": lambda s: mk.rooms(rooms_w, rooms_w, 8, 2, s),
    "mazes": lambda s: maze(maze_w, maze_w, 1, s),
}
for fam, make in families.items():
    for split, seeds in (("train", (101, 102, 103)), ("held", (201, 202, 203))):
        d = os.path.join(out, fam, split)
        os.makedirs(d, exist_ok=True)
        for s in seeds:
            mk.write(d, f"{fam}{s}", make(s), queries, s + 1000)
PY

echo "maps and scenarios in $OUT (each family: 3 training maps, 3 held-out maps, $QUERIES queries each)" >&2
printf '{"format": "acotc-params", "version": 1, "params": {}}\n' > "$OUT/defaults.json"

for fam in rooms mazes; do
  # Budget: the defaults' own mean time per query on the training maps, measured in the same run.
  if [ -z "${REUSE:-}" ] || [ ! -s "$OUT/$fam.tune.json" ]; then
    "$BIN" tune "$OUT/$fam/train" --trials "$TRIALS" --budget-defaults "$BUDGET" --seed "$SEED" --jobs "$JOBS" --out "$OUT/$fam.json" --json --quiet > "$OUT/$fam.tune.json"
  fi
  echo "$fam: $TRIALS trials, budget $(python3 -c 'import json,sys; print(round(json.load(open(sys.argv[1]))["budget_ms"], 3))' "$OUT/$fam.tune.json") ms per query" >&2
  rm -f "$OUT/$fam".*.scen.json
  for f in "$OUT/$fam/held"/*.scen; do
    b=$(basename "$f" .map.scen)
    for k in $(seq 0 $((HELD_SEEDS - 1))); do
      s=$((SEED + 1000 * k))
      "$BIN" scen "$f" --params "$OUT/defaults.json" --seed "$s" --jobs "$JOBS" --json --quiet > "$OUT/$fam.$b.defaults.s$k.scen.json"
      "$BIN" scen "$f" --params "$OUT/$fam.json" --seed "$s" --jobs "$JOBS" --json --quiet > "$OUT/$fam.$b.tuned.s$k.scen.json"
    done
  done
done

python3 - "$OUT" "$HELD_SEEDS" <<'PY'
import glob, json, os, sys
out, held_seeds = sys.argv[1], int(sys.argv[2])
print("| family | tuned on | chosen | budget ms/query | training ratio defaults → tuned | tune's held-out queries defaults → tuned | held-out maps (colony seeds) | held-out ratio defaults → tuned | closer to the optimum | answered defaults / tuned | ms/query defaults / tuned |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for fam in ("rooms", "mazes"):
    t = json.load(open(os.path.join(out, f"{fam}.tune.json")))
    p = t["params"]
    chosen = f"trial {t['chosen_trial']}: {p['algorithm']}, {p['ants']} ants, {p['epochs']} epochs, α {p['alpha']:.2f}, β {p['beta']:.2f}, ρ {p['rho']:.2f}, γ {p['gamma']}, ls {p['local_search']}"
    rows = {"defaults": [], "tuned": []}
    ms = {"defaults": [], "tuned": []}
    maps = []
    for kind in rows:
        for f in sorted(glob.glob(os.path.join(out, f"{fam}.*.{kind}.s*.scen.json"))):
            v = json.load(open(f))
            if kind == "tuned" and f.endswith(".s0.scen.json"):
                maps.append(os.path.basename(v["maps"][0]))
            for q in v["queries"]:
                rows[kind].append((q["length"] / q["optimal"]) if q["length"] is not None and q["optimal"] > 0 else None)
                ms[kind].append(q["ms"])
    def mean(v):
        v = [x for x in v if x is not None]
        return sum(v) / len(v) if v else float("nan")
    d, tu = mean(rows["defaults"]), mean(rows["tuned"])
    closer = 100 * (1 - (tu - 1) / (d - 1)) if d > 1 else float("nan")
    ans = lambda k: f"{sum(x is not None for x in rows[k])}/{len(rows[k])}"
    tr = f"{t['defaults_training']['mean_ratio']:.4f} → {t['training']['mean_ratio']:.4f}"
    ho = f"{t['defaults_held_out']['mean_ratio']:.4f} → {t['held_out']['mean_ratio']:.4f}"
    print(f"| {fam} | 3 maps, {t['training']['queries']} queries | {chosen} | {t['budget_ms']:.2f} | {tr} | {ho} | {', '.join(maps)} ({held_seeds}) | {d:.4f} → {tu:.4f} | {closer:.1f} % | {ans('defaults')} / {ans('tuned')} | {mean(ms['defaults']):.2f} / {mean(ms['tuned']):.2f} |")
PY
echo "outputs in $OUT" >&2
