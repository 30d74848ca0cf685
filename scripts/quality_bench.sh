#!/usr/bin/env bash
# Route quality against the exact optimum: every configuration on every map set, as a
# Markdown table for docs/BENCHMARKS.md. Usage: scripts/quality_bench.sh [BIN] [CONFIG...]
# CONFIG names: defaults large saco sacodm acs paper (default: all). Needs ../shared/benchmarks
# (the Moving AI files) beside the checkout; the generated maps are in tests/data/traps.
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-target/release/acotc}; shift || true
CONFIGS=${*:-defaults large saco sacodm acs paper}
M=../shared/benchmarks/movingai
T=tests/data/traps
SETS=(
  "room-32-32-4|$M/mapf/scen-random/room-32-32-4-random-1.scen|$M/mapf/maps/room-32-32-4.map|"
  "maze-32-32-2|$M/mapf/scen-random/maze-32-32-2-random-1.scen|$M/mapf/maps/maze-32-32-2.map|"
  "random-32-32-20|$M/mapf/scen-random/random-32-32-20-random-1.scen|$M/mapf/maps/random-32-32-20.map|"
  "den312d|$M/scenarios/dao/den312d.map.scen|$M/maps/dao/den312d.map|"
  "8room_000 (60)|$M/scenarios/rooms/8room_000.map.scen|$M/maps/rooms/8room_000.map|--sample 60"
  "ht_chantry (60)|$M/scenarios/da2/ht_chantry.map.scen|$M/maps/da2/ht_chantry.map|--sample 60"
  "Berlin_1_256 (60)|$M/scenarios/cities/Berlin_1_256.map.scen|$M/maps/cities/Berlin_1_256.map|--sample 60"
  "gen. rooms64|$T/rooms64.map.scen|$T/rooms64.map|"
  "gen. rooms128|$T/rooms128.map.scen|$T/rooms128.map|"
  "gen. walls50|$T/walls50.map.scen|$T/walls50.map|"
  "gen. traps50|$T/traps50.map.scen|$T/traps50.map|"
)
opts() {
  case $1 in
    defaults) echo "--algo mmas" ;;
    large) echo "--algo mmas --ants 30 --epochs 100" ;;
    saco|sacodm|acs) echo "--algo $1" ;;
    paper) echo "--algo sacodm --preset exp3b" ;;
    *) echo "unknown config $1" >&2; exit 2 ;;
  esac
}
echo "| configuration | map | queries | answered | mean ratio | worst ratio | median ms | max ms |"
echo "|---|---|---|---|---|---|---|---|"
for c in $CONFIGS; do
  for s in "${SETS[@]}"; do
    IFS='|' read -r name scen map extra <<<"$s"
    if [ "$c" = saco ] && [ -n "$extra" ]; then
      # SACO's pheromone-only random walk needs ~10^7 steps per ant on the 256²/512² maps.
      echo "| $c | $name | — | not run: a pheromone-only random walk on this map size takes minutes per query | | | | |"
      continue
    fi
    # shellcheck disable=SC2086
    # One thread, so that the times are per query; the large budget's times are not a target.
    jobs=1; [ "$c" = large ] && jobs=2
    $B scen "$scen" --map "$map" --json --quiet --jobs $jobs $(opts "$c") $extra | python3 -c "
import json, sys
d = json.load(sys.stdin)
med = d.get('median_query_ms', float('nan'))
print(f\"| $c | $name | {d['scenarios']} | {d['success_rate'] * 100:.0f} % | {d['mean_ratio']:.4f} | {d['max_ratio']:.3f} | {med:.2f} | {d['max_query_ms']:.1f} |\")"
  done
done
