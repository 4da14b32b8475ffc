#!/usr/bin/env bash
# The whole test suite, from a fresh clone: system packages, then every test of the workspace
# (unit, property, integration, CLI and documentation tests). The Zenoh transport's tests run
# inside a private network namespace that has only the loopback interface, so that no traffic
# can leave the machine.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo fetch --locked
cargo test --workspace --locked --exclude gvdeploy-zenoh
if unshare -n true 2>/dev/null; then
    unshare -n sh -c 'ip link set lo up && cargo test -p gvdeploy-zenoh --locked --offline'
else
    echo "test.sh: no private network namespace here (unshare -n needs root): the transport tests run on the host's loopback" >&2
    cargo test -p gvdeploy-zenoh --locked --offline
fi
