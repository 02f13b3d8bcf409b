"""Closed forms of beams, rods and plates: the beam on an elastic (Winkler) foundation under a
static point load (Euler-Bernoulli and Timoshenko), its point receptance and cut-on frequency,
the pinned-pinned frequency of a Timoshenko beam, the free-free Euler-Bernoulli beam, the
uniform rod in torsion or extension, and the simply supported Kirchhoff plate (Navier).

A `section` argument is any object with the attributes the formula names (a
:class:`raildyn.track.RailSection` or a :class:`raildyn.modal.BeamSection`); nothing here reads a
raildyn model."""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from raildyn.errors import ModelError


def beam_on_elastic_foundation(section, foundation_modulus: float, load: float, x):
    """Hetenyi (1946): an Euler-Bernoulli beam (`section.bending_stiffness` E I) on a continuous
    Winkler foundation of modulus k [N/m^2] under a point load P at x = 0, beta = (k / (4 E I))^(1/4):
    deflection w = P beta / (2 k) e^(-beta|x|) (cos beta|x| + sin beta|x|) and bending moment
    M = P / (4 beta) e^(-beta|x|) (cos beta|x| - sin beta|x|)."""
    beta = (foundation_modulus / (4 * section.bending_stiffness)) ** 0.25
    ax = beta * np.abs(np.asarray(x, dtype=float))
    w = load * beta / (2 * foundation_modulus) * np.exp(-ax) * (np.cos(ax) + np.sin(ax))
    m = load / (4 * beta) * np.exp(-ax) * (np.cos(ax) - np.sin(ax))
    return w, m


def timoshenko_foundation_deflection(section, foundation_modulus: float, load: float) -> float:
    """Deflection under a point load P of a Timoshenko beam (E I, shear stiffness kappa G A) on a
    continuous Winkler foundation, from the exact Fourier integral of
    EI w'''' - (EI k / kGA) w'' + k w = P delta - (EI / kGA) P delta'':
    w(0) = (P / pi) int_0^inf (1 + EI s^2 / kGA) / (EI s^4 + EI k s^2 / kGA + k) ds (by quadrature)."""
    from scipy.integrate import quad

    ei, ks, k = section.bending_stiffness, section.shear_stiffness, foundation_modulus
    value, _ = quad(lambda s: (1 + ei * s * s / ks) / (ei * s**4 + ei * k * s * s / ks + k), 0.0, np.inf, limit=200)
    return load / np.pi * value


def winkler_cut_on_frequency(foundation_modulus: float, mass_per_length: float) -> float:
    """The cut-on frequency of a beam on a Winkler foundation [Hz], sqrt(k / (rho A)) / (2 pi): the
    whole beam bouncing on the foundation (wavenumber 0; e.g. Thompson, Railway Noise and
    Vibration, 2009, sec. 3.2)."""
    return float(np.sqrt(foundation_modulus / mass_per_length) / (2 * np.pi))


def foundation_receptance(bending_stiffness: float, foundation_modulus: float, mass_per_length: float,
                          frequency, rotary_inertia: float = 0.0) -> np.ndarray:
    """Point receptance [m/N] of an undamped beam on a continuous Winkler foundation below its
    cut-on frequency: Euler-Bernoulli bending E I, mass rho A and (Rayleigh's correction) the
    rotary inertia rho I per length. The Fourier transform of
    E I w'''' + rho I w^2 w'' + (k - rho A w^2) w = P delta gives
    w(0) / P = (1 / pi) int_0^inf ds / (E I s^4 - rho I w^2 s^2 + kappa), kappa = k - rho A w^2 > 0,
    = 1 / (2 sqrt(kappa) sqrt(2 sqrt(E I kappa) - rho I w^2)); at w = 0 Hetenyi's beta / (2 k)."""
    w = 2 * np.pi * np.asarray(frequency, dtype=float)
    kappa = foundation_modulus - mass_per_length * w**2
    if np.any(kappa <= 0):
        raise ModelError("foundation_receptance: field 'frequency' reaches the cut-on frequency "
                         f"{winkler_cut_on_frequency(foundation_modulus, mass_per_length):.6g} Hz: expected frequencies "
                         "below it (the closed form holds below the cut-on)")
    return 1.0 / (2 * np.sqrt(kappa) * np.sqrt(2 * np.sqrt(bending_stiffness * kappa) - rotary_inertia * w**2))


