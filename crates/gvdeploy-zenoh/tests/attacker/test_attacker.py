"""Attackers on a fleet's router, written with PyPI's eclipse-zenoh and cryptography (no gvdeploy
code), against `gvdeploy run --transport zenoh` (paper, integrator, 10 ms delay per broadcast so
that the run lasts long enough to be attacked), secured as by default: mutual TLS over QUIC, the
router's access control, signed broadcasts.

- Without the fleet's credentials (no certificate; a certificate of the attacker's own authority
  named agent-2; plain TCP) a client cannot connect at all, in lockstep and in real time, and
  the runs fly exactly as without it (lockstep: steps.jsonl byte-identical; real time: every
  nominal position within 1e-9 m of the lockstep run's).
- With agent 3's credentials (its certificate and its signing key, stolen from the run's key
  directory) a client hears agent 2's broadcasts and, for each, publishes as agent 2 a forgery
  signed with agent 3's key, the same unsigned, one for the next step, a replay twelve steps
  old, and floods for a step far ahead and of copies of the genuine one. The router's access
  control refuses every one of them (the agents refuse nothing: nothing arrives); with the
  access control off (--no-acl), the signatures refuse them, counted by reason. Both runs fly
  exactly as without the attacker.

Run by scripts/test.sh inside a private network namespace (loopback only), with
GVDEPLOY_BIN_DIR naming the directory of gvdeploy, gvdeploy-agent and gvdeploy-router.
"""

import datetime
import json
import os
import queue
import re
import socket
import struct
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import zenoh
from cryptography import x509
from cryptography.hazmat.primitives import hashes, serialization
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
from cryptography.x509.oid import NameOID
import ipaddress

BIN = Path(os.environ.get("GVDEPLOY_BIN_DIR", "target/debug"))
PAPER = Path(__file__).resolve().parents[4] / "examples" / "paper.toml"


def free_udp_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def run(out, port, *extra):
    return subprocess.Popen(
        [BIN / "gvdeploy", "run", PAPER, "--plant", "integrator", "--transport", "zenoh",
         "--router", f"quic/127.0.0.1:{port}", "--out", out, "--quiet",
         # a fault injected: the fleet flies its leash, with or without the attacker
         "--delay-ms", "10", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        env={**os.environ, "GVDEPLOY_BIN_DIR": str(BIN)},
    )


def finish(p):
    assert p.wait(timeout=300) == 0, p.stderr.read().decode()


def client_config(endpoint, tls=None):
    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("connect/timeout_ms", "500")
    if tls:
        for k, v in tls.items():
            conf.insert_json5(f"transport/link/tls/{k}", json.dumps(v))
    return conf


def impostor(work):
    """An authority of the attacker's own and a certificate from it named agent-2."""
    key = ec.generate_private_key(ec.SECP256R1())
    now = datetime.datetime.now(datetime.timezone.utc)
    name = lambda cn: x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, cn)])
    ca = (x509.CertificateBuilder().subject_name(name("gvdeploy fleet authority"))
          .issuer_name(name("gvdeploy fleet authority")).public_key(key.public_key())
          .serial_number(1).not_valid_before(now - datetime.timedelta(days=1))
          .not_valid_after(now + datetime.timedelta(days=1))
          .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
          .sign(key, hashes.SHA256()))
    leaf_key = ec.generate_private_key(ec.SECP256R1())
    leaf = (x509.CertificateBuilder().subject_name(name("agent-2")).issuer_name(ca.subject)
            .public_key(leaf_key.public_key()).serial_number(2)
            .not_valid_before(now - datetime.timedelta(days=1))
            .not_valid_after(now + datetime.timedelta(days=1))
            .add_extension(x509.SubjectAlternativeName(
                [x509.IPAddress(ipaddress.ip_address("127.0.0.1"))]), critical=False)
            .sign(key, hashes.SHA256()))
    pem = serialization.Encoding.PEM
    (work / "fake-ca.crt").write_bytes(ca.public_bytes(pem))
    (work / "fake.crt").write_bytes(leaf.public_bytes(pem))
    (work / "fake.key").write_bytes(leaf_key.private_bytes(
        pem, serialization.PrivateFormat.PKCS8, serialization.NoEncryption()))
    return {
        "root_ca_certificate": str(work / "fake-ca.crt"),
        "connect_certificate": str(work / "fake.crt"),
        "connect_private_key": str(work / "fake.key"),
        "enable_mtls": True,
    }


