"""`gvdeploy run --mcap` and `gvdeploy replay --mcap` read back by readers that share no code with
gvdeploy: Foxglove's `mcap` + `mcap-ros2-support` (decoding each message from the schema text in
the file) and `rosbags` (decoding with its own ROS 2 Jazzy type store). Every message decodes, the
counts per topic are steps × agents, the values are those of steps.jsonl and trajectory.csv, and
the schemas are ROS 2 Jazzy's (names and fields as rosbags knows them).

Run with GVDEPLOY_BIN_DIR pointing at the built `gvdeploy`."""

import json
import os
import subprocess
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore, get_types_from_msg

ROOT = Path(__file__).resolve().parents[4]
BIN = Path(os.environ.get("GVDEPLOY_BIN_DIR", ROOT / "target" / "debug")) / "gvdeploy"
JAZZY = get_typestore(Stores.ROS2_JAZZY)
STEP_TOPICS = {
    "pose": "geometry_msgs/msg/PoseStamped",
    "true_pose": "geometry_msgs/msg/PoseStamped",
    "nominal": "geometry_msgs/msg/PoseStamped",
    "cmd_vel": "geometry_msgs/msg/TwistStamped",
    "cell": "geometry_msgs/msg/PolygonStamped",
}


def run(scenario, out, *extra):
    cmd = [str(BIN), "run", str(ROOT / "examples" / scenario), "--quiet", "--out", str(out)]
    subprocess.run(cmd + ["--mcap", str(out / "run.mcap"), *extra], check=True, capture_output=True)
    return [json.loads(line) for line in (out / "steps.jsonl").read_text().splitlines()]


def decoded(path):
    """Every message, decoded by mcap-ros2-support, with its schema and channel."""
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        stats = reader.get_summary().statistics
        out = [(s, c, m, d) for s, c, m, d in reader.iter_decoded_messages(log_time_order=True)]
    assert len(out) == stats.message_count
    return out


# the paper with the default compression (zstd), fleet20 with lz4: every test below reads both
@pytest.fixture(scope="module", params=[("paper.toml", []), ("fleet20.toml", ["--mcap-compression", "lz4"])])
def recorded(request, tmp_path_factory):
    name, extra = request.param
    out = tmp_path_factory.mktemp(name.removesuffix(".toml"))
    steps = run(name, out, *extra)
    return name, out, steps


def chunk_compressions(path):
    with open(path, "rb") as f:
        return {r.compression for r in StreamReader(f, emit_chunks=True).records if isinstance(r, Chunk)}


