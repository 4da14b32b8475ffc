#!/usr/bin/env bash
# The main job, from a fresh clone: system packages, a release build, then `gvdeploy` with the
# given arguments; with none, `gvdeploy run`: the paper's quadrotor scenario, written to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo build --release --locked -p gvdeploy-cli
if [ $# -eq 0 ]; then
  exec ./target/release/gvdeploy run
fi
exec ./target/release/gvdeploy "$@"
