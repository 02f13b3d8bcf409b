"""Klingel's kinematic oscillation of a free wheelset and of a rigid bogie (Klingel 1883), with
the extensions raildyn verifies in the time domain (docs/contact.md, "Klingel check" and "Rigid
bogie").

A wheelset of conicity lambda, rolling radius r and half distance e of its contact points rolls
without slip with the lateral wavelength L_w = 2 pi sqrt(r e / lambda). A rigid bogie of half
wheelbase a (both wheelsets held parallel, no inertia, creep-dominated) has
L_b = 2 pi sqrt((r e / lambda)(1 + (C22 / C11) a^2 / e^2)); seed 003 eq. 1 takes C22 = C11.
Extensions: the roll rate's share of the lateral creepage, k1 = r lambda / e (the wheelset's roll
follows -lambda y / e), and the load transfer of the lateral creep forces' roll moment, whose
normal forces add k2 = r sin(delta) / e to the lateral creep force (delta the contact angle):

    L_w = 2 pi sqrt(r e (1 + k1) / lambda),
    L_b = 2 pi sqrt(r (1 + k1) (e^2 + (C22 / C11) a^2 (1 + k1)(1 + k2)) / (e lambda)).
"""

from __future__ import annotations

import numpy as np


def klingel_wheelset_wavelength(conicity: float, radius: float, half_contact_distance: float,
                                roll_rate: bool = False) -> float:
    """Klingel's wavelength of a free wheelset [m]; with `roll_rate` extended by k1 = r lambda / e."""
    e, r = half_contact_distance, radius
    k1 = r * conicity / e if roll_rate else 0.0
    return float(2 * np.pi * np.sqrt(r * e * (1 + k1) / conicity))


def klingel_bogie_wavelength(conicity: float, radius: float, half_contact_distance: float, half_wheelbase: float,
                             creep_ratio: float = 1.0, roll_rate: bool = False, load_transfer: float = 0.0) -> float:
    """Klingel's wavelength of a rigid bogie [m]; `creep_ratio` = C22 / C11, with `roll_rate` the
    k1 = r lambda / e extension, `load_transfer` = k2 = r sin(delta) / e."""
    e, r, a = half_contact_distance, radius, half_wheelbase
    k1 = r * conicity / e if roll_rate else 0.0
    return float(2 * np.pi * np.sqrt(r * (1 + k1) * (e**2 + creep_ratio * a**2 * (1 + k1) * (1 + load_transfer))
                                     / (e * conicity)))
