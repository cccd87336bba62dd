#!/usr/bin/python3
"""The SciPy peer of bench/pde_work_precision: the segregation-diffusion equation (DESIGN §5)
    phi_t + (q phi (1 - phi))_z = (D phi_z)_z  on [0, h],  zero total flux at both walls,
by the method of lines as a SciPy user would write it: central finite volumes (F at the mean of
the two cell values, the two-point diffusive flux), solve_ivp's BDF with the tridiagonal Jacobian
sparsity (its own grouped finite differences and sparse LU). The same discretisation as sift's
`central` scheme, so the two differ in their integrators only.

Usage: scipy_mol.py Q D H PHI0 T_END CELLS RTOL ATOL REPS
Prints `median_ms MS nfev N` and then the CELLS cell averages at T_END on one line, for the
caller to measure against the exact solution. Timing: the CPU time of solve_ivp only (median of REPS; CPU, not wall, time: a loaded machine slows the wall clock, not the work).
(Debian python3-numpy, python3-scipy.)"""
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import diags


def main(argv):
    q, D, h, phi0, t_end = (float(a) for a in argv[:5])
    n, rtol, atol, reps = int(argv[5]), float(argv[6]), float(argv[7]), int(argv[8])
    dz = h / n
    G = np.zeros(n + 1)  # total flux at faces 0..n; the walls stay zero

    def rhs(_t, phi):
        m = 0.5 * (phi[:-1] + phi[1:])
        G[1:-1] = q * m * (1.0 - m) - D * (phi[1:] - phi[:-1]) / dz
        return -(G[1:] - G[:-1]) / dz

    sparsity = diags([1, 1, 1], [-1, 0, 1], shape=(n, n))
    y0 = np.full(n, phi0)
    times, sol = [], None
    for _ in range(max(1, reps)):
        start = time.process_time()
        sol = solve_ivp(rhs, (0.0, t_end), y0, method="BDF", rtol=rtol, atol=atol,
                        jac_sparsity=sparsity, t_eval=[t_end])
        times.append(1e3 * (time.process_time() - start))
    if not sol.success:
        sys.exit(f"solve_ivp failed: {sol.message}")
    print(f"median_ms {np.median(times):.6g} nfev {sol.nfev}")
    print(" ".join(f"{v:.17g}" for v in sol.y[:, -1]))


if __name__ == "__main__":
    if len(sys.argv) != 10:
        sys.exit(__doc__)
    main(sys.argv[1:])
