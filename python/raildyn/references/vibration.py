"""Closed forms of small vibrating systems: the damped single degree of freedom (free vibration
and base excitation), chains of masses and springs, and the two-degree-of-freedom absorber of
seed 002 with Den Hartog's fixed points. Each function names its source; none reads a raildyn
model."""

from __future__ import annotations

import numpy as np
import scipy.linalg


def sdof_free_response(t, x0: float, omega: float, zeta: float) -> np.ndarray:
    """Free vibration of a viscously damped single degree of freedom released at rest from x0
    (underdamped, zeta < 1): x = e^(-zeta w t) (x0 cos wd t + zeta w x0 / wd sin wd t),
    wd = w sqrt(1 - zeta^2) (e.g. Rao, Mechanical Vibrations, sec. 2.6)."""
    t = np.asarray(t, dtype=float)
    wd = omega * np.sqrt(1 - zeta**2)
    return np.exp(-zeta * omega * t) * (x0 * np.cos(wd * t) + zeta * omega * x0 / wd * np.sin(wd * t))


def sdof_base_excitation(ratio, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """Steady response of a single degree of freedom to a harmonic base motion, at frequency
    ratios r = f / f_n: the amplitude ratio (the displacement transmissibility)
    |Z / Y| = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2)) and the phase lag behind the
    base atan2(2 zeta r^3, 1 - r^2 + (2 zeta r)^2) [rad] (Rao, Mechanical Vibrations, sec. 3.6)."""
    r = np.asarray(ratio, dtype=float)
    two = (2 * zeta * r) ** 2
    with np.errstate(divide="ignore"):
        amplitude = np.sqrt((1 + two) / ((1 - r**2) ** 2 + two))
    return amplitude, np.arctan2(2 * zeta * r**3, 1 - r**2 + two)


def fixed_free_chain_frequencies(n: int, mass: float, stiffness: float) -> np.ndarray:
    """Natural frequencies [Hz] of a fixed-free chain of `n` equal masses on equal springs
    (ground - k - m - k - m ... - m): omega_j = 2 sqrt(k / m) sin((2 j - 1) pi / (2 (2 n + 1))),
    j = 1..n (the discrete string; e.g. Meirovitch, Elements of Vibration Analysis, sec. 6.3)."""
    j = np.arange(1, n + 1)
    return 2.0 * np.sqrt(stiffness / mass) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))) / (2.0 * np.pi)


def chain_frequencies(masses, springs) -> np.ndarray:
    """Natural frequencies [Hz] of a chain: mass i joined to mass i + 1 by spring i, the last
    spring to the ground (a track support's layers; a 2-DOF absorber on its main mass). The
    eigenvalues of the 2-, 3- or n-mass stiffness and mass matrices written out by hand."""
    n = len(masses)
    k = np.zeros((n, n))
    for i, s in enumerate(springs):
        k[i, i] += s
        if i + 1 < n:
            k[i + 1, i + 1] += s
            k[i, i + 1] -= s
            k[i + 1, i] -= s
    return np.sqrt(scipy.linalg.eigh(k, np.diag(np.asarray(masses, dtype=float)), eigvals_only=True)) / (2 * np.pi)


def absorber_response(lam, mu: float, gamma: float, xi: float) -> np.ndarray:
    """Seed 002 eq. (5): the main mass's acceleration amplitude A1 / (delta_st omega_a^2),
    delta_st = F0 / k1, against lambda = omega / omega_a, for the mass ratio mu = m2 / m1, the
    tuning gamma = f_d / f_a and the absorber's damping ratio xi = c2 / (2 sqrt(m2 k2)).

    Eq. (5) is Den Hartog's form, whose damping ratio is c2 / (2 m2 omega_a). The seed defines
    xi = c2 / (2 sqrt(m2 k2)) = c2 / (2 m2 gamma omega_a), so its 2 xi lambda terms stand for
    2 xi gamma lambda; that substitution is made here (derived from eq. (1)-(2); the fixed
    points do not depend on it)."""
    lam = np.asarray(lam, dtype=float)
    g = gamma
    z = xi * gamma
    num = lam**4 * ((g**2 - lam**2) ** 2 + (2 * z * lam) ** 2)
    den = ((1 - lam**2) * (g**2 - lam**2) - mu * g**2 * lam**2) ** 2 + (1 - (1 + mu) * lam**2) ** 2 * (2 * z * lam) ** 2
    return np.sqrt(num / den)


def absorber_fixed_points(mu: float, gamma: float) -> tuple[float, float]:
    """Frequency ratios lambda_P < lambda_Q of the two points every damping ratio's response passes
    through (Den Hartog, Mechanical Vibrations): roots of lambda^4 - 2 lambda^2 (1 + gamma^2 +
    mu gamma^2) / (2 + mu) + 2 gamma^2 / (2 + mu) = 0."""
    b = 2 * (1 + gamma**2 + mu * gamma**2) / (2 + mu)
    c = 2 * gamma**2 / (2 + mu)
    disc = np.sqrt(b * b - 4 * c)
    return float(np.sqrt((b - disc) / 2)), float(np.sqrt((b + disc) / 2))


def fixed_point_height(mu: float, lam: float) -> float:
    """Acceleration response at a fixed point, from the xi -> infinity limit of eq. (5) (the two
    masses move together): lambda^2 / |1 - (1 + mu) lambda^2|."""
    return lam**2 / abs(1 - (1 + mu) * lam**2)
