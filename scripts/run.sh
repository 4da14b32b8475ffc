#!/usr/bin/env bash
# The main job, from a fresh clone: system packages, a release build, then `gvdeploy` with the
# given arguments (default: the paper's two-agent GV cells of Fig. 1, written to out/).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo build --release --locked -p gvdeploy-cli
if [ $# -eq 0 ]; then
  mkdir -p out
  exec ./target/release/gvdeploy cells --input examples/fig1.json --svg out/fig1.svg
fi
exec ./target/release/gvdeploy "$@"
