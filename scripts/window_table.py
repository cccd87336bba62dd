#!/usr/bin/python3
"""Per transient window, several runs side by side (e.g. one case on two engines, or soft against
stiff contacts): mean velocity, zbar_l - zbar_s, B (eq. 15) and B_kin with their block errors,
and each run's DEM wall time and particle-steps per second (/dem wall_s, particle_steps_per_s).
Usage: scripts/window_table.py LABEL=RUN.h5 ...   (Debian python3-numpy/h5py; Markdown on stdout)"""
import sys

import h5py
import numpy as np


def main(args):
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
