#!/usr/bin/env bash
# Mode II under drift, the table of docs/BENCHMARKS.md: `acotc navigate` with the
# simulated Boe-Bot on a world with hidden obstacles, over SEEDS seeds per noise level.
# Usage: scripts/drift_bench.sh [SEEDS] [MAP] [WORLD] [EXTRA NAVIGATE OPTIONS...]
#   default: 20 seeds, maps/free50.json planned, maps/cluttered50.json driven (needs a release build);
#   the second world of the benchmark: maps/random50_partial.json planned, maps/random50.json driven.
# JOBS=N runs N navigations at once (default 2); each is its own process and real-time robot.
# NOISES="0.05 0.10 0.15" chooses the wheel noise levels; pass `--localize mcl` or `--localize scan`
# as an extra option to choose the localiser.
set -u
cd "$(dirname "$0")/.."
N="${1:-20}"
MAP="${2:-maps/free50.json}"
WORLD="${3:-maps/cluttered50.json}"
shift $(( $# < 3 ? $# : 3 ))
B="${ACOTC:-${CARGO_TARGET_DIR:-target}/release/acotc}"
JOBS="${JOBS:-2}"
NOISES="${NOISES:-0.05 0.10 0.15}"
echo "| noise | runs | reached | collisions (total, runs with any) | pose corrections (mean) | forgotten reports (mean) | driven / optimum (mean, max) | final pose error, cm (mean, max) | filter spread at the end, cm (mean) | exit codes |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for noise in $NOISES; do
  seq 1 "$N" | xargs -P "$JOBS" -I{} sh -c \
    "out=\$(timeout 900 '$B' navigate '$MAP' --robot sim --world '$WORLD' --noise $noise --seed {} --time-scale 50 --json --quiet $* 2>/dev/null); code=\$?; printf '%s\t%s\n' \"\$code\" \"\$out\"" |
  python3 -c "
import json, sys
runs = []
for line in sys.stdin:
    code, _, body = line.rstrip('\n').partition('\t')
    try:
        runs.append((json.loads(body), int(code)))
    except ValueError:
        runs.append((None, int(code)))
ok = [r for r, _ in runs if r and r['reached']]
col = [r.get('collisions', 0) for r, _ in runs if r]
ratio = [r['true_distance_cm'] / r['optimum_cm'] for r in ok if r.get('optimum_cm')]
cor = [r['pose_corrections'] for r, _ in runs if r]
fg = [r.get('forgotten', 0) for r, _ in runs if r]
pe = [(r.get('pose_error_cm') or {}).get('final', 0) for r in ok]
sp = [(r.get('localization') or {}).get('final_spread_cm', 0) for r, _ in runs if r]
codes = {}
for _, c in runs: codes[c] = codes.get(c, 0) + 1
mean = lambda v: sum(v) / max(1, len(v))
print('| %s | %d | %d (%.0f %%) | %d, %d | %.1f | %.1f | %.3f, %.3f | %.1f, %.1f | %.1f | %s |' % ('$noise', len(runs), len(ok), 100 * len(ok) / max(1, len(runs)),
      sum(col), sum(1 for c in col if c), mean(cor), mean(fg), mean(ratio), max(ratio, default=0), mean(pe), max(pe, default=0),
      mean(sp), ', '.join('%s×%d' % (k, v) for k, v in sorted(codes.items()))))"
done
