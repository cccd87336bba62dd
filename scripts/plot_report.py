#!/usr/bin/python3
"""Plots of a `sift run` file, analogous to Figs. 2-6 of Weinhart, Luding & Thornton (2013),
plus the DEM and PDE segregation histories side by side.
Usage: scripts/plot_report.py RUN.h5 REPORT_DIR   (Debian python3-matplotlib, python3-h5py)"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def steady_index(cg):
    steady = np.asarray(cg["steady"])
    idx = np.nonzero(steady > 0.5)[0]
    return int(idx[-1]) if len(idx) else len(steady) - 1


def stress_fraction_plots(f, out):
    cg, fit = f["cg"], f["fit"]
    k = steady_index(cg)
    z = np.asarray(cg["z"])
    if "steady" in fit:
        s = fit["steady"].attrs
        inside = (z >= s["z_b"]) & (z <= s["z_s"])
        B, B_kin = s["B"], s["B_kin"]
    else:
        inside = np.asarray(cg["rho"][k]) > 0
        B = B_kin = np.nan
    phi_l = np.asarray(cg["phi_l"][k])[inside]
    phi = np.linspace(0, 1, 101)
    for kind, name, Bv, fname in (("stress", "f", B, "fig2_stress_fraction.png"),
                                  ("kinetic_stress", "f_kin", B_kin, "fig3_kinetic_fraction.png")):
        s_l = np.asarray(cg[kind + "_l"][k])[inside, 2, 2]
        s_s = np.asarray(cg[kind + "_s"][k])[inside, 2, 2]
        tot = s_l + s_s
        ok = np.abs(tot) > 0
        fig, ax = plt.subplots(figsize=(4.5, 4))
        ax.plot(phi_l[ok], (s_l / np.where(ok, tot, 1))[ok], "o", ms=3, label=f"{name}$^l$ (DEM)")
        ax.plot(1 - phi_l[ok], (s_s / np.where(ok, tot, 1))[ok], "s", ms=3, label=f"{name}$^s$ (DEM)")
        if np.isfinite(Bv):
            ax.plot(phi, phi + Bv * phi * (1 - phi), "k-", label=f"$\\phi + B\\phi(1-\\phi)$, B = {Bv:.3g}")
            ax.plot(phi, phi - Bv * phi * (1 - phi), "k--")
        ax.plot(phi, phi, ":", color="grey")
        ax.set_xlabel("$\\phi^v$")
        ax.set_ylabel(f"{name}$^v$")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=120)
        plt.close(fig)


def history_plots(f, out):
    fit = f["fit"]
    t = np.asarray(fit["t"])
    unit = "s" if f.attrs.get("units", "scaled") == "SI" else "$\\sqrt{d_s/g}$"
    for name, label, fname in (("w_rel", "$\\bar w^l - \\bar w$", "fig4_w_rel.png"),
                               ("B", "B", "fig5_B.png"), ("q", "q", "fig6_q.png")):
        fig, ax = plt.subplots(figsize=(5, 3.5))
        y, e = np.asarray(fit[name]), np.asarray(fit[name + "_se"])
        ax.errorbar(t, y, yerr=np.where(np.isfinite(e), e, 0), fmt="o-", ms=3, capsize=2)
        if name == "B":
            ax.plot(t, np.asarray(fit["B_ls"]), "s--", ms=3, label="B_ls")
            ax.plot(t, np.asarray(fit["B_kin"]), "^:", ms=3, label="B_kin")
            ax.legend(fontsize=7)
        ax.axhline(0, color="grey", lw=0.5)
        te = fit.attrs.get("t_e", np.nan)
        if np.isfinite(te):
            ax.axvline(te, color="grey", ls="--", lw=0.8)
        ax.set_xlabel(f"t [{unit}]")
        ax.set_ylabel(label)
        fig.tight_layout()
        fig.savefig(os.path.join(out, fname), dpi=120)
        plt.close(fig)


def comparison_plots(f, out):
    c = f["compare"]
    if "phi_dem" not in c:
        return
    t, z = np.asarray(c["t"]), np.asarray(c["z"])
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5), sharey=True)
    for ax, name, title in ((axes[0], "phi_dem", "DEM"), (axes[1], "phi_pde", "PDE")):
        im = ax.pcolormesh(t, z, np.asarray(c[name]).T, vmin=0, vmax=1, shading="nearest", cmap="viridis")
        ax.set_title(f"$\\phi^l(z, t)$, {title}")
        ax.set_xlabel("t")
    axes[0].set_ylabel("z above the base")
    fig.colorbar(im, ax=axes, shrink=0.9)
    fig.savefig(os.path.join(out, "phi_history.png"), dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(t, np.asarray(c["com_dem"]), "o", ms=3, label="DEM")
    ax.plot(t, np.asarray(c["com_pde"]), "-", label="PDE")
    ax.set_xlabel("t")
    ax.set_ylabel("centre of mass of the large particles")
    ax.set_title(f"verdict: {c.attrs['verdict']}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "centre_of_mass.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    run, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    with h5py.File(run, "r") as f:
        if "fit" in f and len(f["fit"]["t"]) > 0:
            stress_fraction_plots(f, out)
            history_plots(f, out)
        if "compare" in f:
            comparison_plots(f, out)
    print(f"plots in {out}")


if __name__ == "__main__":
    main()