def nominals(path):
    return [[a["nominal"] for a in json.loads(line)["agents"]]
            for line in path.read_text().splitlines()]


def gate_crasher(port, work, stop, tries):
    """Keeps trying to join the router without the fleet's credentials."""
    ways = {
        "no certificate": client_config(f"quic/127.0.0.1:{port}",
                                        {"root_ca_certificate": str(work / "fake-ca.crt")}),
        "own authority": client_config(f"quic/127.0.0.1:{port}", impostor(work)),
        "plain tcp": client_config(f"tcp/127.0.0.1:{port}"),
    }
    while not stop.is_set():
        for way, conf in ways.items():
            try:
                s = zenoh.open(conf)
            except Exception:
                tries[way] = tries.get(way, 0) + 1
                continue
            s.close()
            tries["joined"] = tries.get("joined", 0) + 1


def test_a_client_without_the_fleets_credentials_cannot_connect():
    work = Path(tempfile.mkdtemp(prefix="gvdeploy-gate-"))
    impostor(work)
    # lockstep does not sleep the injected delay: a long run, attacked for seconds
    for clock, extra in (("lockstep", ("--duration", "400")), ("realtime", ())):
        clean = work / f"clean-{clock}"
        finish(run(clean, free_udp_port(), *extra))
        port = free_udp_port()
        attacked = run(work / clock, port, "--clock", clock, *extra)
        stop, tries = threading.Event(), {}
        t = threading.Thread(target=gate_crasher, args=(port, work, stop, tries), daemon=True)
        t.start()
        try:
            finish(attacked)
        finally:
            stop.set()
            t.join()
        assert "joined" not in tries, tries
        assert all(tries.get(w, 0) >= 2 for w in ("no certificate", "own authority", "plain tcp")), tries
        if clock == "lockstep":
            for f in ("steps.jsonl", "positions.csv"):
                assert (clean / f).read_bytes() == (work / clock / f).read_bytes(), f
        a, b = nominals(clean / "steps.jsonl"), nominals(work / clock / "steps.jsonl")
        assert len(a) == len(b)
        worst = max(abs(p - q) for sa, sb in zip(a, b) for pa, pb in zip(sa, sb)
                    for p, q in zip(pa, pb))
        assert worst <= 1e-9, (clock, worst)
        s = json.loads((work / clock / "summary.json").read_text())["transport"]
        assert s["security"] == "mutual-tls+acl+signed", s
        print(f"{clock}: refused connections {tries}; nominals within {worst:.1e} m "
              f"of the run without the attacker")


