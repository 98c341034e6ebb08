#!/usr/bin/python3
"""Solves FCLIB local problems with Siconos' NSGS and sets them beside the engine's solves.

    /usr/bin/python3 benches/peers/siconos.py DIR [--max-difference 1e-6]

DIR holds the files `fclib_pile` writes (step_K.h5, with the engine's impulses as
/solution) and its engine.csv (the engine's sweeps, residual and time per file). Each file
is read with h5py in FCLIB's layout (/fclib_local/W as compressed columns, vectors/q,
vectors/mu, spacedim) and solved from zero by Siconos' nonlinear Gauss-Seidel
(SICONOS_FRICTION_2D_NSGS through fc2d_driver, SICONOS_FRICTION_3D_NSGS through
fc3d_driver).

The two solvers stop on different errors. Siconos' is ||r - P_K(r - u_hat)|| (rho = 1)
over ||q|| + 1 (2D) or ||q|| (3D); the engine's (docs/theory.md) is the same natural map
with rho = 1/W_nn per contact, over max(||r||, ||rho q|| of the closing contacts). So each
Siconos solution is judged by the engine's residual, recomputed here from r and
u = W r + q, and Siconos' tolerance is divided by 10 until its solution meets the engine's
tolerance: both are then timed at the same residual. Printed per file: the contacts, both
residuals (engine's definition), sweeps and times, Siconos' own tolerance, and the largest
differences of the impulses and of the velocities relative to their largest magnitude.
Exits 1 when an impulse differs by more than --max-difference.
"""

import argparse
import csv
import pathlib
import sys
import time

# Debian's python3-siconos is built against Debian's numpy 1.x; a numpy 2 installed by pip
# under /usr/local would shadow it and break the import.
sys.path.insert(0, "/usr/lib/python3/dist-packages")

import h5py  # noqa: E402
import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import siconos.numerics as sn  # noqa: E402


def read_fclib(path):
    """The local problem (dim, W, q, mu) and the stored solution r of an FCLIB file."""
    with h5py.File(path, "r") as f:
        local = f["fclib_local"]
        dim = int(local["spacedim"][0])
        w = local["W"]
        m, n, nz = int(w["m"][0]), int(w["n"][0]), int(w["nz"][0])
        p, i, x = w["p"][:], w["i"][:], w["x"][:]
        if nz == -1:
            stored = int(p[-1])
            matrix = sp.csc_matrix((x[:stored], i[:stored], p), shape=(m, n))
        elif nz >= 0:
            matrix = sp.coo_matrix((x[:nz], (i[:nz], p[:nz])), shape=(m, n)).tocsc()
        else:
            raise ValueError(f"{path}: W stored with nz = {nz} (only -1 and triplets read)")
        q = local["vectors"]["q"][:]
        mu = local["vectors"]["mu"][:]
        r = f["solution"]["r"][:] if "solution" in f else None
    return dim, matrix, q, mu, r


def engine_residual(dim, w, q, mu, r):
    """The engine's residual of r (docs/theory.md), written from its definition."""
    u = w @ r + q
    nc = len(mu)
    rho = 1.0 / w.diagonal()[0::dim]
    rr = r.reshape(nc, dim)
    uu = u.reshape(nc, dim)
    qq = q.reshape(nc, dim)
    slip = np.linalg.norm(uu[:, 1:], axis=1)
    x_n = rr[:, 0] - rho * (uu[:, 0] + mu * slip)
    x_t = rr[:, 1:] - rho[:, None] * uu[:, 1:]
    t = np.linalg.norm(x_t, axis=1)
    # Projection onto K = {|x_t| <= mu x_n}: inside, polar cone, or onto the mantle.
    inside = t <= mu * x_n
    polar = (mu * t <= -x_n) & ~inside
    p_n = np.where(inside, x_n, np.where(polar, 0.0, (x_n + mu * t) / (1.0 + mu * mu)))
    scale_t = np.where(inside, 1.0, np.where(polar, 0.0, mu * p_n / np.where(t > 0, t, 1.0)))
    p_t = x_t * scale_t[:, None]
    error = np.sqrt(np.sum((rr[:, 0] - p_n) ** 2) + np.sum((rr[:, 1:] - p_t) ** 2))
    closing = qq[:, 0] < 0
    needed = np.sqrt(np.sum((qq[closing] * rho[closing, None]) ** 2))
    scale = max(np.linalg.norm(r), needed)
    return error / scale if scale > 0 else error


