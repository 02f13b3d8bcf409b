"""The stability of imex_newmark's partition of the flagship's linear track (docs/engine.md, "Blocks
in sequence"): the rails and the six slabs of the shipped flagship case, with the constant K and C
of its linear elements (the system Jacobian at the start state, restricted to the track's
coordinates), integrated by the implicit-explicit step of imex_newmark.hpp with each rail and each
slab one block, and the pads' couplings between them either

- at the predictor on both sides (block Jacobi, `sequential_blocks: false`), or
- solved in sequence (block Gauss-Seidel, the default): the slabs first, each rail's right-hand
  side less (beta h^2 K_rs + gamma h C_rs) a_s.

Prints one JSON object: per step, the spectral radius of the step map on (q, v, a) (numpy's
eigenvalues of the 3n x 3n matrix; > 1 is unstable) for both, and the split's indicator
lambda = max eig M^-1/2 (beta h^2 K_off + gamma h C_off) M^-1/2 (Jacobi's step is Newmark's with the
mass M' = M - (beta h^2 K_off + gamma h C_off), indefinite once lambda > 1), with the coordinates its
eigenvector is largest on. A few minutes on one core.

    python3 bench/imex_split.py
    python3 bench/imex_split.py --steps 5e-4 1e-3
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import scipy.linalg as sl


def track_matrices():
    """M, K, C of the flagship's track coordinates (rails and slabs), their names and owners."""
    from raildyn.case import flagship_case

    built = flagship_case().override({"run": {"distance": 50.0}}).build()
    core = built.model.core
    names = list(core.coordinate_names)
    jac = core.system_jacobian(built.start.to_core(), "at_time")
    track = [i for i, n in enumerate(names) if n.split(".")[0].endswith("rail") or "_slab" in n.split(".")[0]]
    pick = np.ix_(track, track)
    owners = np.array([names[i].split(".")[0] for i in track])
    return (np.asarray(core.mass_matrix())[pick], np.asarray(jac["K"])[pick], np.asarray(jac["C"])[pick],
            [names[i] for i in track], owners)


def step_map(m, k, c, h, lhs, beta=0.25, gamma=0.5):
    """The step map of (q, v, a) for lhs a_{n+1} = -K q~ - C v~ (q~, v~ the Newmark predictor)."""
    n = m.shape[0]
    eye, zero = np.eye(n), np.zeros((n, n))
    pq = np.hstack([eye, h * eye, h * h * (0.5 - beta) * eye])
    pv = np.hstack([zero, eye, h * (1.0 - gamma) * eye])
    a = np.linalg.solve(lhs, -k @ pq - c @ pv)
    return np.vstack([pq + beta * h * h * a, pv + gamma * h * a, a])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=float, nargs="+", default=[5e-4, 8e-4, 1e-3, 2e-3], help="[s]")
    a = ap.parse_args()
    beta, gamma = 0.25, 0.5
    m, k, c, names, owners = track_matrices()
    same = owners[:, None] == owners[None, :]
    rail = np.array([o.endswith("rail") for o in owners])
    chol = np.linalg.cholesky(m)
    rows = []
    for h in a.steps:
        full = m + gamma * h * c + beta * h * h * k
        diagonal = np.where(same, full, 0.0)
        coupling = np.where(same, 0.0, full)  # beta h^2 K_off + gamma h C_off
        sequential = diagonal + np.where(rail[:, None] & ~rail[None, :], coupling, 0.0)  # rails see the slabs' a
        scaled = sl.solve_triangular(chol, sl.solve_triangular(chol, coupling, lower=True).T, lower=True).T
        w, v = np.linalg.eigh(0.5 * (scaled + scaled.T))
        top = np.argsort(-np.abs(v[:, np.argmax(w)]))[:3]
        rows.append({"step_s": h,
                     "split_indicator_lambda": round(float(w.max()), 4),
                     "lambda_largest_on": [names[i] for i in top],
                     "spectral_radius_jacobi": round(float(np.abs(np.linalg.eigvals(step_map(m, k, c, h, diagonal))).max()), 5),
                     "spectral_radius_sequential": round(float(np.abs(np.linalg.eigvals(step_map(m, k, c, h, sequential))).max()), 5)})
    print(json.dumps({"benchmark": "imex_split", "case": "flagship track (rails and slabs)",
                      "coordinates": int(m.shape[0]), "beta": beta, "gamma": gamma, "steps": rows}))


if __name__ == "__main__":
    main()
