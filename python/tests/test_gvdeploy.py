"""The Python package against the command line's JSON, its own invariants and its contracts
(shapes, dtypes, errors, no copies, no leaks, the GIL released)."""

import json
import signal
import subprocess
import sys
import threading
import time
import tracemalloc

import numpy as np
import pytest

import gvdeploy


def run_cli(cli, *args, cwd=None):
    out = subprocess.run([cli, *args], capture_output=True, text=True, cwd=cwd)
    assert out.returncode == 0, out.stderr
    return out.stdout


def without_wall_time(summary):
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


def test_the_papers_run_prints_the_papers_margin():
    result = gvdeploy.simulate(gvdeploy.Scenario.paper())
    assert round(result.summary["min_cell_margin"], 4) == 0.6469
    assert result.summary["plant"] == "quadrotor"
    assert result.summary["safe"] is True


def test_simulate_equals_the_command_lines_summary(gvdeploy_cli, tmp_path):
    cli = json.loads(run_cli(gvdeploy_cli, "run", "--json", "--quiet", "--out", str(tmp_path)))
    py = gvdeploy.simulate(gvdeploy.Scenario.paper()).summary
    assert without_wall_time(py) == without_wall_time(cli)


def test_a_scenario_file_simulates_as_the_command_line_runs_it(gvdeploy_cli, tmp_path, root):
    path = root / "examples" / "fleet20.toml"
    cli = json.loads(run_cli(gvdeploy_cli, "run", str(path), "--json", "--quiet",
                             "--duration", "4", "--out", str(tmp_path)))
    sc = gvdeploy.Scenario.from_toml(str(path))
    sc.duration = 4.0
    result = gvdeploy.simulate(sc, record="positions")
    assert without_wall_time(result.summary) == without_wall_time(cli)
    # the final positions of the arrays are the summary's
    final = np.array([a["real"] for a in cli["final"]])
    assert np.array_equal(result.real[-1], final)


def test_cells_equal_the_command_lines(gvdeploy_cli, root):
    fig1 = root / "examples" / "fig1.json"
    cli = json.loads(run_cli(gvdeploy_cli, "cells", "--input", str(fig1)))["cells"]
    data = json.loads(fig1.read_text())
    centers = [a["center"] for a in data["agents"]]
    half = [a["half_extent"] for a in data["agents"]]
    c = gvdeploy.cells(data["workspace"], centers, half)
    assert len(c.vertices) == len(cli)
    for v, cc, r, ref in zip(c.vertices, c.centers, c.radii, cli):
        assert v.tolist() == ref["vertices"]
        if ref["chebyshev_center"] is None:
            assert np.isnan(cc).all() and r == 0.0
        else:
            assert cc.tolist() == ref["chebyshev_center"] and r == ref["chebyshev_radius"]


