#!/usr/bin/env bash
# The scale table of docs/BENCHMARKS.md: optimal, SACOdm and SACO on Moving AI scenario files.
# Usage: scripts/scale_bench.sh [BENCHMARKS_DIR]   (default ../shared/benchmarks; needs a release build)
set -u
cd "$(dirname "$0")/.."
S="${1:-../shared/benchmarks}/movingai"
B=./target/release/acotc
row() { # name scen map algo sample
  timeout 900 "$B" scen "$2" --map "$3" --algo "$4" --sample "$5" --json --quiet 2>/dev/null | python3 -c "
import json, sys
d = json.load(sys.stdin)
print('| $1 | $4 | %d | %.1f %% | %.1f %% | %.3f | %.3f | %.3f | %.1f |' % (d['scenarios'], 100 * d['success_rate'],
      100 * d['within_1s_rate'], d.get('mean_ratio') or 1, d.get('max_ratio') or 1, d['ms_per_query'], d['max_query_ms']))" || echo "| $1 | $4 | failed |"
}
for m in maze-32-32-2 random-32-32-20 room-32-32-4; do
  for a in optimal sacodm saco; do row $m tests/data/$m-random-1.scen tests/data/$m.map $a 100000; done
done
for m in arena den312d; do
  for a in optimal sacodm saco; do row $m tests/data/$m.map.scen tests/data/$m.map $a 100000; done
done
if [ -d "$S" ]; then
  for m in cities/Berlin_1_256 da2/ht_chantry mazes/maze512-1-0 random/random512-10-0 rooms/8room_000; do
    for a in optimal sacodm; do row "$(basename $m)" "$S/scenarios/$m.map.scen" "$S/maps/$m.map" $a 60; done
    row "$(basename $m)" "$S/scenarios/$m.map.scen" "$S/maps/$m.map" saco 10
  done
fi
