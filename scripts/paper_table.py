#!/usr/bin/python3
"""The seed paper's numbers beside sift's, one column per scene, several seeds per scene:
B (eq. 15) and B_ls in the steady window, B_kin, B with the equal split, t_e, the time to 90%
segregation, q by every route and the verdict. A scene's value is the mean over its seeds
± the standard error of that mean from the seeds' scatter (s/sqrt(n)); [b] is the mean block
error of one run (the uncertainty within a run). With one seed only the block error is given.
Runs must be SI cases (the paper's units); values a run lacks (no steady window, no comparison)
read n/a.

Usage: scripts/paper_table.py LABEL=RUN.h5[,RUN.h5...] ... [--equal LABEL=CG.h5[,CG.h5...]]
  RUN.h5: `sift run` files of one scene (seeds); CG.h5: `sift cg RUN.h5 --set cg.split="equal"`
  files of those runs (for B with the equal split), matched to their runs by the source_run
  attribute `sift cg` writes, or, when none matches (RUN.h5 are docs/data extracts), by
  position. Markdown on stdout.
(Debian python3-numpy, python3-h5py.)"""
import sys

import h5py
import numpy as np

# Weinhart, Luding & Thornton (2013), d_l/d_s = 1.5 (docs/verification.md, first table).
PAPER = {
    "B": "≈ 0.02",
    "B_ls": "—",
    "B_kin": "≈ −0.38",
    "B_equal": "≈ 0.1",
    "u_mean": "—",
    "t_e": "≈ 2.5 s",
    "t90_dem": "≈ 30 s (complete)",
    "t90_pde": "—",
    "q_eq9": "—",
    "q_wrel": "—",
    "q_com": "—",
    "q_pde_fit": "—",
    "D_pde_fit": "—",
    "mean_l1": "—",
    "verdict": "—",
    "max_overlap": "—",
    "wall_s": "—",
}

ROWS = [
    ("B", "B (eq. 15), steady"),
    ("B_ls", "B_ls, steady"),
    ("B_kin", "B_kin, steady"),
    ("B_equal", "B with the equal split, steady"),
    ("u_mean", "mean velocity, steady [m/s]"),
    ("t_e", "equilibration time t_e [s]"),
    ("t90_dem", "90% segregation, DEM [s]"),
    ("t90_pde", "90% segregation, seeded PDE [s]"),
    ("q_eq9", "q, eq. 9 (pooled B, c) [mm/s]"),
    ("q_wrel", "q, w_l − w = q ⟨φ_s⟩_l [mm/s]"),
    ("q_com", "q, centre-of-mass slope [mm/s]"),
    ("q_pde_fit", "q, PDE least squares [mm/s]"),
    ("D_pde_fit", "D, PDE least squares [mm²/s]"),
    ("mean_l1", "mean L1(φ_l DEM, seeded PDE)"),
    ("verdict", "verdict"),
    ("max_overlap", "largest overlap [% of d_s]"),
    ("wall_s", "DEM wall time [s] (workers)"),
]

SCALE = {"q_eq9": 1e3, "q_wrel": 1e3, "q_com": 1e3, "q_pde_fit": 1e3, "D_pde_fit": 1e6}


NONE = (np.nan, np.nan)


def steady(f, name):
    if "fit/steady" not in f:
        return NONE
    s = f["fit/steady"].attrs
    return float(s.get(name, np.nan)), float(s.get(name + "_se", np.nan))


def run_values(path):
    """One run's values: name -> (value, block error)."""
    with h5py.File(path, "r") as f:
        if f.attrs.get("units", "scaled") != "SI":
            sys.exit(f"{path}: not an SI run (the table is in the paper's units)")
        v = {name: steady(f, name) for name in ("B", "B_ls", "B_kin", "u_mean")}
        fit, cmp = f["fit"].attrs, f["compare"].attrs if "compare" in f else {}
        v["t_e"] = (float(fit.get("t_e", np.nan)), np.nan)
        for name in ("q_eq9", "q_wrel", "q_com", "q_pde_fit", "D_pde_fit"):
            v[name] = (float(fit.get(name, np.nan)) * SCALE[name],
                       float(fit.get(name + "_se", np.nan)) * SCALE[name])
        for name in ("t90_dem", "t90_pde", "mean_l1"):
            v[name] = (float(cmp[name]) if name in cmp else np.nan, np.nan)
        v["verdict"] = str(cmp.get("verdict", "none"))
        dem = f["dem"].attrs
        v["max_overlap"] = (100 * float(dem.get("max_overlap", np.nan)), np.nan)
        v["wall_s"] = (float(dem.get("wall_s", np.nan)), np.nan)
        # the workers of the run's last segment (a resume may change them; wall_s sums all)
        v["workers"] = (f"{int(dem['ranks'])} ranks" if "ranks" in dem else
                        f"{int(dem.get('threads', 0))} thread{'s' if int(dem.get('threads', 0)) != 1 else ''}")
        return v


