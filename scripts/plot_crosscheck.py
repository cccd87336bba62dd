#!/usr/bin/python3
"""Plots of `sift crosscheck`: the steady profiles u(z), phi_l(z) and f_l(z) = sigma_zz^l/sigma_zz,
and the histories of zbar_l - zbar_s and of the mean velocity, every run of both engines.
Usage: scripts/plot_crosscheck.py DIR RUN.h5 ...   (Debian python3-matplotlib, python3-h5py)"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"sift": "tab:blue", "lammps": "tab:red"}


def main(out, runs):
    fig, ax = plt.subplots(1, 5, figsize=(20, 4))
    seen = set()
    for path in runs:
        engine = os.path.basename(path).split("-")[0]
        colour = COLOURS.get(engine, "k")
        label = engine if engine not in seen else None
        seen.add(engine)
        with h5py.File(path, "r") as f:
            cg, fit = f["cg"], f["fit"]
            steady = np.nonzero(np.asarray(cg["steady"]) > 0.5)[0]
            k = int(steady[-1]) if len(steady) else -1
            z = np.asarray(cg["z"])
            u = np.asarray(cg["velocity"][k, :, 0])
            pl = np.asarray(cg["phi_l"][k])
            s = np.asarray(cg["stress"][k, :, 2, 2])
            sl = np.asarray(cg["stress_l"][k, :, 2, 2])
            inside = np.asarray(cg["phi"][k]) > 0.3
            fl = np.where(inside, sl / np.where(s != 0, s, np.nan), np.nan)
            ax[0].plot(u, z, color=colour, label=label)
            ax[1].plot(pl, z, color=colour, label=label)
            ax[2].plot(fl, z, color=colour, label=label)
            t = np.asarray(fit["t"])
            d = np.asarray(fit["com_l"]) - np.asarray(fit["com_s"])
            e = np.hypot(np.asarray(fit["com_l_se"]), np.asarray(fit["com_s_se"]))
            ax[3].errorbar(t, d, yerr=e, color=colour, label=label, capsize=2)
            ax[4].errorbar(t, np.asarray(fit["u_mean"]), yerr=np.asarray(fit["u_mean_se"]),
                           color=colour, label=label, capsize=2)
    for a, (xl, yl) in zip(ax, [("u", "z"), ("phi_l", "z"), ("f_l = sigma_zz^l / sigma_zz", "z"),
                                ("t", "zbar_l - zbar_s"), ("t", "mean velocity")]):
        a.set_xlabel(xl)
        a.set_ylabel(yl)
        a.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "crosscheck.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
