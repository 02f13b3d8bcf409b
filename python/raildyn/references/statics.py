"""Closed forms of statics."""

from __future__ import annotations

import numpy as np


def four_corner_reactions(weight: float, eccentricity: tuple[float, float], half_length: float, half_width: float,
                          positions) -> np.ndarray:
    """Vertical reactions of a rigid body of weight W on four equal springs at the corners
    (+-A, +-B) of a rectangle, its centre of gravity at (e_x, e_y) from the rectangle's centre:
    F_i = W / 4 (1 + e_x x_i / A^2 + e_y y_i / B^2) (force and moment balance; the equal springs
    make the reactions linear in position). `positions`: the corners' (x, y) [m]."""
    p = np.asarray(positions, dtype=float)
    ex, ey = eccentricity
    return weight / 4 * (1 + ex * p[:, 0] / half_length**2 + ey * p[:, 1] / half_width**2)