def pinned_pinned_frequency(section, span: float, second_moment: float | None = None) -> float:
    """Lower root of the Timoshenko dispersion relation at wavenumber k = pi / span [Hz],
    det [[kGA k^2 - w^2 rho A, -kGA k], [-kGA k, E I k^2 + kGA - w^2 rho I]] = 0, bending with
    `second_moment` (default `section.second_moment_y`, vertical; I_z for lateral bending)."""
    k = np.pi / span
    i = section.second_moment_y if second_moment is None else float(second_moment)
    ra, ri = section.mass_per_length, section.density * i
    ks, ei = section.shear_stiffness, section.youngs_modulus * i
    roots = np.roots([ra * ri, -(ra * (ei * k * k + ks) + ri * ks * k * k), ks * k * k * (ei * k * k + ks) - (ks * k) ** 2])
    return float(np.sqrt(np.min(roots.real)) / (2 * np.pi))


def free_free_beta_l(n: int) -> float:
    """beta_n L of the n-th free-free bending mode of a uniform Euler-Bernoulli beam (n >= 1): root
    of cos x cosh x = 1 (written cos x - 1 / cosh x = 0 to stay well scaled), near (n + 1/2) pi
    (Blevins, Formulas for Natural Frequency and Mode Shape, 1979, Table 8-1: 4.7300, 7.8532,
    10.9956)."""
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ModelError(f"free_free_beta_l: field 'n' = {n!r} is invalid: expected an integer >= 1")
    guess = (n + 0.5) * np.pi
    return float(brentq(lambda x: np.cos(x) - 1.0 / np.cosh(x), guess - 0.3, guess + 0.3, xtol=1e-14))


def free_free_bending_frequency(length: float, bending_stiffness: float, mass_per_length: float,
                                order: int = 1) -> float:
    """The `order`-th bending frequency of a free-free uniform Euler-Bernoulli beam [Hz],
    (beta_n L)^2 / (2 pi L^2) sqrt(E I / (rho A)) (Blevins 1979, Table 8-1)."""
    return float(free_free_beta_l(order) ** 2 / (2 * np.pi * length**2) * np.sqrt(bending_stiffness / mass_per_length))


def rod_frequency(length: float, stiffness: float, inertia: float, order: int = 1) -> float:
    """The `order`-th frequency of a free-free (or fixed-fixed) uniform rod [Hz],
    n / (2 L) sqrt(stiffness / inertia): torsion with G J and rho I_p, extension with E A and
    rho A (Blevins 1979, Table 8-19)."""
    return float(order / (2.0 * length) * np.sqrt(stiffness / inertia))


def free_free_beam_frequencies(length: float, section, count: int = 4) -> dict[str, np.ndarray]:
    """Free-free frequencies [Hz] of a uniform shear-rigid beam (a :class:`raildyn.modal.BeamSection`)
    per family (Blevins 1979): the first `count` of vertical and lateral bending, torsion and axial
    motion."""
    orders = range(1, count + 1)

    def bending(ei):
        return np.array([free_free_bending_frequency(length, ei, section.mass, n) for n in orders])

    def rod(stiffness, inertia):
        return np.array([rod_frequency(length, stiffness, inertia, n) for n in orders])

    return {"vertical_bending": bending(section.vertical_bending_stiffness),
            "lateral_bending": bending(section.lateral_bending_stiffness),
            "torsion": rod(section.torsional_stiffness, section.roll_inertia),
            "longitudinal": rod(section.axial_stiffness, section.mass)}


def navier_plate_frequency(length: float, width: float, rigidity: float, mass_per_area: float, m: int,
                           n: int) -> float:
    """Frequency [Hz] of mode (m, n) of a simply supported rectangular Kirchhoff plate (Navier):
    f_mn = (pi / 2) ((m / L)^2 + (n / W)^2) sqrt(D / (rho h)) (Leissa, Vibration of Plates, 1969)."""
    return float(np.pi / 2 * ((m / length) ** 2 + (n / width) ** 2) * np.sqrt(rigidity / mass_per_area))
