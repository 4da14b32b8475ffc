#!/usr/bin/env bash
# The whole test suite, from a fresh clone: system packages, then every test of the workspace
# (unit, property, integration, CLI and documentation tests).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cargo test --workspace --locked
