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
# the Python package: built from the working tree into a virtual environment, then its pytest
# suite (it compares against the command line built above)
python3 -m venv target/python-env
target/python-env/bin/pip install -q --upgrade pip
target/python-env/bin/pip install -q ./python pytest
target/python-env/bin/python -m pytest -q python/tests
