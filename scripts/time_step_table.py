#!/usr/bin/python3
"""The time-step study's table (docs/verification.md, "the time step"): for each dt, the mean
over its runs (seeds) of the mean velocity, B, B_kin, q by every route, the steady phi_l(z) and
the segregation history zbar_l - zbar_s, each with its error (the seed spread / sqrt(N) with two
seeds or more, else the run's own block error), and each difference to the reference dt in units
of the combined error. Wall times from a sweep's summary.h5 where given.
Usage: scripts/time_step_table.py REF LABEL=RUN.h5[,RUN.h5...] ... [--wall SUMMARY.h5 ...]
       (Debian python3-numpy/h5py; prints Markdown on stdout)"""
import sys

import h5py
import numpy as np


def read(path):
    with h5py.File(path, "r") as f:
        fit, cg = f["fit"], f["cg"] if "cg" in f else None
        s = fit["steady"].attrs if "steady" in fit else {}
        r = {k: (float(s[k]), float(s[k + "_se"])) for k in ("u_mean", "B", "B_kin") if k in s}
        for k in ("q_eq9", "q_wrel", "q_com"):
            r[k] = (float(fit.attrs[k]), float(fit.attrs[k + "_se"]))
        if cg is not None:  # the stored references in docs/data keep /fit, not /cg
            k = int(np.nonzero(np.asarray(cg["steady"]) > 0.5)[0][-1])
            r["phi_l"] = np.asarray(cg["phi_l"][k])
            r["phi"] = np.asarray(cg["phi"][k])
        d = np.asarray(fit["com_l"]) - np.asarray(fit["com_s"])
        r["seg_end"] = (float(d[-1]), float(np.hypot(fit["com_l_se"][-1], fit["com_s_se"][-1])))
        r["dt"] = float(f["dem"].attrs["dt"])
    return r


def combine(values):
    values = [x for x in values if np.isfinite(x[0])]  # a run with no q (an accelerating flow)
    if not values:
        return np.nan, np.nan
    v = np.array([x[0] for x in values])
    e = np.array([x[1] for x in values])
    if len(v) >= 2:
        return v.mean(), max(v.std(ddof=1) / np.sqrt(len(v)), np.sqrt((e ** 2).sum()) / len(v))
    return v[0], e[0]


def main(argv):
    walls = {}
    if "--wall" in argv:
        i = argv.index("--wall")
        for path in argv[i + 1:]:
            with h5py.File(path, "r") as f:
                t = f["table"]
                for name, w in zip(t["index"][:], t["wall_s"][:]):
                    walls[int(name)] = float(w)
        argv = argv[:i]
    ref = argv[0]
    groups = {}
    for arg in argv[1:]:
        label, files = arg.split("=", 1)
        groups[label] = [read(p) for p in files.split(",")]
    keys = ["u_mean", "B", "B_kin", "q_eq9", "q_wrel", "q_com", "seg_end"]
    table = {}
    for label, runs in groups.items():
        table[label] = {k: combine([r[k] for r in runs if k in r]) for k in keys}
    rz = groups[ref][0]
    has_phi = all("phi_l" in r for runs in groups.values() for r in runs)
    if has_phi:
        phi_ref = np.mean([r["phi_l"] for r in groups[ref]], axis=0)
        inside = rz["phi"] > 0.3
    print("| dt | runs | " + " | ".join(keys) + " | L1(phi_l - ref) |")
    print("|---" * (len(keys) + 3) + "|")
    for label, runs in groups.items():
        cells = []
        for k in keys:
            v, e = table[label][k]
            cell = f"{v:.4g} ± {e:.2g}"
            if label != ref:
                rv, re = table[ref][k]
                z = (v - rv) / np.hypot(e, re) if np.hypot(e, re) > 0 else np.nan
                cell += f" ({z:+.1f}σ)"
            cells.append(cell)
        l1 = "–"
        if has_phi:
            phi = np.mean([r["phi_l"] for r in runs], axis=0)
            l1 = f"{np.mean(np.abs(phi - phi_ref)[inside]):.4f}"
        print(f"| {label} | {len(runs)} | " + " | ".join(cells) + f" | {l1} |")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1:])
