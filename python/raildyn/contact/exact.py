"""Kalker's exact theory of steady rolling contact on a Hertz ellipse, discretised: the independent
reference against which the creep laws are verified (docs/contact.md, "The exact theory as a
reference"). Written from the equations of Kalker's book (J.J. Kalker, Three-dimensional elastic
bodies in rolling contact, Kluwer 1990, ch. 2 and 5) and Johnson (Contact mechanics, 1985, eq.
2.19 and sec. 3.5); it shares no code with the creep laws of the C++ core.

Model. Two quasi-identical elastic half-spaces (combined shear modulus G, Poisson ratio nu), so the
normal and tangential problems decouple; the normal pressure is Hertz's,
p_n = 3 N / (2 pi a b) sqrt(1 - x^2/a^2 - y^2/b^2); x is the rolling direction (the materials flow
from the leading edge x = +a to the trailing edge x = -a), a the semi-axis along x. Unknown: the
traction p of the rail on the wheel, constant on each rectangle of a grid on the ellipse.

- Displacement difference (wheel minus rail) at the element centres, u = A p, from the Cerruti
  point load integrated exactly over each rectangle (Kalker 1990, sec. 5.2):
  A_xx = [(1 - nu) I(1/r) + nu I(x^2/r^3)] / (pi G), A_yy = [(1 - nu) I(1/r) + nu I(y^2/r^3)] / (pi G),
  A_xy = nu I(x y / r^3) / (pi G), with the primitives x asinh(y/|x|) + y asinh(x/|y|),
  y asinh(x/|y|), x asinh(y/|x|) and -r of the three integrands.
- Slip (steady rolling, Kalker's discretisation with a shift of one element dx): the slip velocity
  over the rolling speed at an element centre is s = w + (u(x) - u(x + dx)) / dx with the rigid
  slip w = (xi - phi y, eta + phi x), i.e. s = w + D p, D = (A - A_shifted) / dx.
- Coulomb: |p| <= mu p_n; where |p| < mu p_n, s = 0 (adhesion); where s != 0, p = -mu p_n s / |s|.

Solved by a semismooth Newton method on the complementarity function of Alart-Curnier and
Hueber-Stadler-Wohlmuth, max(g, |q + c s|) q - g (q + c s) = 0 per element (q = -p, g = mu p_n),
with dense LU of the 2 n x 2 n Jacobian; converged when the stick/slip partition is unchanged and
the residual is below 1e-10 of the traction bound. Totals: Fx = sum p_x dA, Fy = sum p_y dA,
Mz = sum (x p_y - y p_x) dA: raildyn's convention, Fx = -G a b C11 xi in the linear limit.

Grid (the reference): strips across the ellipse, each divided into equal elements spanning the
strip's chord, near-square elements (about `elements` of them), so that the patch's edge is followed
and the error is smooth in the element size; Richardson's extrapolation 2 F(h) - F(2 h) removes
its first-order part. CONTACT's uniform grid (with its discrete normal problem and its offset of
the spin term, dx / 6) is an option, to reproduce CONTACT's published runs.

Its own error (docs/contact.md; checked by the verification manual, case contact.exact): the
linear limit within 0.5 % of Kalker's table (a/b = 0.3 ... 3.3); the forces within about
0.005 mu N of a twice finer grid in spin cases and 0.001 mu N without spin; CONTACT's
fastsim.ref_out case 1 reproduced to 0.02 % (Fy) and 0.01 % (Mz) on CONTACT's own grid.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

__all__ = ["ExactForce", "solve", "linear_coefficients"]


@dataclass(frozen=True)
class ExactForce:
    """Total tangential force [N] and spin moment [N m] of the rail on the wheel; the counts of
    elements in contact and in slip, and the Newton iterations used."""

    fx: float
    fy: float
    mz: float
    n_contact: int
    n_slip: int
    iterations: int


def _prim_one_over_r(x, y):
    return x * np.arcsinh(y / np.abs(x)) + y * np.arcsinh(x / np.abs(y))


def _prim_xx(x, y):  # x^2 / r^3
    return y * np.arcsinh(x / np.abs(y))


def _prim_yy(x, y):  # y^2 / r^3
    return x * np.arcsinh(y / np.abs(x))


def _prim_xy(x, y):  # x y / r^3
    return -np.hypot(x, y)


def _rectangle(prim, x, y, hx, hy):
    """Integral over the rectangle [x - hx, x + hx] x [y - hy, y + hy] of the integrand whose
    primitive is `prim` (x, y: field point minus rectangle centre)."""
    return prim(x + hx, y + hy) - prim(x - hx, y + hy) - prim(x + hx, y - hy) + prim(x - hx, y - hy)


def _influence(x, y, dx, dy, nu, shift):
    """Steady-rolling matrix (2 n x 2 n, per unit G, components ordered (x of all, y of all)) of
    the rectangles centred at (x, y) with sides (dx, dy): D = (A - A_shifted) / dx, A at the
    centres, A_shifted at the centres moved by `shift` (each element's dx) toward the leading
    edge."""
    hx, hy = 0.5 * dx[None, :], 0.5 * dy[None, :]  # of the source rectangles
    ry = y[:, None] - y[None, :]  # field minus source centre

    def coefficients(rx):
        one = _rectangle(_prim_one_over_r, rx, ry, hx, hy)
        xx = ((1 - nu) * one + nu * _rectangle(_prim_xx, rx, ry, hx, hy)) / np.pi
        yy = ((1 - nu) * one + nu * _rectangle(_prim_yy, rx, ry, hx, hy)) / np.pi
        xy = nu * _rectangle(_prim_xy, rx, ry, hx, hy) / np.pi
        return xx, yy, xy

    rx = x[:, None] - x[None, :]
    here, ahead = coefficients(rx), coefficients(rx + shift[:, None])
    n = x.size
    D = np.empty((2 * n, 2 * n))
    for (r, c), k in (((0, 0), 0), ((1, 1), 1), ((0, 1), 2), ((1, 0), 2)):
        D[r * n:(r + 1) * n, c * n:(c + 1) * n] = (here[k] - ahead[k]) / shift[:, None]
    return D


def _hertz_gap(a: float, b: float):
    """Curvature coefficients (A, B) of the undeformed gap h = A x^2 + B y^2 that Hertz's theory
    pairs with the ellipse a x b under the peak pressure p0 = 1 and E* = 1 (Johnson 1985, sec.
    3.5, with e^2 = 1 - (minor / major)^2 and the complete elliptic integrals K, E)."""
    from scipy.special import ellipe, ellipk

    if np.isclose(a, b, rtol=1e-12):
        return np.pi / (4 * a), np.pi / (4 * a)
    major, minor = max(a, b), min(a, b)
    m = 1.0 - (minor / major) ** 2
    K, E = ellipk(m), ellipe(m)
    k = minor / (major * major * m)
    along_major, along_minor = k * (K - E), k * ((major / minor) ** 2 * E - K)
    return (along_major, along_minor) if a >= b else (along_minor, along_major)


def _discrete_pressure(x, y, dx, dy, a, b, nu):
    """CONTACT's normal problem on the potential grid (elements at x, y of size dx x dy): the
    pressure that closes the Hertz gap A x^2 + B y^2 - delta where it is positive, found by an
    active set; returned over p0 (the discrete counterpart of sqrt(1 - x^2/a^2 - y^2/b^2))."""
    A, B = _hertz_gap(a, b)
    h = A * x ** 2 + B * y ** 2
    rx, ry = x[:, None] - x[None, :], y[:, None] - y[None, :]
    # normal displacement difference per unit pressure with E* = 1: (1 / pi) I(1/r)
    C = _rectangle(_prim_one_over_r, rx, ry, 0.5 * dx, 0.5 * dy) / np.pi
    force = 2 * np.pi * a * b / 3  # Hertz's load for p0 = 1
    active = (x / a) ** 2 + (y / b) ** 2 < 1.2
    for _ in range(100):
        k = np.nonzero(active)[0]
        M = np.zeros((k.size + 1, k.size + 1))
        M[:k.size, :k.size] = C[np.ix_(k, k)]
        M[:k.size, -1] = -1.0
        M[-1, :k.size] = dx * dy
        sol = np.linalg.solve(M, np.concatenate([-h[k], [force]]))
        p = np.zeros(x.size)
        p[k] = sol[:-1]
        gap = h - sol[-1] + C @ p
        new = np.where(active, p > 0, gap < 0)
        if np.array_equal(new, active):
            return np.maximum(p, 0.0)
        active = new
    raise RuntimeError("exact rolling contact: the discrete normal problem did not converge in 100 active-set steps")


@lru_cache(maxsize=64)
def _grid(grid: tuple, a_over_b: float, nu: float):
    """The discretisation of the ellipse with semi-axes a = sqrt(a/b), b = 1 / sqrt(a/b) (c = 1).
    grid = ("strips", mx, my): my strips across (width 2 b / my), each divided into mx elements
    spanning the strip's chord at its centre line, so that every element is in contact and the
    strips follow the ellipse's edge (the reference: its error is smooth in the element size, so it
    extrapolates).
    grid = ("uniform", mx, my, extent, pressure): CONTACT's grid, mx x my equal rectangles on
    [-extent a, extent a] x [-extent b, extent b]; with pressure "hertz" the elements whose centre
    is inside the ellipse are in contact under Hertz's pressure at the centres, with "discrete" the
    discrete normal problem decides (as CONTACT does). Returns the element centres x, y, the
    pressure over its peak (Hertz: sqrt(1 - x^2/a^2 - y^2/b^2)), the element areas and lengths
    along x, and the steady-rolling matrix D."""
    a, b = np.sqrt(a_over_b), 1.0 / np.sqrt(a_over_b)
    if grid[0] == "strips":
        _, mx, my = grid
        dy = 2 * b / my
        yc = -b + (np.arange(my) + 0.5) * dy
        half = a * np.sqrt(1.0 - (yc / b) ** 2)  # chord half-length of each strip
        dxs = 2 * half / mx
        x = (half[:, None] - (np.arange(mx)[None, :] + 0.5) * dxs[:, None]).ravel()  # leading edge first
        y = np.repeat(yc, mx)
        dx = np.repeat(dxs, mx)
        dyv = np.full(x.size, dy)
        shape = np.sqrt(np.maximum(0.0, 1.0 - (x / a) ** 2 - (y / b) ** 2))
    elif grid[0] == "uniform":
        _, mx, my, extent, pressure = grid
        ddx, ddy = 2 * extent * a / mx, 2 * extent * b / my
        X, Y = np.meshgrid(-extent * a + (np.arange(mx) + 0.5) * ddx, -extent * b + (np.arange(my) + 0.5) * ddy,
                           indexing="ij")
        X, Y = X.ravel(), Y.ravel()
        if pressure == "hertz":
            shape = np.sqrt(np.maximum(0.0, 1.0 - (X / a) ** 2 - (Y / b) ** 2))
        elif pressure == "discrete":
            shape = _discrete_pressure(X, Y, ddx, ddy, a, b, nu)
        else:
            raise ValueError(f"exact rolling contact: field 'pressure' = {pressure!r} is invalid: expected 'hertz' or "
                             "'discrete'")
        inside = shape > 0
        x, y, shape = X[inside], Y[inside], shape[inside]
        dx, dyv = np.full(x.size, ddx), np.full(x.size, ddy)
    else:
        raise ValueError(f"exact rolling contact: field 'grid' = {grid[0]!r} is invalid: expected 'strips' or 'uniform'")
    return x, y, shape, dx * dyv, dx, _influence(x, y, dx, dyv, nu, dx)


class _SingleThreadedBlas:
    """Runs numpy's bundled OpenBLAS on one thread inside the block (restored after): the dense
    solves here are a few hundred unknowns, where threads only add synchronisation, and on a
    loaded machine they cost ten times the single-threaded time. A no-op where the library's
    thread control is not found (another BLAS)."""

    _lib = None

    def __enter__(self):
        lib = _SingleThreadedBlas._find()
        self.previous = None
        if lib is not None:
            self.previous = lib.get()
            lib.set(1)
        return self

    def __exit__(self, *exc):
        if self.previous is not None:
            _SingleThreadedBlas._lib.set(self.previous)
        return False

    @staticmethod
    def _find():
        if _SingleThreadedBlas._lib is None:
            import ctypes
            import glob
            import os
            found = False
            libs = os.path.join(os.path.dirname(np.__file__), os.pardir, "numpy.libs")
            for path in glob.glob(os.path.join(libs, "*openblas*")):
                try:
                    so = ctypes.CDLL(path)
                    get, set_ = so.scipy_openblas_get_num_threads64_, so.scipy_openblas_set_num_threads64_
                except (OSError, AttributeError):
                    continue
                get.restype, set_.argtypes = ctypes.c_int, [ctypes.c_int]
                _SingleThreadedBlas._lib = type("Blas", (), {"get": staticmethod(get), "set": staticmethod(set_)})
                found = True
                break
            if not found:
                _SingleThreadedBlas._lib = False
        return _SingleThreadedBlas._lib or None


def _strips(a_over_b: float, elements: int) -> tuple[int, int]:
    """Elements along x and strips across y (even, >= 8) for near-square elements, about
    `elements` in all: a / b = mx / my."""
    mx = max(8, 2 * round(np.sqrt(elements * a_over_b) / 2))
    my = max(8, 2 * round(np.sqrt(elements / a_over_b) / 2))
    return int(mx), int(my)


def _solve_grid(grid, a_over_b, nu, xi_n, eta_n, phi_n, bound, offset=0.0):
    """The discrete problem on the unit ellipse (c = 1, G = 1) with creepages scaled to it and the
    traction bound `bound` = mu p_max / G (inf: no slip). Returns (Fx, Fy, Mz) per G c^2 (Mz per
    G c^3), counts and iterations."""
    x, y, shape, area, dx, D = _grid(grid, a_over_b, nu)
    n = x.size
    w = np.concatenate([xi_n - phi_n * y, eta_n + phi_n * (x + offset * dx)])
    if not np.isfinite(bound):
        p = np.linalg.solve(D, -w)
        return _totals(p, x, y, area) + (n, 0, 1)
    g = bound * shape
    g2 = np.concatenate([g, g])
    c = 1.0 / np.mean(np.diag(D))
    q = np.zeros(2 * n)  # q = -p: the traction on the rail, along the slip where it slides
    previous = None
    rows = np.arange(n)
    for it in range(1, 100):
        s = w - D @ q
        z = q + c * s
        zx, zy = z[:n], z[n:]
        zn = np.hypot(zx, zy)
        slip = zn > g
        both = np.concatenate([slip, slip])
        R = np.where(both, np.concatenate([zn, zn]) * q - g2 * z, s)
        # residuals in traction units: (|z| q - g z) / g where it slides, c s where it sticks
        err = np.max(np.abs(np.where(both, R / g2, c * R)))
        if previous is not None and np.array_equal(slip, previous) and err <= 1e-10 * bound:
            break
        previous = slip
        J = -D.copy()
        k = rows[slip]
        if k.size:
            # rows of the sliding elements: d(|z| q - g z) = (q' z^T / |z| - g I) dz + |z| dq with
            # dz = dq - c D dq and q' = q brought onto the bound (Hueber, Stadler and Wohlmuth's
            # modification, for global convergence)
            f = g[k] / np.maximum(g[k], np.hypot(q[k], q[k + n]))
            qx, qy = q[k] * f, q[k + n] * f
            ux, uy = zx[k] / zn[k], zy[k] / zn[k]
            dzx, dzy = -c * D[k, :], -c * D[k + n, :]
            dzx[np.arange(k.size), k] += 1.0
            dzy[np.arange(k.size), k + n] += 1.0
            J[k, :] = (qx * ux - g[k])[:, None] * dzx + (qx * uy)[:, None] * dzy
            J[k + n, :] = (qy * ux)[:, None] * dzx + (qy * uy - g[k])[:, None] * dzy
            J[k, k] += zn[k]
            J[k + n, k + n] += zn[k]
        q = q - np.linalg.solve(J, R)
    else:
        raise RuntimeError(f"exact rolling contact: not converged in 100 Newton iterations (a/b = {a_over_b:g}, "
                           f"grid {grid}, scaled creepages {xi_n:g}, {eta_n:g}, {phi_n:g})")
    return _totals(-q, x, y, area) + (n, int(slip.sum()), it)


def _totals(p, x, y, area):
    n = x.size
    px, py = p[:n], p[n:]
    return (float((px * area).sum()), float((py * area).sum()), float(((x * py - y * px) * area).sum()))


def solve(a: float, b: float, normal_force: float, xi: float = 0.0, eta: float = 0.0, phi: float = 0.0,
          friction: float = 0.3, shear_modulus: float = 82e9, poisson: float = 0.28, elements: int = 400,
          extrapolate: bool = True, uniform: tuple[int, int, float] | None = None, pressure: str = "hertz",
          spin_offset: float = 0.0) -> ExactForce:
    """Kalker's exact steady-rolling solution on the ellipse a x b [m] (a along the rolling
    direction) under `normal_force` [N] for creepages xi, eta [-] and spin phi [1/m], friction
    `friction`. Forces [N] and moment [N m] of the rail on the wheel.

    The reference: the strip grid of about `elements` near-square elements, with `extrapolate`
    Richardson's extrapolation from the grid with half as many strips and elements per strip.
    `uniform` = (mx, my, extent), to reproduce a CONTACT run: its grid of mx x my rectangles on
    +-extent times the semi-axes, no extrapolation, `pressure` "hertz" (at the element centres) or
    "discrete" (CONTACT's discrete normal problem), the spin term of the rigid slip at
    x + `spin_offset` dx (CONTACT: 1/6)."""
    for name, v in (("a", a), ("b", b), ("normal_force", normal_force), ("shear_modulus", shear_modulus)):
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"exact rolling contact: field '{name}' = {v!r} is invalid: expected > 0")
    if not (0.0 <= poisson <= 0.5):
        raise ValueError(f"exact rolling contact: field 'poisson' = {poisson!r} is invalid: expected 0 <= nu <= 0.5")
    if not (np.isfinite(friction) and friction >= 0):
        raise ValueError(f"exact rolling contact: field 'friction' = {friction!r} is invalid: expected mu >= 0")
    for name, v in (("xi", xi), ("eta", eta), ("phi", phi)):
        if not np.isfinite(v):
            raise ValueError(f"exact rolling contact: field '{name}' = {v!r} is invalid: expected a finite creepage")
    if not elements >= 64:
        raise ValueError(f"exact rolling contact: field 'elements' = {elements!r} is invalid: expected >= 64")
    if uniform is None and (spin_offset != 0.0 or pressure != "hertz"):
        raise ValueError("exact rolling contact: 'spin_offset' and 'pressure' are options of the uniform grid only")
    if friction == 0:
        return ExactForce(0.0, 0.0, 0.0, 0, 0, 0)
    c = np.sqrt(a * b)
    ratio = a / b

    def one(key):  # on the unit ellipse: lengths over c, tractions over G
        x, y, shape, area, _, _ = _grid(key, ratio, poisson)
        # the discrete pressure carries N: bound * sum(shape dA) = mu N / (G c^2)
        bound = (friction * normal_force / (shear_modulus * c * c)) / np.sum(shape * area)
        fx, fy, mz, n, ns, it = _solve_grid(key, ratio, poisson, xi, eta, phi * c, bound, spin_offset)
        return np.array([fx, fy, mz]), n, ns, it

    with _SingleThreadedBlas():
        if uniform is not None:
            mx, my, extent = uniform
            f, n, ns, it = one(("uniform", int(mx), int(my), float(extent), pressure))
        else:
            mx, my = _strips(ratio, elements)
            f, n, ns, it = one(("strips", mx, my))
            if extrapolate:
                f2, _, _, it2 = one(("strips", mx // 2, my // 2))
                f = 2 * f - f2
                it += it2
    gc2 = shear_modulus * c * c
    return ExactForce(float(f[0] * gc2), float(f[1] * gc2), float(f[2] * gc2 * c), n, ns, it)


def linear_coefficients(a_over_b: float, poisson: float, elements: int = 400,
                        extrapolate: bool = True) -> tuple[float, float, float, float]:
    """(C11, C22, C23, C33) of the exact theory without slip (Kalker's linear theory): the
    full-adhesion solution on the strip grid for unit creepages on the ellipse with c = sqrt(a b):
    Fx = -G c^2 C11 xi, Fy = -G c^2 C22 eta - G c^3 C23 phi, Mz = -G c^4 C33 phi (+ the eta term)."""
    mx, my = _strips(a_over_b, elements)

    def one(mx, my):
        key = ("strips", mx, my)
        fx = _solve_grid(key, a_over_b, poisson, 1.0, 0.0, 0.0, np.inf)[0]
        fy = _solve_grid(key, a_over_b, poisson, 0.0, 1.0, 0.0, np.inf)[1]
        _, fy_phi, mz = _solve_grid(key, a_over_b, poisson, 0.0, 0.0, 1.0, np.inf)[:3]
        return np.array([-fx, -fy, -fy_phi, -mz])

    with _SingleThreadedBlas():
        v = one(mx, my)
        if extrapolate:
            v = 2 * v - one(mx // 2, my // 2)
    return tuple(float(t) for t in v)
