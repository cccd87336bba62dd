#!/usr/bin/python3
"""Per transient window, several runs side by side (e.g. one case on two engines, or soft against
stiff contacts): mean velocity, zbar_l - zbar_s, B (eq. 15) and B_kin with their block errors,
and each run's DEM wall time and particle-steps per second (/dem wall_s, particle_steps_per_s).
With --span T0 T1, also the mean over the windows centred in [T0, T1] of each quantity, ± the
standard deviation of those windows over sqrt(their number) (the windows' scatter, so it holds
whatever the correlation inside a window), and each run's difference from the first run in units
of the two errors combined in quadrature (independent runs).
Usage: scripts/window_table.py [--span T0 T1] LABEL=RUN.h5 ...   (Debian python3-numpy/h5py;
Markdown on stdout)"""
import sys

import h5py
import numpy as np


NAMES = {"u": "mean velocity", "seg": "zbar_l - zbar_s", "B": "B (eq. 15)", "B_kin": "B_kin"}


def span_table(runs, cols, t0, t1):
    """Mean of each quantity over the windows centred in [t0, t1], with the windows' scatter."""
    print(f"Windows centred in [{t0:g}, {t1:g}]: mean ± sd/sqrt(n) over the windows; "
          f"difference from {runs[0]['label']} in combined errors.")
    print()
    print("| quantity | " + " | ".join(r["label"] for r in runs) + " |")
    print("|---" * (1 + len(runs)) + "|")
    for c in cols:
        cells, ref = [], None
        for r in runs:
            t = r["t"]
            v = r[c][0][: len(t)]
            sel = (t >= t0) & (t <= t1)
            n = int(sel.sum())
            if n < 2:
                cells.append("–")
                continue
            m, e = float(np.mean(v[sel])), float(np.std(v[sel], ddof=1) / np.sqrt(n))
            cell = f"{m:.4g} ± {e:.2g} (n = {n})"
            if ref is None:
                ref = (m, e)
            else:
                z = (m - ref[0]) / np.hypot(e, ref[1])
                cell += f", {100 * (m - ref[0]) / abs(ref[0]):+.2g}%, {z:+.1f}σ"
            cells.append(cell)
        print(f"| {NAMES[c]} | " + " | ".join(cells) + " |")
    print()


def main(args):
    span = None
    if args[:1] == ["--span"]:
        span = (float(args[1]), float(args[2]))
        args = args[3:]
    runs = []
    for a in args:
        label, path = a.split("=", 1)
        with h5py.File(path, "r") as f:
            fit, dem = f["fit"], f["dem"].attrs
            runs.append({
                "label": label,
                "t": np.asarray(fit["t"]),
                "u": (np.asarray(fit["u_mean"]), np.asarray(fit["u_mean_se"])),
                "seg": (np.asarray(fit["com_l"]) - np.asarray(fit["com_s"]),
                        np.hypot(np.asarray(fit["com_l_se"]), np.asarray(fit["com_s_se"]))),
                "B": (np.asarray(fit["B"]), np.asarray(fit["B_se"])),
                "B_kin": (np.asarray(fit["B_kin"]), np.asarray(fit["B_kin_se"])),
                "engine": dem.get("engine", "sift"),
                "wall": float(dem["wall_s"]) if "wall_s" in dem else np.nan,
                "rate": float(dem["particle_steps_per_s"]) if "particle_steps_per_s" in dem else np.nan,
                "workers": int(dem["ranks"] if "ranks" in dem else dem.get("threads", 1)),
            })
    for r in runs:
        print(f"- {r['label']}: engine {r['engine']} on {r['workers']}, DEM wall {r['wall']:.0f} s, "
              f"{r['rate']:.3g} particle-steps/s")
    print()
    cols = ["u", "seg", "B", "B_kin"]
    if span:
        span_table(runs, cols, *span)
    head = " | ".join(f"{c} {r['label']}" for c in cols for r in runs)
    print(f"| t | {head} |")
    print("|---" * (1 + len(cols) * len(runs)) + "|")
    for k, t in enumerate(runs[0]["t"]):
        cells = []
        for c in cols:
            for r in runs:
                v, e = r[c]
                cells.append(f"{v[k]:.4g} ± {e[k]:.2g}" if k < len(v) else "–")
        print(f"| {t:.4g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
