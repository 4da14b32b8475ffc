#!/usr/bin/env bash
# The main job, from a fresh clone: system packages, a release build, then `gvdeploy` with the
# given arguments; with none, `gvdeploy run`: the paper's quadrotor scenario, written to out/.
# The commands that start agent processes (`--transport zenoh`, `ros2` or `px4`, `agent`, `router`,
# `vehicle`, `fleet-keys`) also get the release build of their binaries (gvdeploy-zenoh), beside
# gvdeploy; the others do not wait for it. `run.sh --all [ARGS…]` builds every binary the README
# uses first.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo build --release --locked -p gvdeploy-cli
needs_agents=0
# --all: every binary the README uses (the agents' too), then the job
if [ "${1:-}" = --all ]; then
  needs_agents=1
  shift
fi
case "${1:-}" in agent | router | vehicle | fleet-keys) needs_agents=1 ;; esac
prev=""
for a in "$@"; do
  case "$a" in --transport=zenoh | --transport=ros2 | --transport=px4) needs_agents=1 ;; esac
  if [ "$prev" = "--transport" ] && { [ "$a" = zenoh ] || [ "$a" = ros2 ] || [ "$a" = px4 ]; }; then needs_agents=1; fi
  prev="$a"
done
if [ "$needs_agents" = 1 ]; then
  cargo build --release --locked -p gvdeploy-zenoh --bins
fi
if [ $# -eq 0 ]; then
  exec ./target/release/gvdeploy run
fi
exec ./target/release/gvdeploy "$@"
