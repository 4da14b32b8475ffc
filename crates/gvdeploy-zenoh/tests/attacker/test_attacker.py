"""An attacker on the fleet's router, written with PyPI's eclipse-zenoh (no gvdeploy code): it
connects with no credentials to the router of a `gvdeploy run --transport zenoh` (paper,
integrator, lockstep, 10 ms delay), learns the fleet id from the broadcasts it overhears, and for every
broadcast of agent 2 publishes a forged one (its nominal moved 1 m, the signature kept), the
same unsigned, a forgery for the next step, a replay of one twelve steps old, and floods of forged broadcasts for a step far
ahead and of copies of the genuine one. The fleet must refuse all of it, count each kind, and
fly exactly as without the attacker (steps.jsonl byte-identical).

Run by scripts/test.sh inside a private network namespace (loopback only), with
GVDEPLOY_BIN_DIR naming the directory of gvdeploy, gvdeploy-agent and gvdeploy-router.
"""

import json
import os
import queue
import socket
import struct
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import zenoh

BIN = Path(os.environ.get("GVDEPLOY_BIN_DIR", "target/debug"))
PAPER = Path(__file__).resolve().parents[4] / "examples" / "paper.toml"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(out, port):
    return subprocess.Popen(
        [BIN / "gvdeploy", "run", PAPER, "--plant", "integrator", "--transport", "zenoh",
         "--router", f"tcp/127.0.0.1:{port}", "--out", out, "--quiet",
         # 10 ms on every broadcast: the run lasts long enough for the attacker to join it
         # (without loss or jitter a lockstep run is the same with or without the delay)
         "--delay-ms", "10"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ, "GVDEPLOY_BIN_DIR": str(BIN)},
    )


class Attacker:
    def __init__(self, port, flood):
        self.port, self.sent, self.heard, self.flood = port, 0, 0, flood
        self.steps, self.mine = set(), set()
        self.history, self.stop, self.errors = [], False, []
        self.inbox = queue.Queue()

    def connect(self):
        conf = zenoh.Config()
        conf.insert_json5("mode", '"client"')
        conf.insert_json5("connect/endpoints", json.dumps([f"tcp/127.0.0.1:{self.port}"]))
        conf.insert_json5("scouting/multicast/enabled", "false")
        for _ in range(1000):
            try:
                return zenoh.open(conf)
            except Exception:  # the router is not up yet
                time.sleep(0.01)
        raise RuntimeError("the router never came up")

    def on_sample(self, sample):
        # forged on another thread: a put from inside Zenoh's callback would hold its receiver
        key, payload = str(sample.key_expr), bytes(sample.payload)
        # agent 2's (ids from 0 on the wire), not the attacker's own puts coming back
        if key.endswith("/broadcast/1") and payload not in self.mine:
            self.inbox.put((key, payload))

    def forger(self):
        while not self.stop:
            try:
                key, payload = self.inbox.get(timeout=0.1)
                self.forge(key, payload)
            except queue.Empty:
                continue
            except Exception as e:  # kept for the test to show
                self.errors.append(repr(e))

    def forge(self, key, payload):
        self.heard += 1
        wire, sig = payload[:128], payload[128:]
        step = struct.unpack_from("<Q", wire, 16)[0]
        x, y = struct.unpack_from("<dd", wire, 32)
        moved = bytearray(wire)
        struct.pack_into("<dd", moved, 32, x + 1.0, y - 1.0)
        ahead = bytearray(moved)
        struct.pack_into("<Q", ahead, 16, step + 50)
        nxt = bytearray(moved)
        struct.pack_into("<Q", nxt, 16, step + 1)
        # forged for this step and (before the agent sends it) the next, with its signature
        # kept; unsigned; a genuine broadcast twelve steps old (older than any agent keeps)
        out = [bytes(moved) + sig, bytes(nxt) + sig, bytes(moved)]
        if len(self.history) > 12:
            out.append(self.history[-12])
        out += [bytes(ahead) + sig] * self.flood  # a flood for a step out of reach
        out += [payload] * self.flood  # copies of the genuine one
        self.history.append(payload)
        self.mine.update(out)
        for p in out:
            self.session.put(key, p)
        self.sent += len(out)

    def attack(self):
        self.session = self.connect()
        self.sub = self.session.declare_subscriber("gvdeploy/**", self.on_sample)
        self.forger()


def test_an_attacker_without_credentials_changes_nothing():
    attack(flood=100)


def attack(flood):
    work = Path(tempfile.mkdtemp(prefix="gvdeploy-attack-"))
    clean = run(work / "clean", free_port())
    assert clean.wait(timeout=300) == 0, clean.stderr.read().decode()
    port = free_port()
    attacked = run(work / "attacked", port)
    attacker = Attacker(port, flood)
    t = threading.Thread(target=attacker.attack)
    t.start()
    assert attacked.wait(timeout=300) == 0, attacked.stderr.read().decode()
    attacker.stop = True
    t.join()
    # an open session would keep the interpreter from exiting
    attacker.sub.undeclare()
    attacker.session.close()
    assert not attacker.errors, attacker.errors[:3]
    assert attacker.heard > 20, attacker.heard
    for f in ("steps.jsonl", "positions.csv"):
        assert (work / "clean" / f).read_bytes() == (work / "attacked" / f).read_bytes(), f
    a = json.loads((work / "clean" / "summary.json").read_text())
    b = json.loads((work / "attacked" / "summary.json").read_text())
    r = b["transport"]["rejected"]
    for s in (a, b):
        s.pop("wall_time_s")
        s.pop("transport")
    assert a == b
    for reason in ("unsigned", "bad_signature", "replayed", "out_of_rate"):
        assert r[reason] > 0, r
    assert r["first"][1] == 2, r
    print(f"attacker: heard {attacker.heard} of agent 2's broadcasts, sent {attacker.sent} "
          f"(flood {flood} per step); "
          f"the fleet refused {r}; steps.jsonl identical to the run without it")
