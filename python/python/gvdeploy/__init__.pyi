"""Type stubs of gvdeploy (shapes in brackets; units: m, s, m/s)."""

from typing import Any, Dict, List, NamedTuple, Optional, Sequence, Union
import os

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]

OUTCOMES: Dict[int, str]

class ScenarioError(ValueError):
    """A scenario gvdeploy refuses; `key` names the offending key (or is None)."""
    key: Optional[str]

class TomlError(ScenarioError):
    """A file that is not valid TOML, or an unknown or mistyped key."""

class InvalidScenario(ScenarioError):
    """A scenario the library's validation refuses."""

class DesignError(ValueError):
    """Design data that cannot be designed (infeasible LMIs, bad gains or sets)."""

class Cells(NamedTuple):
    """vertices: N arrays [k_i, 2]; centers: [N, 2] (NaN for an empty cell); radii: [N]."""
    vertices: List[F64]
    centers: F64
    radii: F64

def cells(
    workspace: ArrayLike,
    centers: ArrayLike,
    half_extents: ArrayLike,
    tolerance: Optional[float] = None,
    comm_range: Optional[float] = None,
    obstacles: Optional[List[ArrayLike]] = None,
) -> Cells:
    """The guaranteed Voronoi cells of N rectangles: workspace [m, 2], centers [N, 2],
    half_extents [N, 2] (m); tolerance: None (the paper's chords) or the largest arc-chord gap
    (m); comm_range: None or a range (m). Equal to `gvdeploy cells` for the same input."""

def exact_boundary(
    center_a: Sequence[float],
    half_a: Sequence[float],
    center_b: Sequence[float],
    half_b: Sequence[float],
    step: float = 0.01,
    extent: float = 10.0,
) -> F64:
    """Points [m, 2] along the exact boundary of H_ab (6): arcs sampled at most `step` apart,
    rays cut `extent` m from their origin. ValueError when the rectangles overlap."""

class Design:
    """A designed tube (Section III)."""
    K: F64  # [2, 2] tube gain of (11)
    P: F64  # [2, 2] terminal weight of (19)
    L: F64  # [2, 2] observer gain of (12)
    Ts: float  # s
    gamma: float
    S_tilde: F64  # [k, 2] observer error RPI set (13), m
    S: F64  # [k, 2] tracking error RPI set, m
    S_sum: F64  # [k, 2] the tube S_tilde + S, m
    KS: F64  # [k, 2] m/s
    U_tightened: F64  # [k, 2] U - KS, m/s
    W_tightened: F64  # [k, 2] W - (S_tilde + S), m
    rpi: Dict[str, Any]  # {"s": int, "alpha": float, "epsilon": float}

def design(
    half_extent: Sequence[float] = (0.2, 0.2),
    Ts: float = 0.2,
    v_max: Sequence[float] = (5.0, 5.0),
    rho: float = 0.57,
    lam: float = 0.1,
    L: Optional[ArrayLike] = None,
    workspace: Optional[ArrayLike] = None,
    Q: Optional[ArrayLike] = None,
    R: Optional[ArrayLike] = None,
    rpi_epsilon: float = 1e-6,
) -> Design:
    """The tube of one agent from the paper's data with the given values; DesignError if the
    data cannot be designed."""

class Scenario:
    """A scenario; its sections read and write as the file's tables (agents, faults from 1)."""
    duration: float  # s
    seed: int
    workspace: Dict[str, Any]  # {"vertices": [[x, y], ...]}
    agents: List[Dict[str, Any]]  # [{"initial": [x, y] (optional), "half_extent": [rx, ry]}]
    faults: Optional[List[Dict[str, Any]]]
    obstacles: Optional[List[Dict[str, Any]]]  # [{"vertices": [[x, y], ...]}]
    controller: Dict[str, Any]  # assigning a dict updates the keys it names; None resets one
    plant: Dict[str, Any]  # {"kind": ..., "quadrotor": {...}}; assign "integrator"/"quadrotor"
    output: Dict[str, Any]
    density: Optional[Dict[str, Any]]  # [density]: gaussians (floor, gaussians) or grid (values, extent)
    def __init__(self) -> None: ...
    @staticmethod
    def paper() -> "Scenario": ...
    @staticmethod
    def from_toml(source: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """From a file path or from TOML text; TomlError naming the key on a bad file."""
    def to_toml(self) -> str: ...
    def validate(self) -> None:
        """InvalidScenario naming the key at fault, as `gvdeploy validate`."""
    def __len__(self) -> int: ...

class SimResult:
    t: F64  # [T] s
    real: F64  # [T, N, 2] m
    measured: F64  # [T, N, 2] m
    estimate: F64  # [T, N, 2] m
    nominal: F64  # [T, N, 2] m
    chebyshev: F64  # [T, N, 2] m, NaN for an empty cell
    margin: F64  # [T, N] m, >= 0: inside its cell
    outcome: npt.NDArray[np.int8]  # [T, N] codes of OUTCOMES
    coverage_cost: npt.NDArray[np.float64]  # [T] the locational cost H with a [density], else NaN
    summary: Dict[str, Any]  # summary.json
    agents: int
    def cells(self, k: int) -> List[F64]:
        """Every agent's cell [k_i, 2] at step k (record="full")."""
    def to_mcap(self, path: Union[str, "os.PathLike[str]"], compression: str = "zstd") -> None:
        """The run as an MCAP recording of ROS 2 messages, as `gvdeploy run --mcap` (record="full");
        chunks compressed by "zstd", "lz4" or "none"."""
    def to_pandas(self) -> Any: ...
    def to_xarray(self) -> Any: ...

def read_sweep(directory: Union[str, os.PathLike]) -> Any:
    """A sweep's `sweep.parquet` as a pyarrow.Table (needs pyarrow)."""

def simulate(scenario: Scenario, record: str = "full") -> SimResult:
    """Runs a scenario to its end without the GIL (Ctrl-C interrupts it)."""

class Simulation:
    finished: bool
    summary: Dict[str, Any]
    def __init__(self, scenario: Scenario) -> None: ...
    def step(self, measurement: Optional[ArrayLike] = None) -> Dict[str, Any]:
        """One control step; `measurement` [N, 2] replaces the simulated sensors. Returns t,
        real, measured, estimate, nominal, chebyshev, command [N, 2], margin [N], outcome [N],
        cells (N arrays [k, 2])."""
