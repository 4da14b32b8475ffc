"""SimResult as pandas and xarray objects (optional imports: neither is a dependency)."""

OUTCOME_NAMES = ["optimal", "plan_tail", "hold", "recover", "fallback"]


def to_pandas(self):
    """The record as a long pandas DataFrame: one row per (t, agent), agents from 1."""
    import numpy as np
    import pandas as pd

    t, n = self.t.shape[0], self.agents
    frame = {"t": np.repeat(self.t, n), "agent": np.tile(np.arange(1, n + 1), t)}
    for name in ("real", "measured", "estimate", "nominal", "chebyshev"):
        values = getattr(self, name).reshape(t * n, 2)
        frame[f"{name}_x"], frame[f"{name}_y"] = values[:, 0], values[:, 1]
    frame["margin"] = self.margin.reshape(t * n)
    frame["outcome"] = pd.Categorical.from_codes(self.outcome.reshape(t * n),
                                                 OUTCOME_NAMES)
    return pd.DataFrame(frame)


def to_xarray(self):
    """The record as an xarray Dataset over (t, agent, axis)."""
    import numpy as np
    import xarray as xr

    coords = {"t": self.t, "agent": np.arange(1, self.agents + 1), "axis": ["x", "y"]}
    data = {name: (("t", "agent", "axis"), getattr(self, name))
            for name in ("real", "measured", "estimate", "nominal", "chebyshev")}
    data["margin"] = (("t", "agent"), self.margin)
    data["outcome"] = (("t", "agent"), self.outcome)
    return xr.Dataset(data, coords=coords, attrs={"min_cell_margin": self.summary["min_cell_margin"]})

