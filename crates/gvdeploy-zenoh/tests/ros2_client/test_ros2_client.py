"""gvdeploy's agents as ROS 2 nodes, seen and driven by a ROS 2 client that shares no code with
them: Zenoh from PyPI (eclipse-zenoh), CDR and REP-2011 type hashes from rosbags' type store,
XXH3 from the xxhash package, and rmw_zenoh's naming rules written here from its design
document. The client discovers the agents through their liveliness tokens as `ros2 topic list`
does, checks every type name and hash, decodes every message, and plays the two vehicles (model
(1), integrated in real time, with a constant measurement bias inside the rectangle) in a
closed loop over the real-time clock; vehicle 2 goes silent from 2 s to 6 s (its agent brakes
it to a hold), then speaks again, and both deploy to their Chebyshev centres.

Run by scripts/test.sh inside a private network namespace (loopback only), with
GVDEPLOY_BIN_DIR naming the directory of gvdeploy-router and gvdeploy-agent.
"""

import json
import os
import socket
import struct
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import xxhash
import zenoh
from rosbags.typesys import Stores, get_typestore

TYPES = get_typestore(Stores.ROS2_JAZZY)
BIN = Path(os.environ.get("GVDEPLOY_BIN_DIR", "target/debug"))
TS = 0.2
SILENT = (2.0, 6.0)
BIAS = {1: (0.1, -0.1), 2: (-0.1, 0.05)}
SCENARIO = """
duration = 12.0
seed = 1
[workspace]
vertices = [[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]]
[fleet]
count = 2
half_extent = [0.2, 0.2]
[[agents]]
initial = [-3.0, -1.0]
[[agents]]
initial = [-1.0, 2.0]
[controller]
objective_rate = 1.0
[plant]
kind = "integrator"
[output]
figures = false
"""

# what each agent publishes and subscribes, by topic (relative to /gvdeploy), and its type
PUBLISHED = {
    "agent_{n}/cmd_vel": "geometry_msgs/msg/TwistStamped",
    "agent_{n}/nominal": "geometry_msgs/msg/PoseStamped",
    "agent_{n}/cell": "geometry_msgs/msg/PolygonStamped",
    "markers": "visualization_msgs/msg/MarkerArray",
}
SUBSCRIBED = {"agent_{n}/pose": "geometry_msgs/msg/PoseStamped"}


def dds_name(ros_type):
    """rmw_zenoh's type name: pkg/msg/Name -> pkg::msg::dds_::Name_."""
    pkg, kind, name = ros_type.split("/")
    return f"{pkg}::{kind}::dds_::{name}_"


def data_key(topic, ros_type):
    return f"0/gvdeploy/{topic}/{dds_name(ros_type)}/{TYPES.hash_rihs01(ros_type)}"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def gid(token):
    h = xxhash.xxh3_128_intdigest(token.encode())
    return struct.pack("<QQ", h & (2**64 - 1), h >> 64)


def attachment(seq, g):
    return struct.pack("<qqB", seq, time.time_ns(), 16) + g


def cdr(msg, ros_type):
    return bytes(TYPES.serialize_cdr(msg, ros_type))


def stamp(ns):
    Time = TYPES.types["builtin_interfaces/msg/Time"]
    return Time(sec=ns // 10**9, nanosec=ns % 10**9)


def pose_msg(ns, x, y):
    T = TYPES.types
    return T["geometry_msgs/msg/PoseStamped"](
        header=T["std_msgs/msg/Header"](stamp=stamp(ns), frame_id="map"),
        pose=T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=x, y=y, z=0.0),
            orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
        ),
    )


