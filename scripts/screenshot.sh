#!/usr/bin/env bash
# Usage: scripts/screenshot.sh OUT.png
#        scripts/screenshot.sh --tabs OUTDIR
#
# Builds the release binary, starts the ACO Test Center under Xvfb with a fresh (empty) session,
# auto-runs one of the paper's presets (ACOTC_AUTORUN, default exp3b), waits, and writes a PNG of
# the window to OUT.png. With --tabs it takes one picture per right-hand tab into OUTDIR:
# convergence.png and fuzzy.png after the run, experiments.png after a 20-run SACO vs SACOdm batch,
# robot.png during a simulated navigation. Installs Xvfb, ImageMagick and Mesa with apt-get when
# they are missing.
#
# Environment: ACOTC_AUTORUN (exp1 exp2 exp3a exp3b exp3c), WAIT (seconds before the capture, 10),
# SIZE (1280x800), DISPLAY_NUM (99), CARGO_TARGET_DIR (target); the app also reads the start-up hooks
# of src/app/startup.rs: ACOTC_MAP=FILE, ACOTC_HEATMAP=1, ACOTC_TAB=convergence|fuzzy|experiments|robot,
# ACOTC_CLEARANCE_LAYER=1 (the clearance layer on), ACOTC_PLAY=1 (animate the ants after the run), ACOTC_BATCH=N (an N-run batch of the paper's statistics),
# ACOTC_COMPARE=N (the four colonies side by side, N runs each),
# ACOTC_AUTONAV=sim (a simulated Mode II navigation with a hidden obstacle on the way; ACOTC_NAV_SPEED,
# default 4× real time) and ACOTC_FRAME_LOG=1 (frame statistics on stderr, printed after the capture).
set -euo pipefail

if [ "${1:-}" = "--tabs" ]; then
    dir=${2:?usage: scripts/screenshot.sh --tabs OUTDIR}
    mkdir -p "$dir"
    self="$(cd "$(dirname "$0")" && pwd)/$(basename "$0")"
    ACOTC_TAB=convergence "$self" "$dir/convergence.png"
    ACOTC_TAB=fuzzy "$self" "$dir/fuzzy.png"
    ACOTC_AUTORUN=none ACOTC_COMPARE=20 WAIT=${WAIT:-20} "$self" "$dir/experiments.png"
    ACOTC_AUTORUN=none ACOTC_TAB=robot ACOTC_AUTONAV=sim WAIT=${WAIT:-5} "$self" "$dir/robot.png"
    exit 0
fi

out=${1:?usage: scripts/screenshot.sh OUT.png}
preset=${ACOTC_AUTORUN:-exp3b}
wait_s=${WAIT:-10}
size=${SIZE:-1280x800}
num=${DISPLAY_NUM:-99}
case "$out" in /*) ;; *) out="$PWD/$out" ;; esac
cd "$(dirname "$0")/.."

# A real ImageMagick `import` (some images ship a stand-in `convert` only).
have_import() { command -v import >/dev/null 2>&1 && import -version 2>/dev/null | grep -q ImageMagick; }
pkgs=()
command -v Xvfb >/dev/null 2>&1 || pkgs+=(xvfb)
have_import || pkgs+=(imagemagick)
[ -e /usr/lib/x86_64-linux-gnu/dri/swrast_dri.so ] || [ -e /usr/lib/x86_64-linux-gnu/dri/llvmpipe_dri.so ] \
    || pkgs+=(libgl1-mesa-dri)
if [ ${#pkgs[@]} -gt 0 ]; then
    echo "screenshot: installing ${pkgs[*]}" >&2
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${pkgs[@]}" >/dev/null
fi

cargo build --release --quiet
bin=${CARGO_TARGET_DIR:-target}/release/acotc

session=$(mktemp -d)
cleanup() {
    [ -n "${app_pid:-}" ] && kill "$app_pid" 2>/dev/null || true
    [ -n "${xvfb_pid:-}" ] && kill "$xvfb_pid" 2>/dev/null || true
    rm -rf "$session"
}
trap cleanup EXIT

Xvfb ":$num" -screen 0 "${size}x24" -nolisten tcp >"$session/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 50); do
    [ -e "/tmp/.X11-unix/X$num" ] && break
    sleep 0.1
done

# A fresh session: no persisted map or parameters from an earlier start.
DISPLAY=":$num" WAYLAND_DISPLAY="" XDG_DATA_HOME="$session/data" XDG_CONFIG_HOME="$session/config" \
    LIBGL_ALWAYS_SOFTWARE=1 ACOTC_AUTORUN="$preset" "$bin" >"$session/app.log" 2>&1 &
app_pid=$!
sleep "$wait_s"
if ! kill -0 "$app_pid" 2>/dev/null; then
    echo "screenshot: the app exited early:" >&2
    cat "$session/app.log" >&2
    exit 1
fi
DISPLAY=":$num" import -window root "$out"
echo "screenshot: wrote $out ($preset)"
if [ -n "${ACOTC_FRAME_LOG:-}" ]; then
    grep '^frames' "$session/app.log" >&2 || true
fi
