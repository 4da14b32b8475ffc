#!/usr/bin/env python3
"""The loss campaign of docs/benchmarks.md ("Heavy message loss"): `gvdeploy run --transport
zenoh` of the paper and of examples/fleet16.toml under loss and jitter, both clocks, seeded,
each run judged twice:

- by the monitor (the run's exit code and summary.json: every real position in the cell its
  agent used), and
- by an exact check written here, sharing no code with gvdeploy: at every step, every agent's
  real position, and every vertex of the cell it used, against the exact guaranteed Voronoi cell
  of the true nominal rectangles of that step (the inequality max|p - R_i| <= min|p - R_j| for
  every other agent j, computed from the rectangles' corners and edges, plus the workspace).

Every run must finish, lockstep within its bound (a step waits at most its deadline per missing
neighbour), and pass the exact check; a monitor breach (an agent's tube left the cell it used:
its own guarantee, not the fleet's) is reported, and fails the campaign with --strict. The table
and the figure give the deployment's final distance to its centres against loss. Run it inside
a private network namespace (loopback only), e.g.

    unshare -rn sh -c "ip link set lo up && python3 scripts/loss_campaign.py --bin-dir target/release --csv loss.csv --svg loss.svg"

--in-process runs the same cases without a transport (`gvdeploy run --loss …`: the library's
protocol, which a lockstep run over Zenoh equals to the bit; seconds instead of minutes), so that
a campaign of thousands of runs fits on one machine: e.g. --in-process --seeds 1-200. Each row
also gives the convergence time (the first time from which every nominal stays within 0.1 m of
its cell's Chebyshev centre; empty when the run ends before) and the braked fraction of the
agent-steps.

--quick is the short runs that CI makes (scripts/test.sh); --full adds jitter 0 and 200 ms and a
second seed to every loss (120 runs, about an hour); --jitters, --seeds and --clocks run a slice
of it (e.g. --jitters 200, --clocks realtime). --point-masses adds the paper as shipped on the
point mass (`--plant integrator`) at every loss. --ack-steps N runs every fleet with that window
of the acknowledged-motion rule instead of its default, --leash M|off with that leash (every
fleet flies its default leash under loss: docs/protocol.md, "The leash"). At the end, per
scenario and loss, how many runs converged and by when. --burst-steps N and --mute N@T+D apply
gvdeploy's options of those names to every run (losses in bursts of 1 to N steps; agent N
silent for D seconds). CI runs --quick --strict over Zenoh and the leash's campaign in process
(scripts/test.sh; in process a jitter under one period changes nothing, so one is enough):

    python3 scripts/loss_campaign.py --in-process --strict --point-masses --losses 0.1,0.3,0.6 \
        --jitters 80 --seeds 1-10
    python3 scripts/loss_campaign.py --in-process --strict --point-masses --losses 0.1,0.3,0.6 \
        --jitters 80 --seeds 1-3 --burst-steps 10 --mute 2@10+5
"""

import argparse
import bisect
import csv
import itertools
import json
import math
import os
import statistics
import subprocess
import sys
import shutil
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def mindist(p, c, h):
    """Distance from point p to the rectangle of centre c and half-extents h."""
    dx = max(abs(p[0] - c[0]) - h[0], 0.0)
    dy = max(abs(p[1] - c[1]) - h[1], 0.0)
    return math.hypot(dx, dy)


def maxdist(p, c, h):
    """Largest distance from point p to the rectangle (its farthest corner)."""
    return math.hypot(abs(p[0] - c[0]) + h[0], abs(p[1] - c[1]) + h[1])