class Vehicle:
    """Agent n's vehicle: x' = v (model (1)), integrated every 5 ms; poses every 20 ms."""

    def __init__(self, session, n, start):
        self.n, self.x, self.v = n, list(start), [0.0, 0.0]
        self.log = []  # (wall ns, x, y)
        self.lock = threading.Lock()
        self.silent_from = self.silent_until = None
        pose_t = "geometry_msgs/msg/PoseStamped"
        node = f"@ros2_lv/0/{session.zid()}/{n}/{n}"
        self.tokens = [
            session.liveliness().declare_token(f"{node}/NN/%/%gvdeploy/client_vehicle_{n}")
        ]
        self.pubs = {}
        for i, topic in enumerate([f"agent_{n}/pose", f"agent_{n}/true_pose"]):
            tok = (
                f"@ros2_lv/0/{session.zid()}/{n}/{100 * n + i}/MP/%/%gvdeploy/client_vehicle_{n}/"
                f"%gvdeploy%{topic.replace('/', '%')}/{dds_name(pose_t)}/"
                f"{TYPES.hash_rihs01(pose_t)}/::,10:,:,:,,"
            )
            self.tokens.append(session.liveliness().declare_token(tok))
            self.pubs[topic] = (session.declare_publisher(data_key(topic, pose_t)), gid(tok))
        self.seq = 1
        self.sub = session.declare_subscriber(
            data_key(f"agent_{n}/cmd_vel", "geometry_msgs/msg/TwistStamped"), self.on_cmd
        )

    def on_cmd(self, sample):
        m = TYPES.deserialize_cdr(bytes(sample.payload), "geometry_msgs/msg/TwistStamped")
        with self.lock:
            self.v = [m.twist.linear.x, m.twist.linear.y]

    def run(self, until, t0):
        last = time.monotonic()
        next_pose = last
        while time.time_ns() < until:
            time.sleep(0.005)
            now = time.monotonic()
            with self.lock:
                self.x[0] += self.v[0] * (now - last)
                self.x[1] += self.v[1] * (now - last)
                x = list(self.x)
            last = now
            ns = time.time_ns()
            self.log.append((ns, x[0], x[1]))
            silent = SILENT[0] <= (ns - t0) / 1e9 < SILENT[1] and self.n == 2
            if silent and self.silent_from is None:
                self.silent_from = ns
            if silent:
                self.silent_until = ns
            if now >= next_pose and not silent:
                next_pose = now + 0.02
                bx, by = BIAS[self.n]
                for topic, (px, py) in [
                    (f"agent_{self.n}/true_pose", x),
                    (f"agent_{self.n}/pose", (x[0] + bx, x[1] + by)),
                ]:
                    pub, g = self.pubs[topic]
                    pub.put(cdr(pose_msg(ns, px, py), "geometry_msgs/msg/PoseStamped"),
                            attachment=attachment(self.seq, g))
                self.seq += 1


def inside(p, poly, tol=1e-9):
    """p in the convex polygon poly (counter-clockwise or clockwise), to tol."""
    n = len(poly)
    sign = 0
    for i in range(n):
        (ax, ay), (bx, by) = poly[i], poly[(i + 1) % n]
        c = (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax)
        if abs(c) <= tol * max(1.0, ((bx - ax) ** 2 + (by - ay) ** 2) ** 0.5):
            continue
        s = 1 if c > 0 else -1
        if sign == 0:
            sign = s
        elif s != sign:
            return False
    return True


def separated(a, b):
    """Two convex polygons share no interior point (a separating axis among their edges)."""
    for poly in (a, b):
        for i in range(len(poly)):
            (ax, ay), (bx, by) = poly[i], poly[(i + 1) % len(poly)]
            nx, ny = ay - by, bx - ax
            pa = [nx * x + ny * y for x, y in a]
            pb = [nx * x + ny * y for x, y in b]
            if max(pa) <= min(pb) + 1e-9 or max(pb) <= min(pa) + 1e-9:
                return True
    return False