def random_fleet(rng, n, side=20.0):
    """n agents on a jittered grid, far enough apart for nonempty cells."""
    cols = int(np.ceil(np.sqrt(n)))
    pitch = side / cols
    k = np.arange(n)
    centers = np.stack([(k % cols + 0.5) * pitch, (k // cols + 0.5) * pitch], axis=1)
    centers += rng.uniform(-0.2, 0.2, size=(n, 2)) * pitch
    half = rng.uniform(0.0, 0.1, size=(n, 2)) * pitch
    ws = np.array([[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]])
    return ws, centers, half


def test_cells_are_disjoint_and_guaranteed_on_random_fleets():
    # a check that does not reuse the cell code: every vertex is at least as close to its own
    # rectangle's farthest point as to any other rectangle's nearest point (the GV condition)
    rng = np.random.default_rng(7)
    for n in (2, 5, 17, 40):
        ws, centers, half = random_fleet(rng, n)
        c = gvdeploy.cells(ws, centers, half, tolerance=1e-3 if n % 2 else None)
        assert len(c.vertices) == n and c.centers.shape == (n, 2) and c.radii.shape == (n,)
        for i, v in enumerate(c.vertices):
            if len(v) == 0:
                continue
            far = np.max(np.abs(v[:, None, :] - centers[i]) + half[i], axis=-1)
            far = np.linalg.norm(np.abs(v - centers[i]) + half[i], axis=1)
            for j in range(n):
                if j == i:
                    continue
                gap = np.maximum(np.abs(v - centers[j]) - half[j], 0.0)
                near = np.linalg.norm(gap, axis=1)
                assert np.all(far <= near + 1e-9), (n, i, j)
            # the Chebyshev ball lies inside its cell (its centre at least r from every edge)
            e = np.roll(v, -1, axis=0) - v
            normal = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.linalg.norm(e, axis=1)[:, None]
            dist = np.einsum("ij,ij->i", v - c.centers[i], normal)
            assert np.all(np.abs(dist) >= c.radii[i] - 1e-7)


def test_comm_range_cells_lie_inside_the_all_pairs_cells_and_the_disc():
    rng = np.random.default_rng(3)
    ws, centers, half = random_fleet(rng, 30)
    full = gvdeploy.cells(ws, centers, half)
    ranged = gvdeploy.cells(ws, centers, half, comm_range=4.0)
    for i, v in enumerate(ranged.vertices):
        assert np.all(np.linalg.norm(v - centers[i], axis=1) <= 4.0 + 1e-9)
        # inside the all-pairs cell: every vertex on the inner side of its edges
        f = full.vertices[i]
        e = np.roll(f, -1, axis=0) - f
        cross = e[None, :, 0] * (v[:, None, 1] - f[None, :, 1]) - e[None, :, 1] * (v[:, None, 0] - f[None, :, 0])
        assert np.all(cross >= -1e-7)


def test_arrays_have_the_documented_shapes_dtypes_and_layout():
    sc = gvdeploy.Scenario.paper()
    sc.duration = 2.0
    r = gvdeploy.simulate(sc)
    t, n = 11, 4
    assert r.t.shape == (t,) and r.t.dtype == np.float64
    for name in ("real", "measured", "estimate", "nominal", "chebyshev"):
        a = getattr(r, name)
        assert a.shape == (t, n, 2) and a.dtype == np.float64 and a.flags.c_contiguous, name
    assert r.margin.shape == (t, n) and r.margin.dtype == np.float64
    assert r.outcome.shape == (t, n) and r.outcome.dtype == np.int8
    assert set(np.unique(r.outcome)) <= set(gvdeploy.OUTCOMES)
    cells = r.cells(-1)
    assert len(cells) == n and all(c.ndim == 2 and c.shape[1] == 2 for c in cells)
    assert np.all(r.margin >= 0.0)
    d = gvdeploy.design()
    for name in ("K", "P", "L"):
        assert getattr(d, name).shape == (2, 2)
    for name in ("S_tilde", "S", "S_sum", "KS", "U_tightened", "W_tightened"):
        assert getattr(d, name).shape[1] == 2
    assert d.rpi["s"] >= 1
    # the paper's tube: S_tilde is R0 (L = I), U - KS is a box of about 3 m/s
    assert np.allclose(np.abs(d.S_tilde).max(axis=0), [0.2, 0.2])
    assert abs(np.abs(d.U_tightened).max() - 3.0) < 1e-2


def test_design_errors_are_typed():
    with pytest.raises(gvdeploy.DesignError):
        gvdeploy.design(rho=0.01)
    with pytest.raises(ValueError):
        gvdeploy.design(L=[[1.0, 0.0]])


def test_scenario_errors_name_the_key_in_one_line():
    sc = gvdeploy.Scenario.from_toml("[controller]\ngain_rho = 0.1\n")
    with pytest.raises(gvdeploy.InvalidScenario) as e:
        sc.validate()
    assert isinstance(e.value, gvdeploy.ScenarioError) and isinstance(e.value, ValueError)
    assert e.value.key == "controller.gain_rho"
    assert "\n" not in str(e.value) and "<string>:2: controller.gain_rho" in str(e.value)
    with pytest.raises(gvdeploy.TomlError) as e:
        gvdeploy.Scenario.from_toml("[controller]\nfoo = 1\n")
    assert e.value.key == "controller.foo"
    sc = gvdeploy.Scenario.paper()
    with pytest.raises(gvdeploy.TomlError) as e:
        sc.controller = {"horizon": "seven"}
    assert e.value.key == "controller.horizon"
    sc.controller = {"gain_rho": 0.1}
    with pytest.raises(gvdeploy.InvalidScenario) as e:
        gvdeploy.simulate(sc)
    assert e.value.key == "controller.gain_rho" and str(e.value).startswith("scenario: controller.gain_rho")
    with pytest.raises(ValueError):
        gvdeploy.cells([[0, 0], [1, 0], [1, 1]], [[0.5, 0.5, 0.5]], [[0.1, 0.1]])


def test_a_scenario_edits_round_trips_and_runs():
    sc = gvdeploy.Scenario.paper()
    sc.duration = 3.0
    sc.plant = "integrator"
    sc.controller = {"input_change": 0.5}
    sc.agents = sc.agents[:3]
    # the paper's Fig. 4 agents 2 and 4: agent 4 is gone with the fleet, agent 2 stays
    assert sc.output["fig4_agents"] == [2]
    sc.faults = []
    assert len(sc) == 3 and sc.plant["kind"] == "integrator"
    text = sc.to_toml()
    again = gvdeploy.Scenario.from_toml(text)
    assert again.to_toml() == text
    sc.controller = {"input_change": None}
    assert "input_change" not in sc.controller
    r = gvdeploy.simulate(again)
    assert r.summary["agents"] == 3 and r.summary["plant"] == "integrator"
    sc.workspace = {"vertices": np.array([[-6.0, -6.0], [6.0, -6.0], [6.0, 6.0], [-6.0, 6.0]])}
    assert sc.workspace["vertices"][1] == [6.0, -6.0]


def test_stepping_with_the_simulated_sensor_equals_simulate():
    sc = gvdeploy.Scenario.paper()
    sc.duration = 2.0
    whole = gvdeploy.simulate(sc)
    sim = gvdeploy.Simulation(sc)
    k = 0
    while not sim.finished:
        step = sim.step()
        assert np.array_equal(step["real"], whole.real[k])
        assert np.array_equal(step["nominal"], whole.nominal[k])
        k += 1
    assert k == whole.t.shape[0]
    with pytest.raises(ValueError):
        sim.step()


def test_a_users_measurement_closes_the_loop():
    # point masses measured exactly: the user's estimator is the truth, model (1) predicts it
    sc = gvdeploy.Scenario.paper()
    sc.plant = "integrator"
    sc.faults = []
    sc.duration = 6.0
    sim = gvdeploy.Simulation(sc)
    first = sim.step()  # step 0 with the simulated sensors
    y = first["real"] + 0.2 * first["command"]
    while not sim.finished:
        step = sim.step(measurement=y)
        assert np.allclose(step["measured"], y) and np.all(step["margin"] >= 0.0)
        y = step["real"] + 0.2 * step["command"]
    assert sim.summary["safe"] is True
    with pytest.raises(ValueError):
        gvdeploy.Simulation(sc).step(measurement=np.zeros((3, 2)))


def test_float64_inputs_are_read_without_a_copy():
    big = np.random.default_rng(1).uniform(size=(200_000, 2))
    as_int = (big * 100).astype(np.int64)
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        assert gvdeploy._native._input_rows(big) == 200_000
        view_peak = tracemalloc.get_traced_memory()[1] - before
        tracemalloc.reset_peak()
        before = tracemalloc.get_traced_memory()[0]
        assert gvdeploy._native._input_rows(as_int) == 200_000
        copy_peak = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    # an int array is converted (a copy of 3.2 MB); a float64 one is read in place
    assert copy_peak >= big.nbytes * 0.9
    assert view_peak < 64 * 1024, view_peak


def test_no_reference_or_memory_leak_over_many_calls():
    ws = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
    centers = np.array([[1.0, 1.0], [3.0, 3.0]])
    half = np.array([[0.1, 0.1], [0.1, 0.1]])
    refs = [sys.getrefcount(a) for a in (ws, centers, half)]
    for _ in range(1000):
        gvdeploy.cells(ws, centers, half)
    tracemalloc.start()
    start = tracemalloc.get_traced_memory()[0]
    for _ in range(100_000):
        c = gvdeploy.cells(ws, centers, half)
    grown = tracemalloc.get_traced_memory()[0] - start
    tracemalloc.stop()
    del c
    assert [sys.getrefcount(a) for a in (ws, centers, half)] == refs
    assert grown < 256 * 1024, grown


def test_simulate_releases_the_gil():
    sc = gvdeploy.Scenario.paper()
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    started = time.perf_counter()
    gvdeploy.simulate(sc)
    elapsed = time.perf_counter() - started
    done.set()
    t.join()
    during = [x for x in ticks if started <= x <= started + elapsed]
    # the other thread ran throughout (a held GIL would let it tick only at the switch interval)
    assert len(during) >= 0.3 * elapsed / 0.0011, (len(during), elapsed)


def test_ctrl_c_interrupts_a_long_simulation():
    import _thread

    sc = gvdeploy.Scenario.paper()
    sc.duration = 2000.0
    # a shell that starts a job in the background without job control leaves SIGINT ignored,
    # and then interrupt_main does nothing: Python's own handler, as in a terminal
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    started = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            gvdeploy.simulate(sc, record="positions")
        assert time.perf_counter() - started < 20.0
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)


def test_to_pandas_and_xarray_when_installed():
    sc = gvdeploy.Scenario.paper()
    sc.duration = 1.0
    r = gvdeploy.simulate(sc)
    try:
        import pandas  # noqa: F401
    except ImportError:
        pandas = None
    if pandas is not None:
        df = r.to_pandas()
        assert len(df) == 6 * 4 and set(df["agent"]) == {1, 2, 3, 4}
    try:
        import xarray  # noqa: F401
    except ImportError:
        xarray = None
    if xarray is not None:
        ds = r.to_xarray()
        assert ds["real"].shape == (6, 4, 2)
    if pandas is None and xarray is None:
        pytest.skip("neither pandas nor xarray is installed")


def test_help_is_readable():
    doc = gvdeploy.cells.__doc__
    assert "(N, 2)" in doc and "comm_range" in doc
    assert "(T, N, 2)" in gvdeploy.simulate.__doc__ and "Ctrl-C" in gvdeploy.simulate.__doc__


def test_trace_and_worst_case_faults_from_python(tmp_path):
    """A sensor's log replayed (`kind = "trace"`, a CSV file) and the agent's own worst case
    (`kind = "worst_case"`): measured − real is the trace's value, held, and the worst case
    stays inside the rectangle with its sign switching; the run is safe and reported as
    `rectangle` for every agent (model (1))."""
    csv = tmp_path / "errors.csv"
    csv.write_text("t,r_x,r_y\n0.0,0.1,-0.1\n1.0,-0.2,0.15\n")
    sc = gvdeploy.Scenario.paper()
    sc.plant = {"kind": "integrator"}
    sc.duration = 4.0
    sc.faults = [
        {"agent": 2, "start": 0.0, "kind": "trace", "file": str(csv)},
        {"agent": 3, "start": 0.0, "kind": "worst_case"},
    ]
    r = gvdeploy.simulate(sc)
    err = r.measured - r.real
    t = np.asarray(r.t)
    early, late = t < 1.0 - 1e-9, t >= 1.0 - 1e-9
    assert np.allclose(err[early, 1], [0.1, -0.1], atol=1e-12)
    assert np.allclose(err[late, 1], [-0.2, 0.15], atol=1e-12)
    worst = err[:, 2]
    assert np.all(np.abs(worst) <= 0.2 + 1e-12)
    assert np.allclose(np.abs(worst), 0.2, atol=1e-12)
    assert len(np.unique(np.sign(worst[:, 0]))) == 2
    assert r.summary["safe"]
    assert [a["guarantee"] for a in r.summary["final"]] == ["rectangle"] * 4
    # beyond the rectangle, refused with the key
    csv.write_text("t,r_x,r_y\n0.0,0.5,0.0\n")
    sc.faults = [{"agent": 2, "start": 0.0, "kind": "trace", "file": str(csv)}]
    with pytest.raises(gvdeploy.InvalidScenario) as e:
        gvdeploy.simulate(sc)
    assert e.value.key == "faults[1].file"  # the errors are in the file


def test_to_mcap_writes_the_command_lines_recording(gvdeploy_cli, tmp_path, root):
    reader = pytest.importorskip("mcap.reader")
    path = root / "examples" / "fleet20.toml"
    run_cli(gvdeploy_cli, "run", str(path), "--quiet", "--duration", "4",
            "--out", str(tmp_path / "cli"), "--mcap", str(tmp_path / "cli.mcap"))
    sc = gvdeploy.Scenario.from_toml(str(path))
    sc.duration = 4.0
    result = gvdeploy.simulate(sc)
    result.to_mcap(str(tmp_path / "py.mcap"))

    def messages(p):
        with open(p, "rb") as f:
            return [(c.topic, m.log_time, m.data) for _, c, m in reader.make_reader(f).iter_messages()]

    py, cli = messages(tmp_path / "py.mcap"), messages(tmp_path / "cli.mcap")
    assert len(py) == len(result.t) * (5 * result.agents + 1)
    assert py == cli
    result.to_mcap(str(tmp_path / "lz4.mcap"), compression="lz4")
    assert messages(tmp_path / "lz4.mcap") == cli
    with pytest.raises(ValueError, match="allowed"):
        result.to_mcap(str(tmp_path / "gz.mcap"), compression="gzip")
    with pytest.raises(ValueError, match="record"):
        gvdeploy.simulate(sc, record="positions").to_mcap(str(tmp_path / "no.mcap"))
    with pytest.raises(OSError):
        result.to_mcap(str(tmp_path / "missing" / "x.mcap"))


def test_obstacles_cut_the_cells_as_the_command_line_cuts_them(gvdeploy_cli, tmp_path):
    data = {
        "workspace": [[-5, -5], [5, -5], [5, 5], [-5, 5]],
        "agents": [{"center": [-2.5, 0.3], "half_extent": [0.2, 0.1]},
                   {"center": [2.0, -0.5], "half_extent": [0.1, 0.3]},
                   {"center": [0.5, 3.5], "half_extent": [0.2, 0.2]}],
        "obstacles": [[[-1, -1], [0.2, -1.4], [0.6, 0.5], [-0.6, 1.2]], [[3, 2], [4, 2], [4, 4]]],
    }
    path = tmp_path / "cells.json"
    path.write_text(json.dumps(data))
    cli = json.loads(run_cli(gvdeploy_cli, "cells", "--input", str(path)))["cells"]
    centers = [a["center"] for a in data["agents"]]
    half = [a["half_extent"] for a in data["agents"]]
    vertices, _, _ = gvdeploy.cells(data["workspace"], centers, half,
                                    obstacles=[np.array(o, float) for o in data["obstacles"]])
    for got, want in zip(vertices, cli):
        assert np.array_equal(got, np.array(want["vertices"]))
    plain, _, _ = gvdeploy.cells(data["workspace"], centers, half)
    assert any(len(a) != len(b) or not np.array_equal(a, b) for a, b in zip(plain, vertices))
    with pytest.raises(ValueError, match="rectangle"):
        gvdeploy.cells(data["workspace"], centers, half, obstacles=[[[-3, 0], [-2, 0], [-2.5, 1]]])


def test_a_scenario_with_obstacles_simulates_as_the_command_line_runs_it(gvdeploy_cli, tmp_path, root):
    path = root / "examples" / "field.toml"
    cli = json.loads(run_cli(gvdeploy_cli, "run", str(path), "--json", "--quiet",
                             "--duration", "4", "--out", str(tmp_path)))
    sc = gvdeploy.Scenario.from_toml(str(path))
    assert len(sc.obstacles) == 6
    sc.duration = 4.0
    result = gvdeploy.simulate(sc, record="positions")
    assert without_wall_time(result.summary) == without_wall_time(cli)
    sc.obstacles = [{"vertices": [[0, 0], [1, 0], [1, 1]]}]
    assert sc.obstacles == [{"vertices": [[0, 0], [1, 0], [1, 1]]}]


def test_read_sweep_gives_the_sweeps_rows_as_an_arrow_table(gvdeploy_cli, tmp_path):
    pa = pytest.importorskip("pyarrow")
    import csv

    file = tmp_path / "sweep.toml"
    file.write_text('duration = 4.0\nseed = 9\n[plant]\nkind = "integrator"\n[sweep]\nworkspace_jitter = 0.3\n')
    out = tmp_path / "out"
    subprocess.run([gvdeploy_cli, "sweep", str(file), "--runs", "5", "--out", str(out), "--quiet"], check=True)
    table = gvdeploy.read_sweep(out)
    assert isinstance(table, pa.Table)
    assert table.schema.field("seed").type == pa.uint64()
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert table.column("seed").to_pylist() == [int(r["seed"]) for r in rows] == list(range(9, 14))
    assert table.column("min_cell_margin").to_pylist() == [float(r["min_cell_margin"]) for r in rows]
    assert table.column("draws").to_pylist() == [r["draws"] for r in rows]
    with pytest.raises(FileNotFoundError, match="no sweep.parquet"):
        gvdeploy.read_sweep(tmp_path)


def test_a_density_gives_the_coverage_cost_as_numpy(root):
    text = (root / "examples" / "coverage.toml").read_text().replace("duration = 40.0", "duration = 4.0")
    result = gvdeploy.simulate(gvdeploy.Scenario.from_toml(text))
    assert result.coverage_cost.shape == result.t.shape
    assert np.all(np.isfinite(result.coverage_cost)) and np.all(result.coverage_cost > 0)
    assert result.summary["coverage_cost_final"] == result.coverage_cost[-1]
    assert result.summary["coverage_cost_ratio"] >= 1.0
    paper = gvdeploy.simulate(gvdeploy.Scenario.paper())
    assert np.all(np.isnan(paper.coverage_cost))


def test_a_density_goes_in_as_numpy_and_flies_as_its_toml(root):
    text = (root / "examples" / "coverage.toml").read_text().replace("duration = 40.0", "duration = 3.0")
    from_file = gvdeploy.Scenario.from_toml(text)
    built = gvdeploy.Scenario.from_toml(text)
    built.density = None
    assert built.density is None
    built.density = {
        "kind": "gaussians",
        "floor": 0.005,
        "gaussians": [
            {"mean": np.array([-2.5, 2.0]), "sigma": np.array([1.0, 1.0]), "weight": 1.0, "velocity": [0.05, 0.0]},
            {"mean": [2.0, -3.0], "covariance": np.array([[1.5, 0.4], [0.4, 0.8]]), "weight": 0.8, "velocity": [0.0, 0.05]},
            {"mean": [3.0, 3.0], "sigma": [0.7, 0.7], "weight": 0.5},
        ],
    }
    a, b = gvdeploy.simulate(from_file), gvdeploy.simulate(built)
    assert np.array_equal(a.coverage_cost, b.coverage_cost) and np.array_equal(a.real, b.real)
    # a raster from a numpy array, the northmost row first
    raster = np.ones((4, 5))
    raster[0, :] = 3.0
    built.density = {"kind": "grid", "values": raster, "extent": [[-5.0, -5.0], [5.0, 5.0]]}
    assert built.density["kind"] == "grid" and built.density["values"][0] == [3.0] * 5
    assert np.all(np.isfinite(gvdeploy.simulate(built).coverage_cost))
    with pytest.raises(gvdeploy.ScenarioError, match="density.values"):
        built.density = {"kind": "grid", "values": -raster, "extent": [[-5.0, -5.0], [5.0, 5.0]]}
