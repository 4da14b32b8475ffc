#!/usr/bin/env bash
# The whole test suite, from a fresh clone: system packages, then every test of the workspace
# (unit, property, integration, CLI and documentation tests), all of them inside a private network
# namespace that has only the loopback interface, so that none of the Zenoh transport's traffic can
# leave the machine (one `cargo test --workspace`: a second run of a subset of the workspace would
# build the workspace a second time with other features, minutes and gigabytes of disk).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh --tests
cargo fetch --locked
# a sweep's shards on a real single-node Slurm cluster and as a Kubernetes Indexed Job's pods
# (scripts/clusters_check.sh: examples/clusters as docs/clusters.md runs them, merged and compared
# with the one-machine sweep); the loss campaign (scripts/loss_campaign.py --strict: a breach of its own exact-cell check or of
# the monitor fails it; the quick cases over Zenoh, then 234 leashed runs in process: the paper,
# the paper as shipped on the point mass and fleet16 at 10, 30 and 60 % loss, independent and in
# bursts with agent 2 silent for 5 s) judges its runs with an exact-cell check of its own; the ROS 2 client that checks the agents' ROS 2 side, and the attacker on the fleet's router,
# share no code with them: Zenoh, rosbags' CDR and type hashes, XXH3, and X.509 and ed25519 (cryptography) from PyPI, in a virtual
# environment of their own
python3 -m venv target/ros2-env
target/ros2-env/bin/pip install -q --upgrade pip
target/ros2-env/bin/pip install -q eclipse-zenoh==1.10.2 rosbags==0.11.9 xxhash==4.1.0 cryptography==51.0.1 mcap==1.6.0 mcap-ros2-support==0.6.0 websockets==15.0.1 pyarrow==27.0.0 polars==2.2.0 duckdb==2.0.1 pytest
namespaced_tests='cargo test --workspace --locked --offline && scripts/clusters_check.sh target/debug && GVDEPLOY_BIN_DIR=target/debug target/ros2-env/bin/python -m pytest -q -s crates/gvdeploy-zenoh/tests/ros2_client crates/gvdeploy-zenoh/tests/attacker && python3 scripts/loss_campaign.py --bin-dir target/debug --quick --strict && python3 scripts/loss_campaign.py --bin-dir target/debug --in-process --strict --point-masses --losses 0.1,0.3,0.6 --jitters 80 --seeds 1-10 && python3 scripts/loss_campaign.py --bin-dir target/debug --in-process --strict --point-masses --losses 0.1,0.3,0.6 --jitters 80 --seeds 1-3 --burst-steps 10 --mute 2@10+5'
if unshare -n true 2>/dev/null; then
    unshare -n sh -c "ip link set lo up && $namespaced_tests"
else
    echo "test.sh: no private network namespace here (unshare -n needs root): the tests run on the host's loopback" >&2
    sh -c "$namespaced_tests"
fi
# MCAP recordings (run --mcap, replay --mcap) read back by Foxglove's mcap + mcap-ros2-support and by
# rosbags, which share no code with gvdeploy-mcap; a sweep's Parquet file by pyarrow, polars and DuckDB; the live Foxglove server (run --foxglove) by a
# client of the Foxglove WebSocket protocol written in the test, on loopback; the px4_msgs type hashes
# by rosbags from PX4 1.16's and 1.17's .msg files
GVDEPLOY_BIN_DIR=target/debug target/ros2-env/bin/python -m pytest -q crates/gvdeploy-mcap/tests/readers crates/gvdeploy-foxglove/tests/client crates/gvdeploy-ros2/tests/px4 crates/gvdeploy-cli/tests/parquet_readers
# the Python package: built from the working tree into a virtual environment, then its pytest
# suite (it compares against the command line built above)
python3 -m venv target/python-env
target/python-env/bin/pip install -q --upgrade pip
target/python-env/bin/pip install -q ./python pytest mcap==1.6.0 pyarrow==27.0.0
target/python-env/bin/python -m pytest -q python/tests
