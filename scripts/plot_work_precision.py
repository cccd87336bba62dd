#!/usr/bin/python3
"""Work-precision plot of the PDE solver: median wall time against L1 error, one panel per
exact case (A-D), one line per scheme and integrator over the grid ladder (50 ... 12800 cells), at each grid
the cheapest tolerance that reaches that grid's best error.

Reads docs/pde_work_precision.tsv (written by bench/pde_work_precision) and writes
docs/pde_work_precision.png.  Usage: /usr/bin/python3 scripts/plot_work_precision.py [TSV] [PNG]
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

root = Path(__file__).resolve().parent.parent
tsv = Path(sys.argv[1]) if len(sys.argv) > 1 else root / "docs" / "pde_work_precision.tsv"
png = Path(sys.argv[2]) if len(sys.argv) > 2 else root / "docs" / "pde_work_precision.png"

rows = defaultdict(list)  # (case, scheme, integrator, cells) -> [(rtol, l1, ms)]
with open(tsv) as f:
    for row in csv.DictReader(f, delimiter="\t"):
        key = (row["case"], row["scheme"], row["integrator"], int(row["cells"]))
        rows[key].append((float(row["rtol"]), float(row["l1"]), float(row["median_ms"])))

# One line per scheme and integrator: at each grid the fastest tolerance whose error is within
# 5% of the best reached on that grid (a tighter tolerance that buys nothing is not plotted).
series = defaultdict(list)
for (case, scheme, integrator, cells), runs in rows.items():
    best_l1 = min(r[1] for r in runs)
    rtol, l1, ms = min((r for r in runs if r[1] <= 1.05 * best_l1), key=lambda r: r[2])
    series[(case, scheme, integrator)].append((cells, l1, ms, rtol))

cases = sorted({k[0] for k in series})
titles = {
    "A": "A: homogeneous, D = 0, t = 0.5",
    "B": "B: inverse, D = 0, t = 1.2",
    "C": "C: Pe = 100, steady (t = 5)",
    "D": "D: Pe = 100, t = 0.5",
}
targets = {"A": (2e-3, 20.0), "C": (1e-6, 50.0)}
plt.rcParams["axes.prop_cycle"] = plt.cycler(color=plt.get_cmap("tab20").colors)
fig, axes = plt.subplots(2, 2, figsize=(13, 10))
markers = {"cvode-bdf": "o", "arkode-imex": "s", "arkode-erk-ssprk3": "^"}
for ax, case in zip(axes.flat, cases):
    keys = sorted(k for k in series if k[0] == case)
    for k in keys:
        pts = sorted(series[k])
        style = "-" if k[2] != "cvode-bdf" or case in ("C", "D") else "--"
        ax.loglog([p[1] for p in pts], [p[2] for p in pts], style, marker=markers.get(k[2], "x"),
                  ms=3, lw=1, label=f"{k[1]} {k[2]}")
    if case in targets:
        e, ms = targets[case]
        ax.plot([e], [ms], "k*", ms=14, label="target")
        ax.axvline(e, color="k", lw=0.5, ls=":")
        ax.axhline(ms, color="k", lw=0.5, ls=":")
    ax.set_title(titles.get(case, case))
    ax.set_xlabel("L1 error at final time")
    ax.set_ylabel("median wall time [ms]")
    ax.invert_xaxis()
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=6, ncol=1)
fig.tight_layout()
fig.savefig(png, dpi=130)
print(f"wrote {png}")
