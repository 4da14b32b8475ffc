"""gvdeploy: guaranteed Voronoi-based deployment of multi-agent systems under uncertain
measurements (Chevet, Stoica Maniu, Vlad, Zhang), from Python, with numpy arrays in and out.

    >>> import gvdeploy
    >>> result = gvdeploy.simulate(gvdeploy.Scenario.paper())
    >>> round(result.summary["min_cell_margin"], 4)
    0.6469

Functions: `cells`, `exact_boundary`, `design`, `simulate`, `read_sweep`; classes: `Scenario`, `Simulation`,
`Cells`; errors: `ScenarioError` (a `ValueError`) with `TomlError` and `InvalidScenario`, and
`DesignError`. Shapes and units are in each docstring (and `__init__.pyi`).
"""

import os
from collections import namedtuple

from . import _native
from ._native import (
    Design,
    DesignError,
    InvalidScenario,
    Scenario,
    ScenarioError,
    SimResult,
    Simulation,
    TomlError,
    exact_boundary,
)

__all__ = [
    "Cells",
    "Design",
    "DesignError",
    "InvalidScenario",
    "OUTCOMES",
    "Scenario",
    "ScenarioError",
    "SimResult",
    "Simulation",
    "TomlError",
    "cells",
    "design",
    "exact_boundary",
    "read_sweep",
    "simulate",
]

Cells = namedtuple("Cells", ["vertices", "centers", "radii"])
Cells.__doc__ = """The guaranteed Voronoi cells of a fleet.

vertices: list of N float64 arrays of shape (k_i, 2), each cell's vertices counter-clockwise (m);
    an empty cell is an array of shape (0, 2).
centers: float64 array (N, 2), the Chebyshev centres (NaN for an empty cell).
radii: float64 array (N,), the Chebyshev radii (0 for an empty cell).
"""

#: The codes of `SimResult.outcome` and `Simulation.step()["outcome"]`.
OUTCOMES = {0: "optimal", 1: "plan_tail", 2: "hold", 3: "recover", 4: "fallback"}


def cells(workspace, centers, half_extents, tolerance=None, comm_range=None, obstacles=None):
    """The guaranteed Voronoi cells (Section II of the paper) of N uncertain rectangles.

    workspace: (m, 2) array-like, the convex workspace's vertices (m).
    centers: (N, 2) array-like, the rectangles' centres (m).
    half_extents: (N, 2) array-like, their half-extents (m, >= 0).
    tolerance: None for the paper's cells (each run of parabolic arcs replaced by one chord),
        or the largest gap (m) between an arc and its chords; both are inner approximations.
    comm_range: None (every agent hears every other) or a range (m): each cell is then built
        from the neighbours within range only, and cut to the disc of that radius.
    obstacles: None, or a list of (k, 2) array-likes, convex polygons inside the workspace and
        clear of every rectangle: each cell is then cut to keep them out while it holds its
        rectangle (docs/obstacles.md).

    Returns a `Cells(vertices, centers, radii)` (see `Cells`). The same cells as
    `gvdeploy cells` for the same input. A float64 C-contiguous input is read without a copy.
    """
    return Cells(*_native.cells(workspace, centers, half_extents, tolerance, comm_range, obstacles))


cells.__wrapped_native__ = _native.cells


def design(half_extent=(0.2, 0.2), Ts=0.2, v_max=(5.0, 5.0), rho=0.57, lam=0.1, L=None,
           workspace=None, Q=None, R=None, rpi_epsilon=1e-6):
    """The tube of one agent (Section III): gains and invariant sets, from the paper's data
    (Section IV-B) with any value changed.

    half_extent: the measurement rectangle R0's half-extents (m).
    Ts: the sampling period (s). v_max: the velocity bound per axis (m/s).
    rho, lam: the gain LMIs' input share and contraction rate. L: the observer gain (2x2;
    default the identity). workspace: (m, 2) vertices (default the paper's 10 m square).
    Q, R: the MPC weights (2x2; default 10 I and I). rpi_epsilon: the RPI sets' accuracy.

    Returns a `Design` with `K`, `P`, `L` (2, 2) arrays, `S_tilde`, `S`, `S_sum`, `KS`,
    `U_tightened`, `W_tightened` (k, 2) vertex arrays (m; m/s for the input sets), `gamma`, `Ts`
    and `rpi` ({"s", "alpha", "epsilon"}). Raises `DesignError` when the data cannot be designed.
    """
    return _native.design(tuple(map(float, half_extent)), float(Ts), tuple(map(float, v_max)),
                          float(rho), float(lam), _matrix(L), workspace, _matrix(Q), _matrix(R),
                          float(rpi_epsilon))


def _matrix(m):
    if m is None:
        return None
    rows = [[float(x) for x in row] for row in (m.tolist() if hasattr(m, "tolist") else m)]
    if len(rows) != 2 or any(len(r) != 2 for r in rows):
        raise ValueError(f"a 2x2 matrix is needed, got {rows!r}")
    return rows


def simulate(scenario, record="full"):
    """Runs a scenario (validated first) to its end, as `gvdeploy run` does, without the GIL;
    Ctrl-C interrupts it.

    scenario: a `Scenario` (the quadrotor plant unless it says otherwise, as the CLI).
    record: "full" keeps every cell (`result.cells(k)`); "positions" keeps the arrays only.

    Returns a `SimResult` with `t` (T,) seconds; `real`, `measured`, `estimate`, `nominal`,
    `chebyshev` (T, N, 2) metres (NaN centre for an empty cell); `margin` (T, N), each real
    position's signed margin in its cell (m, >= 0 inside); `outcome` (T, N) int8 codes
    (`OUTCOMES`); `cells(k)`; `summary`, the dict of `summary.json`; `to_pandas()` and
    `to_xarray()` when pandas or xarray are installed.
    """
    return _native.simulate(scenario, record)


def read_sweep(directory):
    """The rows of a sweep (`gvdeploy sweep`, or its shards put together by `gvdeploy sweep
    merge`) as a `pyarrow.Table` read from its `sweep.parquet`: the columns of `sweep.csv`,
    `seed` uint64, the counts int64, the figures float64, an empty cell or a refused run's NaN
    null. DataFrame-ready: `table.to_pandas()`, `polars.from_arrow(table)`.

    Needs pyarrow (`pip install 'gvdeploy[arrow]'`).
    """
    try:
        import pyarrow.parquet as pq
    except ImportError as e:
        raise ImportError("gvdeploy.read_sweep needs pyarrow: pip install 'gvdeploy[arrow]'") from e
    path = os.path.join(os.fspath(directory), "sweep.parquet")
    if not os.path.isfile(path):
        raise FileNotFoundError(
            f"{path}: not a sweep's output folder (no sweep.parquet); "
            "write one with `gvdeploy sweep FILE --out DIR`"
        )
    return pq.read_table(path)
