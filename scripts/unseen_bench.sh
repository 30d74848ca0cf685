#!/usr/bin/env bash
# The defaults on generated maps they were not tuned on: the generators of
# scripts/make_trap_maps.py with other seeds, 30 queries each, seed 99.
# Usage: scripts/unseen_bench.sh [BIN] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-target/release/acotc}
O=${2:-$(mktemp -d)}
mkdir -p "$O"
(cd scripts && python3 - "$O" <<'PY'
import sys
import make_trap_maps as m
o = sys.argv[1]
for s in (21, 22, 23):
    m.write(o, f"rooms64s{s}", m.rooms(64, 64, 8, 2, s), 30, 100 + s)
    m.write(o, f"walls50s{s}", m.walls(50, 50, 6, s), 30, 200 + s)
    m.write(o, f"traps50s{s}", m.traps(50, 50, 10, s), 30, 300 + s)
m.write(o, "rooms96", m.rooms(96, 96, 12, 2, 31), 30, 400)
m.write(o, "traps80", m.traps(80, 80, 25, 32), 30, 401)
PY
)
for f in "$O"/*.map; do
  $B scen "$f.scen" --map "$f" --json --quiet --jobs 1 --algo mmas --seed 99 | python3 -c "
import json, sys
d = json.load(sys.stdin)
print(f\"$(basename "$f"): answered {d['success_rate'] * 100:.0f} %, mean {d['mean_ratio']:.4f}, worst {d['max_ratio']:.3f}\")"
done
