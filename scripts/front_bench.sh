#!/usr/bin/env bash
# Time of the Pareto front and the bound (acotc pareto) on sampled queries: the table "The front and
# the bound" in docs/BENCHMARKS.md. Usage: scripts/front_bench.sh [BIN]
set -euo pipefail
cd "$(dirname "$0")/.."; B=${1:-target/release/acotc}; M=../shared/benchmarks/movingai; T=tests/data/traps
TMP=$(mktemp)
for spec in "walls50|$T/walls50.map.scen|$T/walls50.map|40" "traps50|$T/traps50.map.scen|$T/traps50.map|40" "cluttered/random/rooms/slalom/trap50|-|-|0" "ht_chantry|$M/scenarios/da2/ht_chantry.map.scen|$M/maps/da2/ht_chantry.map|20" "Berlin_1_256|$M/scenarios/cities/Berlin_1_256.map.scen|$M/maps/cities/Berlin_1_256.map|20"; do
  IFS='|' read -r name scen map n <<<"$spec"
  if [ "$scen" = "-" ]; then
    for m in cluttered50 random50 rooms50 slalom50 trap50 free50 narrow_gap50; do { $B pareto maps/$m.json --json || true; }; echo; done > "$TMP"
  else
    total=$(grep -c . "$scen"); step=$(( (total - 1) / n )); : > "$TMP"
    for i in $(seq 0 $((n - 1))); do L=$(sed -n "$((2 + i * step))p" "$scen"); set -- $L; $B pareto "$map" --start $5,$6 --target $7,$8 --json 2>/dev/null || true; echo; done > "$TMP"
  fi
  python3 - "$name" "$TMP" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
ms = sorted(r['elapsed_ms'] for r in rows)
ex = sum(1 for r in rows if r['exact'])
print(f"| {sys.argv[1]} | {len(rows)} | {statistics.median(ms):.1f} | {ms[-1]:.1f} | {statistics.mean(len(r['front']) for r in rows):.1f} | {max(r['labels'] for r in rows)} | {ex} / {len(rows)} | {max((r['best_cost'] - r['lower_bound']) / r['best_cost'] for r in rows) * 100:.3f} % |")
PY
done
