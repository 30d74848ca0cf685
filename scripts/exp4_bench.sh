#!/usr/bin/env bash
# Experiment 4: `acotc exp4 --json` over SEEDS seeds at each noise level, and the figure
# of seed 1. Usage: scripts/exp4_bench.sh [SEEDS] [OUT_DIR] [EXP4 OPTIONS...]   (needs a
# release build; CARGO_TARGET_DIR honoured; default 10 seeds, figure to target/exp4/fig12a.png;
# the options go to every run, e.g. `--localize scan`)
set -u
cd "$(dirname "$0")/.."
N="${1:-10}"
OUT="${2:-target/exp4}"
shift $(( $# < 2 ? $# : 2 ))
B="${ACOTC:-${CARGO_TARGET_DIR:-target}/release/acotc}"
mkdir -p "$OUT"
"$B" exp4 --seed 1 --plot "$OUT/fig12a.png" --quiet "$@"
echo "| noise | runs | reached | replans (mean) | collisions (total) | true distance / first route length (mean) | exit codes |"
echo "|---|---|---|---|---|---|---|"
for noise in 0 0.05 0.10; do
  for s in $(seq 1 "$N"); do
    timeout 600 "$B" exp4 --seed "$s" --noise "$noise" --json --quiet "$@" 2>/dev/null
    echo "{\"exit\": $?}"
  done | python3 -c "
import json, math, sys
runs, cur = [], None
for line in sys.stdin:
    d = json.loads(line)
    if 'exit' in d and len(d) == 1:
        runs.append((cur, d['exit'])); cur = None
    else:
        cur = d
ok = [r for r, _ in runs if r and r['reached']]
rep = [r['replans'] for r, _ in runs if r]
col = [r.get('collisions', 0) for r, _ in runs if r]
def length(route):
    return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(route, route[1:]))
ratio = [r['true_distance_cm'] / (length(r['first_route']) * r['cell_size_cm']) for r in ok if len(r['first_route']) > 1]
codes = {}
for _, c in runs: codes[c] = codes.get(c, 0) + 1
print('| %s | %d | %d (%.0f %%) | %.1f | %d | %.3f | %s |' % ('$noise', len(runs), len(ok), 100 * len(ok) / max(1, len(runs)),
      sum(rep) / max(1, len(rep)), sum(col), sum(ratio) / max(1, len(ratio)),
      ', '.join('%s×%d' % (k, v) for k, v in sorted(codes.items()))))"
done
echo "figure: $OUT/fig12a.png"