class Insider:
    """A client holding agent 3's certificate and signing key, speaking for agent 2."""

    def __init__(self, port, out, flood):
        self.port, self.out, self.flood = port, out, flood
        self.sent, self.heard, self.mine = 0, 0, set()
        self.history, self.stop, self.errors = [], False, []
        self.inbox = queue.Queue()

    def connect(self):
        # the run's keys, made in its staging directory until the run ends; acl.json is
        # written last (waiting for the keys alone once read it before it was there)
        names = ("ca.crt", "agent-3.crt", "agent-3-tls.key", "agent-3.key", "acl.json")
        for _ in range(3000):
            found = list(self.out.glob(".gvdeploy-partial-*/agents/keys"))
            files = [found[0] / f for f in names] if found else []
            if files and all(f.is_file() and f.stat().st_size > 0 for f in files):
                break
            time.sleep(0.01)
        seed = bytes.fromhex(files[3].read_text().strip())
        # the fleet id, as agent 3's machine knows it (its --fleet; here from the run's acl.json)
        acl = files[4].read_text()
        self.root = re.search(r"gvdeploy/[0-9a-f]{16}", acl).group(0)
        self.signer = Ed25519PrivateKey.from_private_bytes(seed)
        conf = client_config(f"quic/127.0.0.1:{self.port}", {
            "root_ca_certificate": str(files[0]),
            "connect_certificate": str(files[1]),
            "connect_private_key": str(files[2]),
            "enable_mtls": True,
        })
        for _ in range(300):
            try:
                return zenoh.open(conf)
            except Exception:  # the router is not up yet
                time.sleep(0.01)
        raise RuntimeError("the router never came up")

    def on_sample(self, sample):
        # forged on another thread: a put from inside Zenoh's callback would hold its receiver
        key, payload = str(sample.key_expr), bytes(sample.payload)
        # agent 2's (ids from 0 on the wire), not the insider's own puts coming back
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
        wire = payload[:-64]  # the broadcast (224 bytes, version 7), without its signature
        step = struct.unpack_from("<Q", wire, 16)[0]
        x, y = struct.unpack_from("<dd", wire, 32)
        moved = bytearray(wire)
        struct.pack_into("<dd", moved, 32, x + 1.0, y - 1.0)
        ahead = bytearray(moved)
        struct.pack_into("<Q", ahead, 16, step + 50)
        nxt = bytearray(moved)
        struct.pack_into("<Q", nxt, 16, step + 1)
        sign = lambda m: bytes(m) + self.signer.sign(bytes(m))
        # signed by agent 3 for this step and (before agent 2 sends it) the next; unsigned; a
        # genuine broadcast twelve steps old (older than any agent keeps)
        out = [sign(moved), sign(nxt), bytes(moved)]
        if len(self.history) > 12:
            out.append(self.history[-12])
        out += [sign(ahead)] * self.flood  # a flood for a step out of reach
        out += [payload] * self.flood  # copies of the genuine one
        self.history.append(payload)
        self.mine.update(out)
        for p in out:
            self.session.put(key, p)
        self.sent += len(out)

    def attack(self):
        try:
            self.session = self.connect()
            # what agent 3 may hear (the router refuses wider subscriptions)
            self.sub = self.session.declare_subscriber(f"{self.root}/broadcast/*", self.on_sample)
        except Exception as e:  # kept for the test to show
            self.errors.append(repr(e))
            return
        self.forger()


def insider_attack(acl):
    work = Path(tempfile.mkdtemp(prefix="gvdeploy-insider-"))
    extra = [] if acl else ["--no-acl"]
    clean = run(work / "clean", free_udp_port(), *extra)
    finish(clean)
    port = free_udp_port()
    attacked = run(work / "attacked", port, *extra)
    insider = Insider(port, work / "attacked", flood=20)
    t = threading.Thread(target=insider.attack, daemon=True)
    t.start()
    try:
        finish(attacked)
    finally:
        insider.stop = True
        t.join()
    assert not insider.errors, insider.errors[:3]
    # an open session would keep the interpreter from exiting
    insider.sub.undeclare()
    insider.session.close()
    assert insider.heard > 20, insider.heard
    for f in ("steps.jsonl", "positions.csv"):
        assert (work / "clean" / f).read_bytes() == (work / "attacked" / f).read_bytes(), f
    a = json.loads((work / "clean" / "summary.json").read_text())
    b = json.loads((work / "attacked" / "summary.json").read_text())
    r = b["transport"]["rejected"]
    for s in (a, b):
        s.pop("wall_time_s")
        s.pop("transport")
    assert a == b
    return insider, r


def test_agent_3s_credentials_cannot_speak_for_agent_2_past_the_router():
    insider, r = insider_attack(acl=True)
    # nothing reached an agent: the router dropped every put on agent 2's key
    assert r["unsigned"] == r["bad_signature"] == r["replayed"] == r["out_of_rate"] == 0, r
    print(f"access control: insider heard {insider.heard} of agent 2's broadcasts, sent "
          f"{insider.sent} as agent 2; the agents received none of them {r}")


def test_agent_3s_credentials_cannot_speak_for_agent_2_by_signature():
    insider, r = insider_attack(acl=False)
    for reason in ("unsigned", "bad_signature", "replayed", "out_of_rate"):
        assert r[reason] > 0, r
    assert r["first"][1] == 2, r
    print(f"signatures alone (--no-acl): insider heard {insider.heard}, sent {insider.sent} "
          f"as agent 2; the fleet refused {r}; steps.jsonl identical")
