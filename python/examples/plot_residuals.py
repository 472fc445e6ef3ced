"""The residuals of the seven-point exercise as arrows at their photo points, with matplotlib
(docs/python.md shows the figure): python3 plot_residuals.py [OUT.svg]."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "resection"  # the same file from the same data
import matplotlib.pyplot as plt  # noqa: E402

import resection  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
data = os.environ.get("RESECTION_DATA_DIR", os.path.join(here, "..", "..", "data"))
problem = resection.read(os.path.join(data, "exercise.txt"))[0]
r = resection.solve(problem)
xy = problem.image_xy  # (n, 2) [mm]
v = r.residuals        # (n, 2) v = F(Xa) - Lb [mm]
scale = 100            # the arrows 100 times their length

fig, ax = plt.subplots(figsize=(5, 5))
ax.quiver(xy[:, 0], xy[:, 1], v[:, 0], v[:, 1], angles="xy", scale_units="xy", scale=1 / scale,
          color="tab:red", width=0.006)
ax.scatter(xy[:, 0], xy[:, 1], s=12, color="black")
for k, (x, y) in enumerate(xy):
    ax.annotate(problem.ids[k], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
ax.set_xlim(-115, 115)
ax.set_ylim(-115, 115)
ax.set_aspect("equal")
ax.set_xlabel("x [mm]")
ax.set_ylabel("y [mm]")
ax.set_title(f"residuals × {scale}, σ̂0 = {r.sigma0_squared ** 0.5:.3f}")
ax.grid(True, linewidth=0.3)
fig.tight_layout()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "residuals.svg", metadata={"Date": None})
