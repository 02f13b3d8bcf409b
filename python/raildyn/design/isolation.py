"""Vibration isolation of an equipment from the carbody (seed 002 §4; docs/design.md "Isolation").

A mass on a spring-damper of natural frequency f_n and damping ratio zeta = c / c_0 (c_0 = 2
sqrt(k m)), its base moving harmonically at f (negative isolation: carbody to equipment) or a
harmonic force on the mass (positive isolation: equipment to carbody), transmits

    T(r) = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2)),    r = f / f_n,

the same for both. T < 1 for every zeta only when r > sqrt(2). Seed 002 §4 places the equipment's
frequency by two rules ([11] there):

- condition 1, isolate the carbody's elastic modes: f_elastic / f_n > sqrt(2), so f_n < f_elastic / sqrt(2);
- condition 2, follow its rigid-body modes (the equipment moves with the carbody, T close to 1):
  f_rigid / f_n < 0.4, so f_n > f_rigid / 0.4.

Seed 002 takes f_elastic = 11.625 Hz (the first vertical bending, the mode the vertical
isolation concerns; its diamond mode at 9.701 Hz is not used) and f_rigid = 1.029 Hz (the highest
rigid mode, yaw): 2.57 Hz < f_n < 8.22 Hz. The lowest elastic mode and the highest rigid mode
passed bound the window.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from raildyn.errors import ModelError
from raildyn.references import sdof_base_excitation

ISOLATION_RATIO = float(np.sqrt(2.0))  #: condition 1: f / f_n above this isolates
FOLLOW_RATIO = 0.4  #: condition 2: f / f_n below this follows (seed 002 §4, [11] there)


def transmissibility(ratio, zeta: float) -> np.ndarray:
    """T(r) for frequency ratios r = f / f_n and damping ratio zeta = c / c_0 (>= 0)."""
    if not (np.isfinite(zeta) and zeta >= 0):
        raise ModelError(f"transmissibility: field 'zeta' = {zeta!r} is invalid: expected a damping ratio >= 0")
    r = np.asarray(ratio, dtype=float)
    if np.any(~np.isfinite(r)) or np.any(r < 0):
        raise ModelError("transmissibility: field 'ratio' holds a negative or non-finite value: expected f / f_n >= 0")
    return sdof_base_excitation(r, zeta)[0]


@dataclass(frozen=True)
class IsolationWindow:
    """The admissible equipment frequencies lower < f_n < upper [Hz]: `upper` = the lowest
    elastic frequency / sqrt(2) (condition 1), `lower` = the highest rigid frequency / 0.4
    (condition 2); `elastic` and `rigid` the frequencies that set them."""

    lower: float
    upper: float
    elastic: float
    rigid: float

    @property
    def feasible(self) -> bool:
        return self.lower < self.upper

    def contains(self, frequency: float) -> bool:
        return bool(self.lower < frequency < self.upper)


def _frequencies(values, field: str) -> np.ndarray:
    f = np.atleast_1d(np.asarray(values, dtype=float))
    if f.size == 0 or f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise ModelError(f"isolation window: field '{field}' = {np.asarray(values).tolist()} is invalid: expected "
                         "one or more frequencies > 0 Hz")
    return f


def isolation_window(elastic: float | Sequence[float], rigid: float | Sequence[float]) -> IsolationWindow:
    """Seed 002 §4: the window from the carbody's `elastic` mode frequencies (those the
    isolation concerns) and its `rigid` mode frequencies [Hz]."""
    e = float(_frequencies(elastic, "elastic").min())
    r = float(_frequencies(rigid, "rigid").max())
    return IsolationWindow(lower=r / FOLLOW_RATIO, upper=e / ISOLATION_RATIO, elastic=e, rigid=r)


def isolates(frequency: float, excitation: float) -> bool:
    """Positive isolation of an equipment excitation at `excitation` [Hz] (seed 002: a 25 Hz
    fan): excitation / f_n > sqrt(2)."""
    return bool(excitation / frequency > ISOLATION_RATIO)