def exact_margin(p, i, nominals, halves, box, by_x=None):
    """How far p is inside agent i's exact guaranteed cell (negative: outside), in metres of
    the inequality's slack; the workspace is the box (lo, hi). With `by_x` (the agents sorted by
    their nominal's x, from `sorted_by_x`) only the agents that can lower the minimum are
    visited, outwards from p's x: the same value, in a large fleet much sooner."""
    own = maxdist(p, nominals[i], halves[i])
    (lx, ly), (hx, hy) = box
    best = min(p[0] - lx, hx - p[0], p[1] - ly, hy - p[1])
    if by_x is None:
        m = min(
            (mindist(p, nominals[j], halves[j]) - own for j in range(len(nominals)) if j != i),
            default=math.inf,
        )
        return min(m, best)
    keys, order, hx_max = by_x
    start = bisect.bisect_left(keys, p[0])
    left, right = start - 1, start
    # mindist(p, j) >= |x_j - p_x| - hx_j >= |x_j - p_x| - hx_max: a side ends where that bound
    # less own reaches the best margin so far
    while left >= 0 or right < len(keys):
        for side in (0, 1):
            k = left if side == 0 else right
            if k < 0 or k >= len(keys):
                continue
            if abs(keys[k] - p[0]) - hx_max - own >= best:
                if side == 0:
                    left = -1
                else:
                    right = len(keys)
                continue
            j = order[k]
            if j != i:
                best = min(best, mindist(p, nominals[j], halves[j]) - own)
            if side == 0:
                left -= 1
            else:
                right += 1
    return best


def sorted_by_x(nominals, halves):
    """The agents sorted by their nominal's x: (the x's, the agents' indices, the largest
    x half-extent), for `exact_margin`."""
    order = sorted(range(len(nominals)), key=lambda j: nominals[j][0])
    return [nominals[j][0] for j in order], order, max((h[0] for h in halves), default=0.0)


def judge(out):
    """The exact check of one run: (smallest margin of a real position, smallest margin of a
    cell vertex, steps checked)."""
    summary = json.loads((out / "summary.json").read_text())
    halves = summary["half_extents"]
    xs = [v[0] for v in summary["workspace"]]
    ys = [v[1] for v in summary["workspace"]]
    box = ((min(xs), min(ys)), (max(xs), max(ys)))
    real_min, vertex_min, steps = math.inf, math.inf, 0
    with open(out / "steps.jsonl") as f:
        for line in f:
            rec = json.loads(line)
            agents = rec["agents"]
            nominals = [a["nominal"] for a in agents]
            by_x = sorted_by_x(nominals, halves)
            for i, a in enumerate(agents):
                real_min = min(real_min, exact_margin(a["real"], i, nominals, halves, box, by_x))
                for v in a["cell"]:
                    vertex_min = min(vertex_min, exact_margin(v, i, nominals, halves, box, by_x))
            steps += 1
    return real_min, vertex_min, steps


def convergence(out, tol=0.1):
    """The first time from which every nominal stays within `tol` of its cell's Chebyshev centre
    (None when the last step is still farther)."""
    settled, last = None, None
    with open(out / "steps.jsonl") as f:
        for line in f:
            rec = json.loads(line)
            last = rec["t"]
            far = max(
                math.dist(a["nominal"], a["chebyshev"]) if a["chebyshev"] else math.inf
                for a in rec["agents"]
            )
            if far > tol:
                settled = None
            elif settled is None:
                settled = rec["t"]
    return settled if last is not None else None


def final_distance(summary):
    d = [a["dist_nominal_chebyshev"] for a in summary["final"]]
    d = [x if x is not None else math.inf for x in d]
    return sum(d) / len(d), max(d)


