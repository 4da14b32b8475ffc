"""The Python package against the Rust library on the same work (docs/benchmarks.md):
`gvdeploy.simulate` of the paper's scenario against the library's own run (validation, the
quadrotor fleet, 151 steps), and `gvdeploy.cells` of 1,000 agents from numpy against the Rust
call, each the median of 7 runs.

    cargo build --release -p gvdeploy --example python_baseline
    python python/bench.py
"""

import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import gvdeploy

root = pathlib.Path(__file__).resolve().parents[1]
baseline = root / "target" / "release" / "examples" / "python_baseline"
with tempfile.TemporaryDirectory() as d:
    agents = pathlib.Path(d) / "agents.json"
    rust = json.loads(subprocess.run([str(baseline), str(agents)], check=True,
                                     capture_output=True, text=True).stdout)
    data = json.loads(agents.read_text())
ws, centers, half = (np.array(data[k], dtype=np.float64) for k in ("workspace", "centers", "half_extents"))


def median_of(f, runs=7):
    times = []
    for _ in range(runs):
        started = time.perf_counter()
        f()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


paper = gvdeploy.Scenario.paper()
sim = median_of(lambda: gvdeploy.simulate(paper))
sim_positions = median_of(lambda: gvdeploy.simulate(paper, record="positions"))
cells = median_of(lambda: gvdeploy.cells(ws, centers, half))
print(f"python {sys.version.split()[0]}, numpy {np.__version__}")
print(f"simulate(paper), record=full:      {sim * 1e3:8.1f} ms   Rust {rust['paper_run_s'] * 1e3:8.1f} ms   ratio {sim / rust['paper_run_s']:.3f}")
print(f"simulate(paper), record=positions: {sim_positions * 1e3:8.1f} ms   ratio {sim_positions / rust['paper_run_s']:.3f}")
print(f"cells(1000 agents):                {cells * 1e3:8.1f} ms   Rust {rust['cells_1000_s'] * 1e3:8.1f} ms   ratio {cells / rust['cells_1000_s']:.3f}")
