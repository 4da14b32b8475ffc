#!/usr/bin/env python3
"""The scaling table and growth figure of docs/benchmarks.md.

Runs `cargo run --release --example scaling -- N START STEPS` (one fresh process per point, so
that each peak memory is its own) for N = 4 ... 100,000 on the jittered 3 m grid and from the
random feasible start, prints a Markdown table (setup, median step, per-agent step, peak
memory) and writes docs/figures/scaling.svg: per-step time and peak memory against N, log-log.

    python3 scripts/scaling.py [--max 100000] [--svg docs/figures/scaling.svg]
"""

import argparse
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SIZES = [4, 10, 100, 1000, 10_000, 100_000]


def run(n, start, steps):
    exe = ROOT / "target" / "release" / "examples" / "scaling"
    out = subprocess.run([str(exe), str(n), start, str(steps)], check=True,
                         capture_output=True, text=True).stdout.strip()
    f = out.split(",")
    return {"n": int(f[0]), "start": f[1], "setup": float(f[2]), "median": float(f[3]),
            "min": float(f[4]), "rss": float(f[5]), "safe": f[6] == "true"}


def svg(rows, path):
    """Two log-log panels (time per step, peak memory) against N, one line per start."""
    w, h, pad = 880, 380, 60
    panel = (w - 3 * pad) / 2
    colours = {"grid": "#1f77b4", "random": "#d62728"}
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
             'font-family="sans-serif" font-size="12">',
             f'<rect width="{w}" height="{h}" fill="white"/>']
    for k, (key, label, unit) in enumerate([("median", "time per control step", "s"),
                                            ("rss", "peak memory", "MiB")]):
        x0 = pad + k * (panel + pad)
        vals = [r[key] for r in rows]
        ns = [r["n"] for r in rows]
        lx = (math.log10(min(ns)), math.log10(max(ns)))
        ly = (math.floor(math.log10(min(vals))), math.ceil(math.log10(max(vals))))
        sx = lambda n: x0 + (math.log10(n) - lx[0]) / (lx[1] - lx[0]) * panel
        sy = lambda v: h - pad - (math.log10(v) - ly[0]) / (ly[1] - ly[0]) * (h - 2 * pad)
        parts.append(f'<rect x="{x0}" y="{pad}" width="{panel}" height="{h - 2 * pad}" '
                     'fill="none" stroke="black"/>')
        parts.append(f'<text x="{x0 + panel / 2}" y="{pad - 12}" text-anchor="middle">'
                     f'{label} [{unit}] against N (log-log)</text>')
        for e in range(ly[0], ly[1] + 1):
            y = sy(10 ** e)
            parts.append(f'<line x1="{x0}" x2="{x0 + panel}" y1="{y}" y2="{y}" stroke="#ddd"/>')
            parts.append(f'<text x="{x0 - 6}" y="{y + 4}" text-anchor="end">1e{e}</text>')
        for n in ns:
            parts.append(f'<text x="{sx(n)}" y="{h - pad + 16}" text-anchor="middle">{n}</text>')
        for start, colour in colours.items():
            pts = [(sx(r["n"]), sy(r[key])) for r in rows if r["start"] == start]
            if len(pts) > 1:
                d = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
                parts.append(f'<polyline points="{d}" fill="none" stroke="{colour}" '
                             'stroke-width="2"/>')
            for x, y in pts:
                parts.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3" fill="{colour}"/>')
        if key == "median":
            # slope-1 guide through the grid's 1000-agent point
            ref = next((r for r in rows if r["start"] == "grid" and r["n"] == 1000), None)
            if ref:
                a, b = min(ns), max(ns)
                line = [(sx(n), sy(ref["median"] * n / 1000)) for n in (a, b)]
                parts.append(f'<line x1="{line[0][0]:.1f}" y1="{line[0][1]:.1f}" '
                             f'x2="{line[1][0]:.1f}" y2="{line[1][1]:.1f}" stroke="#888" '
                             'stroke-dasharray="4 4"/>')
    parts.append(f'<text x="{w - pad}" y="{h - 12}" text-anchor="end">'
                 '<tspan fill="#1f77b4">jittered 3 m grid</tspan>   '
                 '<tspan fill="#d62728">random start (4 m pitch)</tspan>   '
                 '<tspan fill="#888">dashed: ∝ N</tspan></text>')
    parts.append("</svg>")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(parts))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--max", type=int, default=100_000)
    p.add_argument("--svg", default=str(ROOT / "docs" / "figures" / "scaling.svg"))
    args = p.parse_args()
    subprocess.run(["cargo", "build", "--release", "--example", "scaling", "-p", "gvdeploy"],
                   cwd=ROOT, check=True)
    rows = []
    print("| N | start | setup (validate + start) | median step | per agent | peak memory | safe |")
    print("|---|---|---|---|---|---|---|")
    for n in [s for s in SIZES if s <= args.max]:
        for start in ("grid", "random"):
            steps = 5 if n >= 100_000 else 20
            r = run(n, start, steps)
            rows.append(r)
            print(f"| {n:,} | {start} | {r['setup']:.3f} s | {r['median'] * 1e3:.3f} ms | "
                  f"{r['median'] / n * 1e6:.2f} µs | {r['rss']:.0f} MiB | {r['safe']} |")
            sys.stdout.flush()
    big = [r for r in rows if r["start"] == "grid" and r["n"] in (1000, args.max)]
    if len(big) == 2 and args.max > 1000:
        k = math.log(big[1]["median"] / big[0]["median"]) / math.log(big[1]["n"] / big[0]["n"])
        print(f"\ngrowth of the grid's step from 1,000 to {args.max:,} agents: N^{k:.2f}")
    svg(rows, pathlib.Path(args.svg))
    print(f"wrote {args.svg}")


if __name__ == "__main__":
    main()