def test_agents_are_ros2_nodes_and_fly_external_vehicles_safely():
    work = Path(tempfile.mkdtemp(prefix="gvdeploy-ros2-"))
    (work / "two.toml").write_text(SCENARIO)
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    router = subprocess.Popen(
        # plain TCP: this client checks the ROS 2 side; tests/attacker checks the credentials
        [BIN / "gvdeploy-router", "--listen", endpoint, "--until-stdin-closes", "--insecure"],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )
    assert router.stdout.readline().strip() == b"ready"
    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    session = zenoh.open(conf)
    # every sample the agents publish, by key, with its attachment
    seen = {}

    def on_any(sample):
        key = str(sample.key_expr)
        att = sample.attachment
        seen.setdefault(key, []).append((bytes(sample.payload), att and bytes(att)))

    spy = session.declare_subscriber("0/gvdeploy/**", on_any)
    start = [(-3.0, -1.0), (-1.0, 2.0)]
    vehicles = [Vehicle(session, n, start[n - 1]) for n in (1, 2)]
    t0 = time.time_ns() + 3 * 10**9
    agents = [
        subprocess.Popen(
            [BIN / "gvdeploy-agent", work / "two.toml", "--id", str(n), "--fleet", "2c",
             "--mode", "client", "--connect", endpoint, "--out", work, "--clock", "realtime",
             "--start-ns", str(t0), "--io", "ros2", "--insecure"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        )
        for n in (1, 2)
    ]
    try:
        # the graph, as `ros2 topic list` builds it: liveliness tokens under @ros2_lv/<domain>
        deadline = time.time() + 10
        tokens = []
        while time.time() < deadline:
            tokens = [str(r.ok.key_expr) for r in session.liveliness().get("@ros2_lv/0/**")]
            agent_tokens = [t for t in tokens if "gvdeploy_agent_" in t]
            if len(agent_tokens) == 2 * (1 + len(PUBLISHED) + 1 + 1):
                break
            time.sleep(0.2)
        graph = [t.split("/") for t in tokens if "gvdeploy_agent_" in t]
        nodes = {p[8] for p in graph if p[5] == "NN"}
        assert nodes == {"gvdeploy_agent_1", "gvdeploy_agent_2"}, tokens
        for p in graph:
            assert p[6] == "%" and p[7] == "%gvdeploy", p
        entities = {(p[5], p[9].replace("%", "/"), p[10], p[11]) for p in graph if p[5] != "NN"}
        gids = {}
        for n in (1, 2):
            for kind, table in (("MP", PUBLISHED), ("MS", SUBSCRIBED)):
                for topic, ros_type in table.items():
                    fq = "/gvdeploy/" + topic.format(n=n)
                    want = (kind, fq, dds_name(ros_type), TYPES.hash_rihs01(ros_type))
                    assert want in entities, (want, sorted(entities))
            for p in graph:
                if p[5] == "MP" and p[8] == f"gvdeploy_agent_{n}":
                    gids.setdefault(p[9].replace("%", "/"), set()).add(gid("/".join(p)))
        assert TYPES.hash_rihs01("geometry_msgs/msg/PoseStamped") == (
            "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8")
        threads = [threading.Thread(target=v.run, args=(t0 + 13 * 10**9, t0)) for v in vehicles]
        for t in threads:
            t.start()
        for a in agents:
            a.wait(timeout=60)
        for t in threads:
            t.join()
        for a in agents:
            assert a.returncode == 0, a.stderr.read().decode()
    finally:
        for a in agents:
            a.kill()
        spy.undeclare()
        for v in vehicles:
            v.sub.undeclare()
        session.close()
        router.stdin.close()
        router.wait(timeout=10)
    # every message decodes with a third-party CDR implementation, under its key's type, and
    # carries rmw_zenoh's attachment with the GID of its publisher's token
    by_type = {dds_name(t): t for t in list(PUBLISHED.values()) + list(SUBSCRIBED.values())}
    decoded = {}
    for key, samples in seen.items():
        parts = key.split("/")
        ros_type = by_type[parts[-2]]
        assert parts[-1] == TYPES.hash_rihs01(ros_type), key
        topic = "/" + "/".join(parts[1:-2])
        for payload, att in samples:
            assert payload[:4] == b"\x00\x01\x00\x00", key
            msg = TYPES.deserialize_cdr(payload, ros_type)
            decoded.setdefault(topic, []).append(msg)
            if topic in gids:
                assert att is not None and len(att) == 33 and att[16] == 16, key
                assert att[17:] in gids[topic], key
    for n in (1, 2):
        for topic in ("cmd_vel", "nominal", "cell"):
            assert len(decoded[f"/gvdeploy/agent_{n}/{topic}"]) >= 40, topic
    marker = decoded["/gvdeploy/markers"][-1]
    assert [m.id for m in marker.markers] == [0, 1, 2, 3]
    assert all(m.header.frame_id == "map" for m in marker.markers)
    # the records: each real position (the true pose the agent used) inside its cell at every
    # step, checked here; cells disjoint; vehicle 2 braked to hold once silent
    rec = {n: [json.loads(l) for l in (work / f"agent-{n}.jsonl").read_text().splitlines()]
           for n in (1, 2)}
    assert len(rec[1]) == len(rec[2]) == 61
    for a, b in zip(rec[1], rec[2]):
        assert separated(a["cell"], b["cell"]), a["k"]
        for line in (a, b):
            if not line.get("pose_missing"):
                assert inside(line["real"], line["cell"]), (line["agent"], line["k"])
    # what rosbags decoded is what the agents computed: every command, nominal and cell of
    # the records, to the bit (float64; the cell's float32 vertices as float32)
    f32 = lambda v: struct.unpack("<f", struct.pack("<f", v))[0]
    for n in (1, 2):
        sent = {(m.twist.linear.x, m.twist.linear.y)
                for m in decoded[f"/gvdeploy/agent_{n}/cmd_vel"]}
        nominals = {(m.pose.position.x, m.pose.position.y)
                    for m in decoded[f"/gvdeploy/agent_{n}/nominal"]}
        cells = {tuple((p.x, p.y) for p in m.polygon.points)
                 for m in decoded[f"/gvdeploy/agent_{n}/cell"]}
        for line in rec[n]:
            assert tuple(line["command"]) in sent, (n, line["k"])
            assert tuple(line["nominal"]) in nominals, (n, line["k"])
            assert tuple((f32(x), f32(y)) for x, y in line["cell"]) in cells, (n, line["k"])
    missing = [l["k"] for l in rec[2] if l.get("pose_missing")]
    window = (SILENT[0] / TS - 1, SILENT[1] / TS + 1)
    assert missing and all(window[0] <= k <= window[1] for k in missing), missing
    assert len(missing) >= 15, missing
    assert not any(l.get("pose_missing") for l in rec[1][2:])
    # held: vehicle 2's whole path while silent stays in every cell it was given then, and its
    # agent brakes it to rest
    v2 = vehicles[1]
    during = [(x, y) for ns, x, y in v2.log if v2.silent_from <= ns <= v2.silent_until]
    for line in rec[2]:
        if line.get("pose_missing"):
            assert all(inside(p, line["cell"]) for p in during[::10]), line["k"]
    speeds = [abs(l["command"][0]) + abs(l["command"][1]) for l in rec[2] if l.get("pose_missing")]
    assert speeds[-1] < 1e-3, speeds
    # both deployed: each real position at its Chebyshev centre, up to its bias
    for n, v in ((1, vehicles[0]), (2, vehicles[1])):
        cx, cy = rec[n][-1]["chebyshev"]
        bx, by = BIAS[n]
        assert abs(v.x[0] + bx - cx) < 0.05 and abs(v.x[1] + by - cy) < 0.05, (n, v.x, (cx, cy))
    x = vehicles[0].x
    cx, cy = rec[1][-1]["chebyshev"]
    bx, by = BIAS[1]
    print(
        f"ros2 client: {len(graph)} agent tokens, {sum(map(len, decoded.values()))} messages "
        f"decoded on {len(decoded)} topics; vehicle 2 silent from step {min(missing)} "
        f"({len(missing)} steps held, last command {speeds[-1]:.2e} m/s); vehicle 1 at "
        f"({x[0]:.3f}, {x[1]:.3f}), centre - bias ({cx - bx:.3f}, {cy - by:.3f})"
    )