def figure(rows):
    """An SVG line plot (no plotting library needed): mean final distance of the nominals to
    their Chebyshev centres against loss, one line per scenario and clock."""
    series = {}
    for r in rows:
        key = f"{r['scenario']} {r['clock']}"
        series.setdefault(key, {}).setdefault(r["loss"], []).append(r["final_mean_dist_m"])
    w, h, m = 640, 400, 60
    ymax = max(max(sum(v) / len(v) for v in s.values()) for s in series.values())
    ymax = max(0.5, math.ceil(ymax * 2) / 2)
    sx = lambda x: m + x / 0.8 * (w - 2 * m)
    sy = lambda y: h - m - y / ymax * (h - 2 * m)
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<line x1="{m}" y1="{h-m}" x2="{w-m}" y2="{h-m}" stroke="black"/>',
           f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h-m}" stroke="black"/>']
    for i in range(5):
        x = i * 0.2
        out.append(f'<text x="{sx(x):.1f}" y="{h-m+18}" text-anchor="middle">{x:.1f}</text>')
    for i in range(int(ymax * 2) + 1):
        y = i * 0.5
        out.append(f'<text x="{m-8}" y="{sy(y)+4:.1f}" text-anchor="end">{y:.1f}</text>')
        out.append(f'<line x1="{m}" y1="{sy(y):.1f}" x2="{w-m}" y2="{sy(y):.1f}" stroke="#ddd"/>')
    out.append(f'<text x="{w/2}" y="{h-15}" text-anchor="middle">loss (probability a broadcast is lost on a link)</text>')
    out.append(f'<text x="15" y="{h/2}" text-anchor="middle" transform="rotate(-90 15 {h/2})">mean final |nominal - Chebyshev centre| (m)</text>')
    for k, (key, pts) in enumerate(sorted(series.items())):
        c = colours[k % len(colours)]
        xy = sorted((x, sum(v) / len(v)) for x, v in pts.items())
        path = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in xy)
        out.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="2"/>')
        for x, y in xy:
            out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3" fill="{c}"/>')
        out.append(f'<text x="{m+10}" y="{m+16*k}" fill="{c}">{key}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def matrix(quick, full, scenarios=("paper.toml", "fleet16.toml"), jitters=None, seeds=None,
           point_masses=False, clocks=None, losses=None):
    clocks = clocks or ["lockstep", "realtime"]
    if quick:
        cases = []
        for sc, clock in itertools.product(scenarios, clocks):
            for loss, jitter in [(0.0, 0), (0.2, 80), (0.3, 80), (0.6, 80), (0.8, 200)]:
                cases.append((sc, clock, loss, jitter, 11, None))
        # the paper as shipped on the point mass (`--plant integrator`)
        if "paper.toml" in scenarios:
            cases += [("paper.toml", c, loss, 80, 11, "integrator") for c in clocks for loss in (0.3, 0.6)]
        return cases, 6.0
    cases = []
    jitters = jitters or ([0, 80, 200] if full else [80])
    seeds = seeds or ([11, 12] if full else [11])
    plants = [None]
    if point_masses:
        plants.append("integrator")
    for sc, clock, plant in itertools.product(scenarios, clocks, plants):
        if plant and sc != "paper.toml":
            continue
        for loss in losses or [0.0, 0.2, 0.4, 0.6, 0.8]:
            for jitter in jitters:
                for seed in seeds:
                    cases.append((sc, clock, loss, jitter, seed, plant))
    return cases, None




def run_case(bin_dir, work, case, duration, deadline_ms, ack_steps=None, in_process=False, leash=None,
             extra=()):
    """One case (scenario, clock, loss, jitter, seed, plant: None for the scenario's own)."""
    sc, clock, loss, jitter, seed, plant = case
    name = f"{Path(sc).stem}-{plant or 'default'}-{clock}-{loss}-{jitter}-{seed}"
    out = work / name
    # the plant case is the scenario as shipped on another plant (`--plant`), nothing else changed
    scenario = ROOT / "examples" / sc
    cmd = [
        str(bin_dir / "gvdeploy"), "run", str(scenario), "--clock", clock,
        "--loss", str(loss), "--jitter-ms", str(jitter), "--fault-seed", str(seed),
        "--out", str(out), "--quiet",
    ]
    if not in_process:
        cmd += ["--transport", "zenoh", "--deadline-ms", str(deadline_ms)]
    if duration is not None:
        cmd += ["--duration", str(duration)]
    if ack_steps is not None:
        cmd += ["--ack-steps", str(ack_steps)]
    if plant:
        cmd += ["--plant", plant]
    if leash is not None:
        cmd += ["--leash", leash]
    cmd += list(extra)
    env = dict(os.environ, GVDEPLOY_BIN_DIR=str(bin_dir))
    t0 = time.monotonic()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3600)
    wall = time.monotonic() - t0
    return name, out, p, wall