def test_chunks_are_compressed_as_asked_and_hold_the_same_messages(tmp_path):
    files, messages = {}, {}
    for kind, want in [("zstd", "zstd"), ("lz4", "lz4"), ("none", "")]:
        out = tmp_path / kind
        out.mkdir()
        run("paper.toml", out, "--plant", "integrator", "--mcap-compression", kind)
        files[kind] = out / "run.mcap"
        assert chunk_compressions(files[kind]) == {want}, kind
        messages[kind] = [(c.topic, m.log_time, m.data) for _, c, m, _ in decoded(files[kind])]
    assert messages["zstd"] == messages["lz4"] == messages["none"]
    sizes = {k: f.stat().st_size for k, f in files.items()}
    assert sizes["zstd"] < sizes["lz4"] < sizes["none"], sizes
    bad = subprocess.run([str(BIN), "run", "--mcap", str(tmp_path / "x.mcap"), "--mcap-compression", "gzip"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "gzip" in bad.stderr and "zstd" in bad.stderr, bad.stderr


def test_every_message_decodes_and_equals_steps_jsonl(recorded):
    name, out, steps = recorded
    n = len(steps[0]["agents"])
    messages = decoded(out / "run.mcap")
    counts = Counter(c.topic for _, c, _, _ in messages)
    for i in range(1, n + 1):
        for topic in STEP_TOPICS:
            assert counts[f"/gvdeploy/agent_{i}/{topic}"] == len(steps), (name, topic)
    assert counts["/gvdeploy/markers"] == len(steps)
    by_time = defaultdict(dict)
    for schema, channel, message, msg in messages:
        by_time[message.log_time][channel.topic] = (schema.name, msg)
    for line in steps:
        t = round(line["t"] * 1e9)
        got = by_time[t]
        for a in line["agents"]:
            p = f"/gvdeploy/agent_{a['id']}/"
            for topic, kind in STEP_TOPICS.items():
                assert got[p + topic][0] == kind
            for topic, key in [("pose", "measured"), ("true_pose", "real"), ("nominal", "nominal")]:
                pose = got[p + topic][1]
                assert [pose.pose.position.x, pose.pose.position.y] == a[key], (t, topic)
                assert pose.header.stamp.sec * 10**9 + pose.header.stamp.nanosec == t
            twist = got[p + "cmd_vel"][1].twist.linear
            assert [twist.x, twist.y] == a["command"]
            cell = got[p + "cell"][1].polygon.points
            assert np.allclose(
                [[q.x, q.y] for q in cell], np.float32(a["cell"]), rtol=0, atol=0
            ) if a["cell"] else not cell
        markers = got["/gvdeploy/markers"][1].markers
        # cell, tightened cell, tube, Chebyshev ball and fault marker per agent
        assert len(markers) == 5 * len(line["agents"])


def test_quadrotor_odometry_equals_trajectory_csv(recorded):
    name, out, steps = recorded
    trajectory = out / "trajectory.csv"
    if not trajectory.exists():
        pytest.skip(f"{name} records no trajectory")
    rows = np.loadtxt(trajectory, delimiter=",", skiprows=1)
    odom = [(c.topic, m.log_time, d) for _, c, m, d in decoded(out / "run.mcap") if c.topic.endswith("/odom")]
    assert len(odom) == len(rows)
    for agent in np.unique(rows[:, 1]).astype(int):
        mine = rows[rows[:, 1] == agent]
        got = [(t, d) for topic, t, d in odom if topic == f"/gvdeploy/agent_{agent}/odom"]
        assert len(got) == len(mine)
        for row, (t, d) in zip(mine[::97], got[::97]):
            assert abs(t / 1e9 - row[0]) < 1e-9
            p, v = d.pose.pose.position, d.twist.twist.linear
            # trajectory.csv holds 6 decimals
            assert np.allclose([p.x, p.y, p.z, v.x, v.y, v.z], row[[2, 3, 4, 8, 9, 10]], atol=1e-6)
            q = d.pose.pose.orientation
            assert abs(q.x**2 + q.y**2 + q.z**2 + q.w**2 - 1) < 1e-12


def test_schemas_are_ros2_jazzys_and_rosbags_reads_the_file(recorded):
    name, out, steps = recorded
    path = out / "run.mcap"
    with open(path, "rb") as f:
        summary = make_reader(f).get_summary()
    for schema in summary.schemas.values():
        assert schema.encoding == "ros2msg"
        assert schema.name in JAZZY.fielddefs, schema.name
        # every definition in the text, parsed by rosbags, is the one of its Jazzy store
        text = schema.data.decode()
        blocks = text.split("=" * 80 + "\n")
        names = [schema.name] + [b.split("\n", 1)[0].removeprefix("MSG: ") for b in blocks[1:]]
        bodies = [blocks[0]] + [b.split("\n", 1)[1] for b in blocks[1:]]
        for type_name, body in zip(names, bodies):
            full = type_name if "/msg/" in type_name else type_name.replace("/", "/msg/", 1)
            parsed = get_types_from_msg(body, full)[full]
            want = JAZZY.fielddefs[full]
            assert [f[0] for f in parsed[1]] == [f[0] for f in want[1]], full
            assert {c[0]: c[2] for c in parsed[0]} == {c[0]: c[2] for c in want[0]}, full
    for channel in summary.channels.values():
        assert channel.message_encoding == "cdr"
    with Reader(path) as bag:
        count = 0
        for conn, t, raw in bag.messages():
            msg = JAZZY.deserialize_cdr(raw, conn.msgtype)
            assert msg.__msgtype__ == conn.msgtype
            count += 1
        assert count == bag.message_count == summary.statistics.message_count


def test_replay_writes_the_runs_recording(recorded):
    name, out, steps = recorded
    subprocess.run(
        [str(BIN), "replay", str(out), "--mcap", str(out / "replay.mcap")], check=True, capture_output=True
    )
    run_msgs = decoded(out / "run.mcap")
    replay_msgs = decoded(out / "replay.mcap")
    assert len(run_msgs) == len(replay_msgs)
    for (_, c1, m1, d1), (_, c2, m2, d2) in zip(run_msgs, replay_msgs):
        assert (c1.topic, m1.log_time) == (c2.topic, m2.log_time)
        if not c1.topic.endswith("/odom"):
            # steps.jsonl keeps every digit: the same messages
            assert m1.data == m2.data, c1.topic


def test_a_bad_mcap_path_is_one_line_and_leaves_nothing(tmp_path):
    target = tmp_path / "missing" / "run.mcap"
    cmd = [str(BIN), "run", "--quiet", "--out", str(tmp_path / "out"), "--mcap", str(target)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "run.mcap" in r.stderr
    assert not (tmp_path / "out").exists() and not target.parent.exists()
