#!/usr/bin/env bash
# Checks `--ompl-log` and `--db` against OMPL's own parser: installs the `ompl` package (2.0.1)
# into a virtual environment under target/, runs `experiment` and `compare` (twice, appending)
# with both options for the same runs, feeds the logs to ompl.tools.readBenchmarkLog and
# compares every table of the database it makes with ours: the columns, the experiments, the
# planner names and settings, the runs' values and the progress rows.
#
# Usage: scripts/ompl_check.sh [ACOTC_BINARY]   (default: builds and uses target/debug/acotc)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-}
if [ -z "$BIN" ]; then
    cargo build --locked --quiet --bin acotc
    BIN=${CARGO_TARGET_DIR:-target}/debug/acotc
fi
VENV=${CARGO_TARGET_DIR:-target}/ompl-venv
if ! "$VENV/bin/python" -c 'import ompl.tools' 2>/dev/null; then
    python3 -m venv "$VENV"
    "$VENV/bin/pip" install --quiet --disable-pip-version-check ompl==2.0.1
fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$BIN" experiment maps/free50.json --runs 3 --quiet --ompl-log "$TMP/experiment.log" --db "$TMP/ours.sqlite" >/dev/null
"$BIN" compare tests/data/maze-32-32-2.map --start 15,2 --target 1,27 --algos mmas,acs --runs 2 --pure --quiet \
    --ompl-log "$TMP/compare.log" --db "$TMP/ours.sqlite" >/dev/null
"$BIN" compare tests/data/maze-32-32-2.map --start 15,2 --target 1,27 --algos mmas --runs 2 --seed 7 --quiet \
    --ompl-log "$TMP/compare2.log" --db "$TMP/ours.sqlite" >/dev/null
"$VENV/bin/python" - "$TMP" <<'PY'
import math, sqlite3, sys, os, contextlib, io
from ompl import tools
tmp = sys.argv[1]
theirs = os.path.join(tmp, "theirs.sqlite")
logs = [os.path.join(tmp, n) for n in ("experiment.log", "compare.log", "compare2.log")]
with contextlib.redirect_stdout(io.StringIO()):
    tools.readBenchmarkLog(theirs, logs, False)
a, b = sqlite3.connect(os.path.join(tmp, "ours.sqlite")), sqlite3.connect(theirs)
bad = []
def same(x, y):
    if isinstance(x, float) and isinstance(y, float):
        return x == y or (math.isnan(x) and math.isnan(y)) or abs(x - y) <= 1e-12 * max(1.0, abs(x))
    return x == y and type(x) is type(y)
counts = {}
for table in ("experiments", "plannerConfigs", "enums", "runs", "progress"):
    ca = [c[1:3] for c in a.execute(f"PRAGMA table_info({table})")]
    cb = [c[1:3] for c in b.execute(f"PRAGMA table_info({table})")]
    if ca != cb:
        bad.append(f"{table}: columns differ:\n  ours   {ca}\n  theirs {cb}")
        continue
    skip = {"date", "totaltime"} if table == "experiments" else set()
    cols = [c[0] for c in ca if c[0] not in skip]
    q = f"SELECT {','.join(cols)} FROM {table} ORDER BY rowid"
    ra, rb = a.execute(q).fetchall(), b.execute(q).fetchall()
    counts[table] = len(ra)
    if len(ra) != len(rb):
        bad.append(f"{table}: {len(ra)} rows here, {len(rb)} from the parser")
        continue
    for i, (x, y) in enumerate(zip(ra, rb)):
        for c, u, v in zip(cols, x, y):
            if not same(u, v):
                bad.append(f"{table} row {i + 1} column {c}: ours {u!r}, parser {v!r}")
for table in ("experiments",):
    for c in ("date", "totaltime"):
        u = [r[0] for r in a.execute(f"SELECT {c} FROM {table} ORDER BY id")]
        v = [r[0] for r in b.execute(f"SELECT {c} FROM {table} ORDER BY id")]
        if [str(x) for x in u] != [str(x) for x in v] and not all(same(float(x), float(y)) for x, y in zip(u, v)):
            bad.append(f"experiments.{c}: ours {u}, parser {v}")
names = [r[0] for r in a.execute("SELECT name FROM plannerConfigs ORDER BY id")]
# The experiment's colony (the recommended MMAS, whatever its helpers), then compare's pure ones.
if len(names) != 3 or not names[0].startswith("MMAS") or names[1:] != ["MMAS (pure)", "ACS (pure)"]:
    bad.append(f"planner names: {names}")
if counts.get("runs") != 3 + 4 + 2 or not counts.get("progress"):
    bad.append(f"row counts: {counts}")
for m in bad[:40]:
    print("ompl_check:", m)
if bad:
    sys.exit(1)
print(f"ompl_check: our database matches readBenchmarkLog's of the same logs ({counts})")
PY