def cell(values):
    """Mean ± seed spread [mean block error] over the seeds' (value, block error) pairs."""
    x = np.array([a for a, _ in values], dtype=float)
    b = np.array([e for _, e in values], dtype=float)
    ok = np.isfinite(x)
    if not ok.any():
        return "n/a"
    x, b = x[ok], b[ok]
    if len(x) == 1:
        return (pm(x[0], b[0]) if np.isfinite(b[0]) else f"{x[0]:.3g}") + " (1 seed)"
    spread = np.std(x, ddof=1) / np.sqrt(len(x))
    block = f" [b {rounded(np.nanmean(b), decimals(np.nanmean(b)))}]" if np.isfinite(b).any() else ""
    return f"{pm(x.mean(), spread)}{block} ({len(x)} seeds)"


def decimals(err):
    """Decimal places that give an error two significant digits."""
    return max(0, 1 - int(np.floor(np.log10(abs(err))))) if err > 0 else 3


def rounded(y, places):
    return f"{y:.{places}f}".replace("-", "−")


def pm(value, err):
    """value ± err, the error to two significant digits and the value to the same place."""
    if not np.isfinite(err) or err <= 0:
        return f"{value:.3g}"
    places = decimals(err)
    return f"{rounded(value, places)} ± {rounded(err, places)}"


def parse(args):
    scenes, equal, target = {}, {}, None
    for a in args:
        if a == "--equal":
            target = equal
            continue
        label, paths = a.split("=", 1)
        (scenes if target is None else equal)[label] = paths.split(",")
    return scenes, equal


def main(args):
    scenes, equal = parse(args)
    if not scenes:
        sys.exit(__doc__)
    runs = {label: [run_values(p) for p in paths] for label, paths in scenes.items()}
    for label, paths in equal.items():
        if label not in scenes:
            sys.exit(f"--equal {label}: no scene of that label")
        by_source = {}
        for p in paths:
            with h5py.File(p, "r") as f:
                src = f.attrs.get("source_run", "")
                by_source[src.decode() if isinstance(src, bytes) else src] = steady(f, "B")
        names = [r.split("/")[-1] for r in scenes[label]]
        if not any(k.split("/")[-1] in names for k in by_source) and len(paths) == len(names):
            # extracts (docs/data) carry no frames and another name: pair in the order given
            print(f"--equal {label}: paired with the runs in the order given", file=sys.stderr)
            for v, p in zip(runs[label], paths):
                with h5py.File(p, "r") as f:
                    v["B_equal"] = steady(f, "B")
            continue
        for run_path, v in zip(scenes[label], runs[label]):
            match = [k for k in by_source if k and (k == run_path or k.endswith("/" + run_path.split("/")[-1]))]
            if len(match) != 1:
                sys.exit(f"--equal {label}: no (or no single) CG file made from {run_path}")
            v["B_equal"] = by_source.pop(match[0])
        if by_source:
            sys.exit(f"--equal {label}: {', '.join(by_source)} belong to no run of the scene")
    labels = list(runs)
    print("| quantity | paper (d_l/d_s = 1.5) | " + " | ".join(labels) + " |")
    print("|---|---|" + "---|" * len(labels))
    for name, text in ROWS:
        cells = []
        for label in labels:
            if name == "verdict":
                cells.append(", ".join(v["verdict"] for v in runs[label]))
            elif name == "wall_s":
                cells.append(", ".join(f"{v['wall_s'][0]:.0f} ({v['workers']})" for v in runs[label]))
            else:
                cells.append(cell([v.get(name, (np.nan, np.nan)) for v in runs[label]]))
        print(f"| {text} | {PAPER[name]} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
