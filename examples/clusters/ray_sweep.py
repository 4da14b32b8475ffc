"""A gvdeploy sweep over Ray: one task per shard (`--shard I/M`), then the merge, then the rows
as a DataFrame through `gvdeploy.read_sweep` when the Python package is installed.

    python examples/clusters/ray_sweep.py examples/paper.toml --runs 1000 --shards 8 --out campaign

On a Ray cluster, `ray.init()` joins it (RAY_ADDRESS) and the shards' folder must be shared;
here `ray.init(num_cpus=N)` starts a local one. Exits as the merged sweep does: 0, or 3 when a
run was unsafe.
"""

import argparse
import pathlib
import subprocess
import sys

import ray


@ray.remote(num_cpus=1)
def shard(gvdeploy, scenario, runs, index, count, out):
    """Runs shard `index` of `count`; its exit code (3: one of its runs was unsafe)."""
    cmd = [gvdeploy, "sweep", scenario, "--runs", str(runs), "--shard", f"{index}/{count}",
           "--out", out, "--jobs", "1", "--quiet"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode not in (0, 3):
        raise RuntimeError(f"shard {index}/{count}: {done.stderr.strip()}")
    return done.returncode


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("--runs", type=int, default=1000)
    p.add_argument("--shards", type=int, default=8)
    p.add_argument("--out", default="campaign")
    p.add_argument("--gvdeploy", default="gvdeploy", help="the gvdeploy binary")
    p.add_argument("--num-cpus", type=int, default=2, help="the local Ray's CPUs")
    a = p.parse_args()
    ray.init(num_cpus=a.num_cpus)
    try:
        codes = ray.get([shard.remote(a.gvdeploy, a.scenario, a.runs, i, a.shards, a.out)
                         for i in range(a.shards)])
    finally:
        ray.shutdown()
    shards = sorted(str(d) for d in pathlib.Path(a.out).glob("shard-*"))
    merged = str(pathlib.Path(a.out) / "merged")
    done = subprocess.run([a.gvdeploy, "sweep", "merge", *shards, "--out", merged])
    print(f"shards' exit codes {codes}; merged into {merged}")
    try:
        import gvdeploy
        print(gvdeploy.read_sweep(merged).to_pandas().describe())
    except ImportError:
        pass
    sys.exit(done.returncode)


if __name__ == "__main__":
    main()
