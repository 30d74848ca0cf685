#!/usr/bin/env bash
# Pure colonies (the ants alone, no helper) against the exact shortest route: the mean and worst
# length ratio and the learning metrics per map set, several colony seeds. A Markdown table for
# docs/BENCHMARKS.md ("Pure colonies").
# Usage: scripts/pure_bench.sh [BIN] [SEEDS] [SAMPLE] -- [colony options...]
#   e.g. scripts/pure_bench.sh target/release/acotc 3 20 -- --algo mmas --ants 30 --epochs 100
# Needs ../shared/benchmarks beside the checkout for the Moving AI files; the generated maps are in
# tests/data/traps.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-target/release/acotc}; shift || true
SEEDS=${1:-3}; shift || true
SAMPLE=${1:-20}; shift || true
[ "${1:-}" = "--" ] && shift
OPTS=("$@")
M=../shared/benchmarks/movingai
T=tests/data/traps
SETS=(
  "room-32-32-4|$M/mapf/scen-random/room-32-32-4-random-1.scen|$M/mapf/maps/room-32-32-4.map"
  "maze-32-32-2|$M/mapf/scen-random/maze-32-32-2-random-1.scen|$M/mapf/maps/maze-32-32-2.map"
  "random-32-32-20|$M/mapf/scen-random/random-32-32-20-random-1.scen|$M/mapf/maps/random-32-32-20.map"
  "gen. walls50|$T/walls50.map.scen|$T/walls50.map"
  "gen. traps50|$T/traps50.map.scen|$T/traps50.map"
  "gen. rooms64|$T/rooms64.map.scen|$T/rooms64.map"
)
[ -n "${PURE_SETS:-}" ] && { read -r -a keep <<<"$PURE_SETS"; f=(); for s in "${SETS[@]}"; do for k in "${keep[@]}"; do [[ $s == *"$k"* ]] && f+=("$s"); done; done; SETS=("${f[@]}"); }
echo "| map | queries × seeds | mean length ratio | worst length ratio | median ms |"
echo "|---|---|---|---|---|"
all=$(mktemp)
for s in "${SETS[@]}"; do
  IFS='|' read -r name scen map <<<"$s"
  out=$(mktemp)
  for seed in $(seq 1 "$SEEDS"); do
    $B scen "$scen" --map "$map" --json --quiet --seed "$seed" --sample "$SAMPLE" ${PURE_FLAG---pure} "${OPTS[@]}" >>"$out"
    echo >>"$out"
  done
  python3 - "$out" "$name" "$all" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
mlr = statistics.mean(r["mean_ratio"] for r in runs)
wlr = max(r["max_ratio"] for r in runs)
med = statistics.median(r["median_query_ms"] for r in runs)
open(sys.argv[3], "a").write(f"{mlr} {wlr}\n")
print(f"| {sys.argv[2]} | {runs[0]['scenarios']} × {len(runs)} | {mlr:.4f} | {wlr:.3f} | {med:.1f} |")
PY
  rm -f "$out"
done
python3 - "$all" <<'PY'
import sys
rows = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
print(f"| **all sets** | | {sum(r[0] for r in rows) / len(rows):.4f} | {max(r[1] for r in rows):.3f} | |")
PY
rm -f "$all"
