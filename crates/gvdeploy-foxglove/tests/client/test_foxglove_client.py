"""`gvdeploy run --foxglove` read by a client written here from the Foxglove WebSocket protocol
(foxglove.sdk.v1, formerly foxglove.websocket.v1: serverInfo and advertise as JSON, subscribe, binary message data frames:
opcode 1, subscription id u32, log time u64, payload), on loopback: it receives the server
info and the advertisements of every channel, and messages that mcap-ros2-support decodes from
the advertised schemas, equal to steps.jsonl's values. Shares no code with gvdeploy or the
Foxglove SDK. Run with GVDEPLOY_BIN_DIR pointing at the built `gvdeploy`."""

import asyncio
import json
import os
import re
import struct
import subprocess
from pathlib import Path

from mcap_ros2._dynamic import generate_dynamic
from websockets.asyncio.client import connect

ROOT = Path(__file__).resolve().parents[4]
BIN = Path(os.environ.get("GVDEPLOY_BIN_DIR", ROOT / "target" / "debug")) / "gvdeploy"


async def follow(url):
    """Subscribes to every advertised channel and collects the decoded messages until the
    server closes."""
    info, channels, got = None, {}, []
    async with connect(url, subprotocols=["foxglove.sdk.v1"], max_size=None) as ws:
        subscribed = {}
        try:
            async for frame in ws:
                if isinstance(frame, str):
                    op = json.loads(frame)
                    if op["op"] == "serverInfo":
                        info = op
                    elif op["op"] == "advertise":
                        subs = []
                        for ch in op["channels"]:
                            channels[ch["id"]] = ch
                            sid = len(subscribed) + 1
                            subscribed[sid] = ch["id"]
                            subs.append({"id": sid, "channelId": ch["id"]})
                        await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
                    continue
                assert frame[0] == 1, frame[0]
                sid, t = struct.unpack_from("<IQ", frame, 1)
                ch = channels[subscribed[sid]]
                got.append((ch["topic"], t, ch, bytes(frame[13:])))
        except Exception as e:  # the server going away ends the stream
            if "1000" not in str(e) and "1001" not in str(e) and "no close frame" not in str(e):
                raise
    return info, channels, got


def serve(cmd):
    """Starts `gvdeploy run … --foxglove`; the process and the address its server says."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    line = ""
    while "ws://" not in line:
        line = proc.stderr.readline()
        assert line, "the server never said where it listens"
    return proc, re.search(r"ws://[0-9.:]+", line).group(0)


def test_a_client_receives_the_server_info_every_channel_and_messages_that_decode(tmp_path):
    out = tmp_path / "out"
    cmd = [str(BIN), "run", "--plant", "integrator", "--duration", "4", "--quiet", "--out", str(out),
           "--foxglove", "127.0.0.1:0", "--realtime"]
    proc, url = serve(cmd)
    assert url.startswith("ws://127.0.0.1:")
    info, channels, got = asyncio.run(follow(url))
    assert proc.wait(timeout=60) == 0
    assert info["name"].startswith("gvdeploy")
    topics = {c["topic"] for c in channels.values()}
    want = {f"/gvdeploy/agent_{i}/{t}" for i in range(1, 5)
            for t in ["pose", "true_pose", "nominal", "cmd_vel", "cell"]} | {"/gvdeploy/markers"}
    assert topics == want
    for c in channels.values():
        assert c["encoding"] == "cdr" and c["schemaEncoding"] == "ros2msg"
        assert c["schemaName"].split("/")[1] == "msg"
    decoders = {}
    steps = {round(json.loads(l)["t"] * 1e9): json.loads(l)
             for l in (out / "steps.jsonl").read_text().splitlines()}
    checked = 0
    for topic, t, ch, payload in got:
        name = ch["schemaName"]
        if name not in decoders:
            decoders[name] = generate_dynamic(name, ch["schema"])[name]
        msg = decoders[name](payload)
        if topic.endswith("/true_pose"):
            agent = int(topic.split("/")[2].removeprefix("agent_"))
            a = next(a for a in steps[t]["agents"] if a["id"] == agent)
            assert [msg.pose.position.x, msg.pose.position.y] == a["real"]
            checked += 1
    # paced at simulated time, the client connected within the first of the 4 seconds
    assert checked >= 4 * 10, checked


def test_the_live_view_beside_a_recording_streams_the_recordings_messages(tmp_path):
    """`--foxglove` with `--mcap`: one stream of messages, each encoded once, into both sinks.
    The recording is the same file as without the live view, byte for byte, and every message the
    client received is in it, on the same topic at the same log time with the same bytes."""
    from mcap.reader import make_reader

    base = [str(BIN), "run", "--plant", "integrator", "--duration", "4", "--quiet"]
    alone, both = tmp_path / "alone.mcap", tmp_path / "both.mcap"
    subprocess.run(base + ["--out", str(tmp_path / "a"), "--mcap", str(alone)], check=True)
    cmd = base + ["--out", str(tmp_path / "b"), "--mcap", str(both),
                  "--foxglove", "127.0.0.1:0", "--realtime"]
    proc, url = serve(cmd)
    _, _, got = asyncio.run(follow(url))
    assert proc.wait(timeout=60) == 0
    assert both.read_bytes() == alone.read_bytes()
    with open(both, "rb") as f:
        recorded = {(ch.topic, m.log_time, bytes(m.data))
                    for _, ch, m in make_reader(f).iter_messages()}
    assert len(got) >= 4 * 10 * 6
    missing = [(topic, t) for topic, t, _, payload in got if (topic, t, payload) not in recorded]
    assert not missing, missing[:5]
