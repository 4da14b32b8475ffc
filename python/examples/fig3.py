"""The paper's Fig. 3 from Python: the quadrotors' paths, their final cells and Chebyshev
centres, with matplotlib.

    pip install ./python matplotlib
    python python/examples/fig3.py fig3.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gvdeploy  # noqa: E402

result = gvdeploy.simulate(gvdeploy.Scenario.paper())
fig, ax = plt.subplots(figsize=(6, 6))
ws = np.array(gvdeploy.Scenario.paper().workspace["vertices"])
ax.fill(ws[:, 0], ws[:, 1], facecolor="none", edgecolor="black")
colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
for i, cell in enumerate(result.cells(-1)):
    c = colors[i % len(colors)]
    closed = np.vstack([cell, cell[:1]])
    ax.plot(closed[:, 0], closed[:, 1], color=c, lw=1)
    ax.plot(result.real[:, i, 0], result.real[:, i, 1], color=c, lw=1.5, label=f"agent {i + 1}")
    ax.plot(*result.real[0, i], "o", color=c, ms=4)
    ax.plot(*result.chebyshev[-1, i], "x", color=c, ms=8)
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"Fig. 3: min cell margin {result.summary['min_cell_margin']:.4f} m")
ax.legend(loc="upper right", fontsize=8)
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "fig3.png", dpi=150, bbox_inches="tight")
