#!/usr/bin/env bash
# The paper's Figs. 5–12 (docs/PAPER.md): regenerates docs/figures/fig5.png … fig12.png with
# `acotc figures` and reports whether any file changed (git diff). Needs a release build
# (`cargo build --release`); CARGO_TARGET_DIR is honoured. Usage: scripts/figures.sh [DIR]
set -eu
cd "$(dirname "$0")/.."
DIR="${1:-docs/figures}"
B="${CARGO_TARGET_DIR:-target}/release/acotc"
"$B" figures "$DIR"
if [ "$DIR" = docs/figures ] && command -v git >/dev/null; then
  if git diff --quiet -- docs/figures; then echo "docs/figures: unchanged"; else git diff --stat -- docs/figures; fi
fi