def siconos_problem(dim, w, q, mu):
    """A Siconos FrictionContactProblem: W as 2x2 sparse blocks in 2D (fc2d's NSGS reads
    only dense or block storage), compressed columns in 3D."""
    csc = sp.csc_matrix(w)
    csc.indices = csc.indices.astype(np.int64)
    csc.indptr = csc.indptr.astype(np.int64)
    if dim == 2:
        info, blocks = sn.SBM_from_csparse(2, csc)
        if info != 0:
            raise RuntimeError("SBM_from_csparse failed")
        matrix = sn.NM_create(sn.NM_SPARSE_BLOCK, w.shape[0], w.shape[1])
        matrix.matrix1 = blocks
        return sn.FrictionContactProblem(2, matrix, q, mu), blocks
    return sn.FrictionContactProblem(3, csc, q, mu), None


def solve_siconos(dim, problem, n, tolerance):
    """NSGS from zero at Siconos tolerance `tolerance`: r, u, sweeps, seconds."""
    solver = sn.SICONOS_FRICTION_2D_NSGS if dim == 2 else sn.SICONOS_FRICTION_3D_NSGS
    options = sn.SolverOptions(solver)
    options.dparam[sn.SICONOS_DPARAM_TOL] = tolerance
    options.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 100000
    r, u = np.zeros(n), np.zeros(n)
    driver = sn.fc2d_driver if dim == 2 else sn.fc3d_driver
    start = time.perf_counter()
    driver(problem, r, u, options)
    seconds = time.perf_counter() - start
    return r, u, int(options.iparam[sn.SICONOS_IPARAM_ITER_DONE]), seconds


def engine_rows(folder):
    path = folder / "engine.csv"
    if not path.exists():
        return {}
    with open(path, newline="") as f:
        return {row["file"]: row for row in csv.DictReader(f)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=pathlib.Path)
    parser.add_argument("--tolerance", type=float, default=None,
                        help="engine residual to reach (default: the engine's, from engine.csv)")
    parser.add_argument("--max-difference", type=float, default=1e-6)
    args = parser.parse_args()
    engine = engine_rows(args.folder)
    files = sorted(args.folder.glob("*.h5"))
    if not files:
        print(f"no FCLIB files in {args.folder}")
        return 1
    print("file contacts | engine: residual sweeps seconds | siconos: residual sweeps seconds "
          "tolerance | max dr/|r| max du/|u|")
    worst = 0.0
    for path in files:
        dim, w, q, mu, r_engine = read_fclib(path)
        row = engine.get(path.name, {})
        target = args.tolerance or float(row.get("residual_target", 0) or 0) or 1e-4
        if "residual" in row and args.tolerance is None:
            target = max(float(row["residual"]), 1e-16)
        problem, _blocks = siconos_problem(dim, w, q, mu)
        tolerance = target
        while True:
            r, u, sweeps, seconds = solve_siconos(dim, problem, len(q), tolerance)
            residual = engine_residual(dim, w, q, mu, r)
            if residual <= target or tolerance < 1e-15:
                break
            tolerance /= 10.0
        if r_engine is None:
            r_engine = r
        u_engine = w @ r_engine + q
        dr = np.max(np.abs(r - r_engine)) / max(np.max(np.abs(r_engine)), 1e-300)
        du = np.max(np.abs(u - u_engine)) / max(np.max(np.abs(u_engine)), 1e-300)
        worst = max(worst, dr)
        print(f"{path.name} {len(mu)} | {float(row.get('residual', 'nan')):.2e} "
              f"{row.get('sweeps', '?')} {float(row.get('seconds', 'nan')):.4f} | "
              f"{residual:.2e} {sweeps} {seconds:.4f} {tolerance:.0e} | {dr:.2e} {du:.2e}")
    print(f"largest impulse difference {worst:.2e} (limit {args.max_difference:.0e})")
    return 0 if worst <= args.max_difference else 1


if __name__ == "__main__":
    sys.exit(main())
