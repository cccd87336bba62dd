#!/usr/bin/python3
"""Histories of several runs on one set of axes, per transient window with block errors: the
separation of the centres of mass z̄^l − z̄^s(t) and the mean downslope velocity u(t). The band
of the separation combines the two centres' block errors as if independent (they are correlated
within a window, so it is an estimate). All runs must share their units.
Usage: scripts/plot_histories.py [--tmax T] OUT_PREFIX LABEL=RUN.h5 ...
  writes OUT_PREFIX_segregation.png and OUT_PREFIX_velocity.png; --tmax keeps the windows
  centred at t <= T (runs of different lengths on one axis)
(Debian python3-matplotlib, python3-h5py.)"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(prefix, args, tmax=np.inf):
    runs = []
    for a in args:
        label, path = a.split("=", 1)
        with h5py.File(path, "r") as f:
            fit = f["fit"]
            si = f.attrs.get("units", "scaled") == "SI"
            t = np.asarray(fit["t"])
            keep = t <= tmax
            runs.append((label, si, t[keep],
                         (np.asarray(fit["com_l"]) - np.asarray(fit["com_s"]))[keep],
                         np.hypot(np.asarray(fit["com_l_se"]), np.asarray(fit["com_s_se"]))[keep],
                         np.asarray(fit["u_mean"])[keep], np.asarray(fit["u_mean_se"])[keep]))
    if len({r[1] for r in runs}) > 1:
        sys.exit("runs in SI and in scaled units: plot them separately")
    si = runs[0][1]
    t_unit, z_unit, u_unit = ("s", "mm", "m/s") if si else ("√(d_s/g)", "d_s", "√(g d_s)")
    z_scale = 1e3 if si else 1.0
    for what, ylabel, index in (("segregation", r"$\bar z^l - \bar z^s$" + f" [{z_unit}]", 3),
                                ("velocity", f"mean velocity [{u_unit}]", 5)):
        fig, ax = plt.subplots(figsize=(6, 3.6))
        for r in runs:
            y, e = r[index], r[index + 1]
            scale = z_scale if what == "segregation" else 1.0
            ax.plot(r[2], y * scale, "-", lw=1, label=r[0])
            ax.fill_between(r[2], (y - e) * scale, (y + e) * scale, alpha=0.3, lw=0)
        ax.set_xlabel(f"t [{t_unit}]")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(f"{prefix}_{what}.png", dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    argv = sys.argv[1:]
    tmax = np.inf
    if argv[:1] == ["--tmax"]:
        tmax, argv = float(argv[1]), argv[2:]
    if len(argv) < 2:
        sys.exit(__doc__)
    main(argv[0], argv[1:], tmax)
