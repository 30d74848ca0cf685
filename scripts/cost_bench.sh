#!/usr/bin/env bash
# The paper's objective: each configuration's cost ratio to the best cost Y (the exact Pareto front's
# least fuzzy cost, k 0.75) beside its length ratio to the shortest route, over the shared Moving AI
# files and the generated maps, several colony seeds. A Markdown table for docs/BENCHMARKS.md.
# Usage: scripts/cost_bench.sh [BIN] [SEEDS] [CONFIG...]; CONFIG: defaults large length (default: all).
# Needs ../shared/benchmarks beside the checkout; the generated maps are in tests/data/traps.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-target/release/acotc}; shift || true
SEEDS=${1:-3}; shift || true
CONFIGS=${*:-defaults length large}
M=../shared/benchmarks/movingai
T=tests/data/traps
SETS=(
  "room-32-32-4|$M/mapf/scen-random/room-32-32-4-random-1.scen|$M/mapf/maps/room-32-32-4.map|--sample 40"
  "maze-32-32-2|$M/mapf/scen-random/maze-32-32-2-random-1.scen|$M/mapf/maps/maze-32-32-2.map|--sample 40"
  "random-32-32-20|$M/mapf/scen-random/random-32-32-20-random-1.scen|$M/mapf/maps/random-32-32-20.map|--sample 40"
  "den312d|$M/scenarios/dao/den312d.map.scen|$M/maps/dao/den312d.map|--sample 40"
  "ht_chantry|$M/scenarios/da2/ht_chantry.map.scen|$M/maps/da2/ht_chantry.map|--sample 20"
  "Berlin_1_256|$M/scenarios/cities/Berlin_1_256.map.scen|$M/maps/cities/Berlin_1_256.map|--sample 20"
  "gen. rooms64|$T/rooms64.map.scen|$T/rooms64.map|"
  "gen. rooms128|$T/rooms128.map.scen|$T/rooms128.map|--sample 20"
  "gen. walls50|$T/walls50.map.scen|$T/walls50.map|"
  "gen. traps50|$T/traps50.map.scen|$T/traps50.map|"
)
opts() {
  case $1 in
    defaults) echo "--algo mmas" ;;
    length) echo "--algo mmas --objective length" ;;
    large) echo "--algo mmas --ants 30 --epochs 100" ;;
    *) echo "unknown config $1" >&2; exit 2 ;;
  esac
}
echo "| configuration | map | queries × seeds | answered | with Y | mean cost ratio | worst cost ratio | mean length ratio | worst length ratio | median ms |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for c in $CONFIGS; do
  for s in "${SETS[@]}"; do
    IFS='|' read -r name scen map extra <<<"$s"
    out=$(mktemp)
    for seed in $(seq 1 "$SEEDS"); do
      # shellcheck disable=SC2086
      $B scen "$scen" --map "$map" --json --quiet --jobs 1 --seed "$seed" $(opts "$c") ${COST_EXTRA:-} $extra >>"$out"
      echo >>"$out"
    done
    python3 - "$out" "$c" "$name" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
q = sum(r["scenarios"] for r in runs)
ans = sum(r["answered"] for r in runs)
withy = sum(r["cost_references"] for r in runs)
mcr = statistics.mean(r["mean_cost_ratio"] for r in runs if r["mean_cost_ratio"] is not None)
wcr = max(r["worst_cost_ratio"] for r in runs if r["worst_cost_ratio"] is not None)
mlr = statistics.mean(r["mean_ratio"] for r in runs)
wlr = max(r["max_ratio"] for r in runs)
med = statistics.median(r["median_query_ms"] for r in runs)
print(f"| {sys.argv[2]} | {sys.argv[3]} | {runs[0]['scenarios']} × {len(runs)} | {100 * ans / q:.0f} % | {100 * withy / q:.0f} % | {mcr:.5f} | {wcr:.4f} | {mlr:.5f} | {wlr:.4f} | {med:.1f} |")
PY
    rm -f "$out"
  done
done
