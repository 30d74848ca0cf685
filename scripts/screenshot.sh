#!/usr/bin/env bash
# Usage: scripts/screenshot.sh OUT.png
#
# Builds the release binary, starts the ACO Test Center under Xvfb with a fresh (empty) session,
# auto-runs one of the paper's presets (ACOTC_AUTORUN, default exp3b), waits, and writes a PNG of
# the window to OUT.png. Installs Xvfb, ImageMagick and Mesa with apt-get when they are missing.
#
# Environment: ACOTC_AUTORUN (exp1 exp2 exp3a exp3b exp3c), WAIT (seconds before the capture, 10),
# SIZE (1280x800), DISPLAY_NUM (99); the app also reads ACOTC_MAP=FILE, ACOTC_HEATMAP=1,
# ACOTC_TAB=fuzzy|experiments|robot, ACOTC_AUTONAV=sim (a simulated Mode II navigation with a hidden
# obstacle on the way; ACOTC_NAV_SPEED, default 4× real time) and ACOTC_FRAME_LOG=1 (frame statistics
# on stderr, kept in the app log).
set -euo pipefail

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
bin=target/release/acotc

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
