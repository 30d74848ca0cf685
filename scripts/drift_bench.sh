#!/usr/bin/env bash
# Mode II under drift (issue 10), the table of docs/BENCHMARKS.md: `acotc navigate` with the
# simulated Boe-Bot on a world with hidden obstacles, over SEEDS seeds per noise level.
# Usage: scripts/drift_bench.sh [SEEDS] [MAP] [WORLD] [EXTRA NAVIGATE OPTIONS...]
#   default: 20 seeds, maps/free50.json planned, maps/cluttered50.json driven (needs a release build)
set -u
cd "$(dirname "$0")/.."
N="${1:-20}"
MAP="${2:-maps/free50.json}"
WORLD="${3:-maps/cluttered50.json}"
shift $(( $# < 3 ? $# : 3 ))
B="${ACOTC:-${CARGO_TARGET_DIR:-target}/release/acotc}"
echo "| noise | runs | reached | collisions (total, runs with any) | pose corrections (mean) | driven / optimum (mean, max) | exit codes |"
echo "|---|---|---|---|---|---|---|"
for noise in 0.05 0.10; do
  for s in $(seq 1 "$N"); do
    timeout 900 "$B" navigate "$MAP" --robot sim --world "$WORLD" --noise "$noise" --seed "$s" --time-scale 50 --json "$@" 2>/dev/null
    echo "{\"exit\": $?}"
  done | python3 -c "
import json, sys
runs, cur = [], None
for line in sys.stdin:
    d = json.loads(line)
    if 'exit' in d and len(d) == 1:
        runs.append((cur, d['exit'])); cur = None
    else:
        cur = d
ok = [r for r, _ in runs if r and r['reached']]
col = [r.get('collisions', 0) for r, _ in runs if r]
ratio = [r['true_distance_cm'] / r['optimum_cm'] for r in ok if r.get('optimum_cm')]
cor = [r['pose_corrections'] for r, _ in runs if r]
codes = {}
for _, c in runs: codes[c] = codes.get(c, 0) + 1
print('| %s | %d | %d (%.0f %%) | %d, %d | %.1f | %.3f, %.3f | %s |' % ('$noise', len(runs), len(ok), 100 * len(ok) / max(1, len(runs)),
      sum(col), sum(1 for c in col if c), sum(cor) / max(1, len(cor)), sum(ratio) / max(1, len(ratio)), max(ratio, default=0),
      ', '.join('%s×%d' % (k, v) for k, v in sorted(codes.items()))))"
done
