"""Hertz's normal contact in the limits that have a closed form (Johnson 1985, ch. 4), written
apart from raildyn's elliptic-integral solver (raildyn.contact.hertz): a sphere of radius R on a
plane pressed by N, with the contact modulus E* (1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2):

    a = (3 N R / (4 E*))^(1/3),    delta = a^2 / R,    p0 = 3 N / (2 pi a^2).
"""

from __future__ import annotations

import numpy as np


def hertz_sphere_on_plane(force: float, radius: float, modulus: float) -> tuple[float, float, float]:
    """(contact radius a [m], approach delta [m], peak pressure p0 [Pa]) of a sphere of `radius`
    [m] on a plane under `force` [N], contact modulus `modulus` E* [Pa]."""
    a = (3.0 * force * radius / (4.0 * modulus)) ** (1.0 / 3.0)
    return a, a * a / radius, 3.0 * force / (2.0 * np.pi * a * a)