def deploy_figure(rows):
    """An SVG of three panels against loss, one line per scenario (both clocks together; runs over
    a transport apart): the median time to converge of the runs that did, the share of runs that
    did, and the mean share of agent-steps braked; the key below them."""
    series = {}
    for r in rows:
        c = r["converged_s"]
        # runs over a transport are drawn apart, beside the in-process ones
        over = r.get("transport", "local")
        key = r["scenario"] + ("" if over == "local" else f" ({over}, {r['clock']})")
        series.setdefault(key, {}).setdefault(float(r["loss"]), []).append(
            (float(c) if c not in (None, "") else None, float(r.get("braked_fraction") or 0.0)))
    w, h, m, gap, key_h = 1320, 380, 60, 80, 28
    pw = (w - 2 * m - 2 * gap) / 3
    done = [c for s in series.values() for v in s.values() for c, _ in v if c is not None]
    tmax = max(10.0, math.ceil(max(done, default=30.0) / 10) * 10)
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h + key_h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h + key_h}" fill="white"/>']
    def median_done(v):
        d = [c for c, _ in v if c is not None]
        return statistics.median(d) if d else None
    panels = [(m, tmax, "converged by, median of the runs that did (s)", median_done, 10.0),
              (m + pw + gap, 1.0, "share of runs converged", lambda v: sum(c is not None for c, _ in v) / len(v), 0.25),
              (m + 2 * (pw + gap), 1.0, "share of agent-steps braked, mean", lambda v: sum(b for _, b in v) / len(v), 0.25)]
    for x0, ymax, label, stat, tick in panels:
        sx = lambda x, x0=x0: x0 + x / 0.9 * pw
        sy = lambda y, ymax=ymax: h - m - y / ymax * (h - 2 * m)
        out.append(f'<line x1="{x0}" y1="{h-m}" x2="{x0+pw}" y2="{h-m}" stroke="black"/>')
        out.append(f'<line x1="{x0}" y1="{m}" x2="{x0}" y2="{h-m}" stroke="black"/>')
        for i in range(10):
            out.append(f'<text x="{sx(i * 0.1):.1f}" y="{h-m+18}" text-anchor="middle">{i * 0.1:.1f}</text>')
        for i in range(int(round(ymax / tick)) + 1):
            y = i * tick
            out.append(f'<text x="{x0-8}" y="{sy(y)+4:.1f}" text-anchor="end">{y:g}</text>')
            out.append(f'<line x1="{x0}" y1="{sy(y):.1f}" x2="{x0+pw}" y2="{sy(y):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{x0+pw/2}" y="{h-15}" text-anchor="middle">loss (probability a broadcast is lost on a link)</text>')
        out.append(f'<text x="{x0+pw/2}" y="{m-20}" text-anchor="middle">{label}</text>')
        for k, (key, pts) in enumerate(sorted(series.items())):
            c = colours[k % len(colours)]
            xy = [(x, stat(v)) for x, v in sorted(pts.items())]
            xy = [(x, y) for x, y in xy if y is not None]
            path = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in xy)
            out.append(f'<polyline points="{path}" fill="none" stroke="{c}" stroke-width="2"/>')
            for x, y in xy:
                out.append(f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3" fill="{c}"/>')
    # one key, in a row below the panels
    x = m
    for k, key in enumerate(sorted(series)):
        c = colours[k % len(colours)]
        out.append(f'<line x1="{x}" y1="{h + 8}" x2="{x + 24}" y2="{h + 8}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{x + 30}" y="{h + 12}">{key}</text>')
        x += 30 + 7 * len(key) + 24
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin-dir", default="target/release", help="where gvdeploy and its agents are")
    ap.add_argument("--quick", action="store_true", help="CI's short runs")
    ap.add_argument("--full", action="store_true", help="every jitter and two seeds per loss")
    ap.add_argument("--strict", action="store_true", help="a monitor breach fails the campaign")
    ap.add_argument("--svg", help="draw the final distance to the centres against loss here")
    ap.add_argument("--deploy-svg", help="draw the time to converge and the share converged against loss here")
    ap.add_argument("--from-csv", help="draw the figures from this table of an earlier campaign, run nothing")
    ap.add_argument("--out", help="keep every run here (default: a temporary directory that keeps only the failed runs)")
    ap.add_argument("--csv", help="write the table here")
    ap.add_argument("--deadline-ms", type=int, default=150)
    ap.add_argument("--ack-steps", type=int, help="the acknowledged-motion rule's window (default: gvdeploy's)")
    ap.add_argument("--scenarios", default="paper.toml,fleet16.toml", help="examples to run, comma-separated")
    ap.add_argument("--jitters", help="jitters (ms) of every loss, comma-separated (default 80; --full: 0,80,200)")
    ap.add_argument("--point-masses", action="store_true", help="also the paper as shipped on model (1) (--plant integrator) at every loss")
    ap.add_argument("--leash", help="every fleet with this leash (metres, or off; default: gvdeploy's)")
    ap.add_argument("--burst-steps", type=int, help="every run's losses in bursts of 1 to N steps")
    ap.add_argument("--mute", help="every run with agent N silent from T for D seconds (N@T+D)")
    ap.add_argument("--seeds", help="fault seeds of every loss, comma-separated (default 11; --full: 11,12)")
    ap.add_argument("--clocks", help="clocks to run, comma-separated (default lockstep,realtime)")
    ap.add_argument("--losses", help="loss probabilities, comma-separated (default 0,0.2,0.4,0.6,0.8)")
    ap.add_argument("--in-process", action="store_true", help="the same runs without a transport (the library's protocol)")
    a = ap.parse_args()
    if a.from_csv:
        with open(a.from_csv, newline="") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            r["loss"], r["final_mean_dist_m"] = float(r["loss"]), float(r["final_mean_dist_m"])
        if a.svg:
            Path(a.svg).write_text(figure(rows))
        if a.deploy_svg:
            Path(a.deploy_svg).write_text(deploy_figure(rows))
        return
    bin_dir = Path(a.bin_dir).resolve()
    work = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix="gvdeploy-loss-"))
    work.mkdir(parents=True, exist_ok=True)
    scenarios = [s for s in a.scenarios.split(",") if s]
    def ints(text):
        """Comma-separated integers, each a number or a range A-B."""
        if not text:
            return None
        out = []
        for v in (v for v in text.split(",") if v):
            lo, _, hi = v.partition("-")
            out += list(range(int(lo), int(hi or lo) + 1))
        return out
    if a.quick and (a.jitters or a.seeds or a.clocks or a.losses):
        sys.exit("loss_campaign.py: --jitters, --seeds, --clocks and --losses do not apply to --quick (its cases are fixed)")
    losses = [float(v) for v in a.losses.split(",") if v] if a.losses else None
    if losses and not all(0.0 <= v < 1.0 for v in losses):
        sys.exit(f"loss_campaign.py: --losses {a.losses}: each must be in [0, 1)")
    clocks = [c for c in (a.clocks or "").split(",") if c] or None
    if clocks and not set(clocks) <= {"lockstep", "realtime"}:
        sys.exit(f"loss_campaign.py: --clocks {a.clocks}: each must be lockstep or realtime")
    cases, duration = matrix(a.quick, a.full, scenarios, ints(a.jitters), ints(a.seeds), a.point_masses, clocks, losses)
    extra = (["--burst-steps", str(a.burst_steps)] if a.burst_steps else []) + (["--mute", a.mute] if a.mute else [])
    rows, failures, monitor_breaches = [], [], []
    for case in cases:
        plant = case[5]
        name, out, p, wall = run_case(bin_dir, work, case, duration, a.deadline_ms, a.ack_steps, a.in_process, a.leash,
                                      extra)
        if p.returncode not in (0, 3) or not (out / "summary.json").is_file():
            failures.append(f"{name}: exit {p.returncode}: {p.stderr.strip()[-300:]} (kept in {out})")
            continue
        summary = json.loads((out / "summary.json").read_text())
        real_min, vertex_min, steps = judge(out)
        n = len(summary["final"])
        bound = 20.0 + steps * a.deadline_ms * 1e-3 * max(n - 1, 1)
        mean_d, max_d = final_distance(summary)
        t = summary.get("transport") or {
            "steps_per_second": 0.0, "kept_cells": 0, "braked_steps": 0, "stale_broadcasts": 0,
        }
        row = {
            "scenario": Path(case[0]).stem + ("-integrator" if plant else ""),
            "clock": case[1], "loss": case[2], "jitter_ms": case[3], "seed": case[4],
            "agents": n, "steps": steps, "wall_s": round(wall, 2),
            "steps_per_s": round(t["steps_per_second"], 2),
            "monitor_margin_m": summary["min_cell_margin"],
            "exact_real_margin_m": round(real_min, 6),
            "exact_vertex_margin_m": round(vertex_min, 9),
            "ack_steps": t.get("ack_steps"),
            "leash_m": t.get("leash_m"),
            "kept_cells": t["kept_cells"], "braked_steps": t["braked_steps"],
            "stale": t["stale_broadcasts"],
            "fallback_steps": summary["fallback_steps"],
            "final_mean_dist_m": round(mean_d, 4), "final_max_dist_m": round(max_d, 4),
            "converged_s": convergence(out),
            "braked_fraction": round(t["braked_steps"] / max(steps * n, 1), 4),
            "transport": "local" if a.in_process else "zenoh",
        }
        rows.append(row)
        bad = []
        if p.returncode != 0 or not summary["safe"]:
            breach = f"{name}: monitor: exit {p.returncode}, margin {summary['min_cell_margin']}"
            (bad.append if a.strict else monitor_breaches.append)(breach)
        if real_min < -1e-9:
            bad.append(f"exact check: a real position {real_min:.4f} m outside its exact cell")
        # the cells' chord construction rounds a vertex up to 1.9e-7 m past the exact boundary
        # (crates/gvdeploy/tests/kept_cells.rs): 1e-6 m is rounding, more is a breach
        if vertex_min < -1e-6:
            bad.append(f"exact check: a cell vertex {vertex_min:.2e} m outside its exact cell")
        if case[1] == "lockstep" and wall > bound:
            bad.append(f"lockstep took {wall:.1f} s, bound {bound:.1f} s")
        if bad:
            failures.append(f"{name}: " + "; ".join(bad) + f" (kept in {out})")
        elif not a.out and p.returncode == 0 and summary["safe"]:
            # a campaign of thousands of runs would fill the disk: only failed runs are kept
            shutil.rmtree(out, ignore_errors=True)
        print(json.dumps(row), flush=True)
    if a.csv and rows:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    if a.svg and rows:
        Path(a.svg).write_text(figure(rows))
    if a.deploy_svg and rows:
        Path(a.deploy_svg).write_text(deploy_figure(rows))
    if not a.out and not any(work.iterdir()):
        work.rmdir()
    groups = {}
    for r in rows:
        groups.setdefault((r["scenario"], r["loss"]), []).append(r["converged_s"])
    for (sc, loss), conv in sorted(groups.items()):
        done = [c for c in conv if c is not None]
        print(f"{sc} at loss {loss}: converged in {len(done)} of {len(conv)} runs"
              + (f", by {max(done):.1f} s at the latest" if done else ""), flush=True)
    print(f"{len(rows)} runs judged, {len(failures)} failed, {len(monitor_breaches)} monitor breaches", flush=True)
    for b in monitor_breaches:
        print("MONITOR", b, flush=True)
    for f in failures:
        print("FAILED", f, flush=True)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
