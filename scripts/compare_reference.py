#!/usr/bin/python3
"""Compare a run file against a stored reference (docs/data/*.h5): the per-window fits (B, B_kin,
u_mean, centre-of-mass separation) and the q routes, each difference against the combined block
errors. Exit 1 when some difference exceeds K combined standard errors (default 3).
Usage: scripts/compare_reference.py REFERENCE.h5 RUN.h5 [K]"""
import sys

import h5py
import numpy as np


def main():
    ref_path, run_path = sys.argv[1], sys.argv[2]
    k = float(sys.argv[3]) if len(sys.argv) > 3 else 3.0
    ref, run = h5py.File(ref_path, "r"), h5py.File(run_path, "r")
    bad = 0
    t_ref, t_run = ref["fit/t"][:], run["fit/t"][:]
    common = [t for t in t_ref if np.any(np.isclose(t_run, t))]
    print(f"{len(common)} common windows; differences in units of the combined standard error")
    for name in ["u_mean", "B", "B_ls", "B_kin", "w_rel", "h"]:
        a, sa = ref[f"fit/{name}"][:], ref[f"fit/{name}_se"][:]
        b, sb = run[f"fit/{name}"][:], run[f"fit/{name}_se"][:]
        worst = 0.0
        for t in common:
            i, j = int(np.argmin(abs(t_ref - t))), int(np.argmin(abs(t_run - t)))
            se = np.hypot(sa[i], sb[j])
            z = abs(a[i] - b[j]) / se if se > 0 else (0.0 if a[i] == b[j] else np.inf)
            worst = max(worst, z)
        flag = "" if worst <= k else "  <-- beyond"
        bad += worst > k
        print(f"{name:8s} largest |difference| = {worst:.2f} se{flag}")
    for route in ["q_eq9", "q_wrel", "q_com", "q_pde_fit"]:
        a, sa = ref["fit"].attrs[route], ref["fit"].attrs[route + "_se"]
        b, sb = run["fit"].attrs[route], run["fit"].attrs[route + "_se"]
        se = np.hypot(sa, sb)
        z = abs(a - b) / se if se > 0 else 0.0
        flag = "" if z <= k or not np.isfinite(z) else "  <-- beyond"
        bad += bool(np.isfinite(z) and z > k)
        print(f"{route:9s} {a:.4g} vs {b:.4g}: {z:.2f} se{flag}")
    print("regression: " + ("agree" if bad == 0 else f"{bad} quantities beyond {k} se"))
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
