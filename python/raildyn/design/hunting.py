"""Kinematic hunting frequencies and the speed at which they meet a carbody mode (seed 003 §2.2,
eq. 1; docs/design.md "Hunting").

Klingel (1883): a free wheelset of conicity lambda (equivalent conicity, raildyn.contact
.equivalent_conicity), rolling radius r_0 and half distance d of its contact points, rolling
without slip at speed V, oscillates laterally with the wavelength L_w = 2 pi sqrt(r_0 d / lambda),
at f = V / L_w. A rigid bogie of half wheelbase a (both wheelsets held parallel, the creep
coefficients C_22 = C_11, creep-dominated, no inertia) has the longer wavelength
L_b = L_w sqrt(1 + a^2 / d^2), i.e. (seed 003 eq. 1)

    f_b = (V / 2 pi) sqrt(lambda / (r_0 d) * d^2 / (d^2 + a^2)).

`creep_ratio` = C_22 / C_11 generalises the a^2 / d^2 term to (C_22 / C_11) a^2 / d^2. The verified
extensions (docs/contact.md, "Klingel check" and "Rigid bogie": the roll rate's share of the
lateral creepage, r_0 lambda / d, and the load transfer) lengthen the wavelength by a few per cent
at lambda = 0.05 to 0.1; the free wheelset's roll-rate form is available here
(`roll_rate=True`: L_w = 2 pi sqrt(r_0 (d + r_0 lambda) / lambda)); the bogie's, which needs the
contact angle, is raildyn.references.klingel_bogie_wavelength.
"""

from __future__ import annotations

import numpy as np

from raildyn.errors import ModelError
from raildyn.references import klingel_bogie_wavelength, klingel_wheelset_wavelength


def _positive(value, field: str, unit: str, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    if not (np.isfinite(v) and (v >= 0 if allow_zero else v > 0)):
        raise ModelError(f"Klingel: field '{field}' = {value!r} is invalid: expected a finite value "
                         f"{'>= 0' if allow_zero else '> 0'} {unit}")
    return v


def wheelset_wavelength(conicity: float, radius: float, half_contact_distance: float, roll_rate: bool = False) -> float:
    """Klingel's wavelength of a free wheelset [m]: 2 pi sqrt(r_0 d / lambda) (with `roll_rate`,
    2 pi sqrt(r_0 (d + r_0 lambda) / lambda), docs/contact.md)."""
    return klingel_wheelset_wavelength(_positive(conicity, "conicity", "(equivalent conicity)"),
                                       _positive(radius, "radius", "m"),
                                       _positive(half_contact_distance, "half_contact_distance", "m"), roll_rate)


def bogie_wavelength(conicity: float, radius: float, half_contact_distance: float, half_wheelbase: float,
                     creep_ratio: float = 1.0) -> float:
    """Klingel's wavelength of a rigid bogie [m]: 2 pi sqrt(r_0 d / lambda (1 + (C_22 / C_11) a^2 / d^2))."""
    return klingel_bogie_wavelength(_positive(conicity, "conicity", "(equivalent conicity)"),
                                    _positive(radius, "radius", "m"),
                                    _positive(half_contact_distance, "half_contact_distance", "m"),
                                    _positive(half_wheelbase, "half_wheelbase", "m", allow_zero=True),
                                    _positive(creep_ratio, "creep_ratio", "(C22 / C11)"))


def wheelset_frequency(speed: float, conicity: float, radius: float, half_contact_distance: float,
                       roll_rate: bool = False) -> float:
    """f = V / L_w [Hz] at `speed` [m/s]."""
    return _positive(speed, "speed", "m/s", allow_zero=True) / wheelset_wavelength(conicity, radius,
                                                                                    half_contact_distance, roll_rate)


def bogie_frequency(speed: float, conicity: float, radius: float, half_contact_distance: float,
                    half_wheelbase: float, creep_ratio: float = 1.0) -> float:
    """Seed 003 eq. 1: f_b = V / L_b [Hz] at `speed` [m/s]."""
    return _positive(speed, "speed", "m/s", allow_zero=True) / bogie_wavelength(
        conicity, radius, half_contact_distance, half_wheelbase, creep_ratio)


def resonance_speed(mode_frequency: float, wavelength: float) -> float:
    """The speed [m/s] at which a kinematic oscillation of `wavelength` [m] meets a carbody mode
    at `mode_frequency` [Hz]: V = f L."""
    return _positive(mode_frequency, "mode_frequency", "Hz") * _positive(wavelength, "wavelength", "m")
