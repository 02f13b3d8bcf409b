"""Creep forces (docs/contact.md, "Tangential contact"): Kalker's linear theory with the
coefficients of Kalker's table, Shen-Hedrick-Elkins, Polach with spin and FASTSIM, computed in the
C++ core (the same functions the contact element uses). Forces of the rail on the wheel, opposing
the creepages; every law limits the resultant to mu N. Their accuracy against Kalker's exact
theory (raildyn.contact.exact): docs/contact.md, "The laws against the exact theory"."""

from __future__ import annotations

from dataclasses import dataclass

from raildyn import _core
from raildyn.contact.hertz import STEEL_POISSON, STEEL_SHEAR_MODULUS

LAWS = ("linear", "shen_hedrick_elkins", "polach", "fastsim")


@dataclass(frozen=True)
class CreepForce:
    """Longitudinal and lateral force [N] and spin moment [N m] (FASTSIM only) on the wheel."""

    fx: float
    fy: float
    mz: float


def kalker_coefficients(a_over_b: float, poisson: float = STEEL_POISSON) -> tuple[float, float, float]:
    """(C11, C22, C23) of Kalker's linear theory (Kalker 1990 Table E.3), interpolated in a/b and
    nu (a: semi-axis in the rolling direction)."""
    k = _core.kalker_coefficients(float(a_over_b), float(poisson))
    return k.c11, k.c22, k.c23


def creep_force(law: str, a: float, b: float, normal_force: float, xi: float = 0.0, eta: float = 0.0,
                phi: float = 0.0, friction: float = 0.3, shear_modulus: float = STEEL_SHEAR_MODULUS,
                poisson: float = STEEL_POISSON, fastsim_grid: tuple[int, int] = (40, 40),
                polach_reduction: tuple[float, float] = (1.0, 1.0)) -> CreepForce:
    """The creep force by `law` (one of :data:`LAWS`) on the ellipse a x b [m] under `normal_force`
    [N], for creepages xi, eta [-] and spin phi [1/m] (every law uses the spin). FASTSIM's grid is
    (strips, elements per strip); Polach's reduction factors (k_A, k_S) of its creep part."""
    fx, fy, mz = _core.creep_force(law, float(a), float(b), float(normal_force), float(xi), float(eta), float(phi),
                                   float(friction), float(shear_modulus), float(poisson), int(fastsim_grid[0]),
                                   int(fastsim_grid[1]), float(polach_reduction[0]), float(polach_reduction[1]))
    return CreepForce(fx, fy, mz)
