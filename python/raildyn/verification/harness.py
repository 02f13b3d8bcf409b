"""The travelling window against a long fixed track: one harness for the verification manual's
window cases (track, contact) and the tests (docs/track.md, "Travelling window").

A case builds the same loads twice, once on a long fixed track and once on a short track whose
window travels with the loads (the start placed at the same position relative to the supports),
runs both with the same integrator and compares channels after the start-up has rung out: the
largest difference as a fraction of the largest fixed-track value. The window's ends must not
disturb the loads: issue 3's criterion is 1 %."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from raildyn.verification import Check

#: issue 3: the window agrees with the long fixed track within 1 % of the peak
WINDOW_TOLERANCE = 1e-2
SOURCE = "a long fixed track (issue 3: within 1 %)"


@dataclass(frozen=True)
class WindowComparison:
    """The two runs: `fixed` on the long track, `moving` in the window `window`; channels are
    compared from `after` [s] on."""

    fixed: object
    moving: object
    window: object
    after: float

    def values(self, channel: str) -> tuple[np.ndarray, np.ndarray]:
        """(fixed, window) samples of `channel` from `after` on."""
        keep = self.fixed.dataset["time"].values >= self.after
        return self.fixed.dataset[channel].values[keep], self.moving.dataset[channel].values[keep]

    def difference(self, channel: str) -> float:
        """max |window - fixed| / max |fixed| of `channel` from `after` on."""
        a, b = self.values(channel)
        return float(np.max(np.abs(a - b)) / np.max(np.abs(a)))

    @property
    def shifts(self) -> float:
        """Window shifts counted by the integrator."""
        return float(self.moving.statistics["track_shifts"])

    def check(self, id: str, area: str, quantity: str, channel: str, tolerance: float = WINDOW_TOLERANCE) -> Check:
        """A manual row: `channel`'s difference against the long track (a consistency check)."""
        return Check(id, area, f"max |window - fixed| / max |fixed|, {quantity}", 0.0, self.difference(channel),
                     tolerance, SOURCE, kind="consistency")


def window_against_long_track(build: Callable[[bool], tuple], channels: Sequence, duration: float, after: float,
                              integrator: dict | None = None, output_rate: float = 2000.0) -> WindowComparison:
    """Runs `build(False)` (the long fixed track) and `build(True)` (the short track in its
    window) for `duration` [s]; `build` returns (model, window or None, initial state or None).
    Zhai's method at 1e-5 s unless `integrator` is given."""
    import raildyn as rd

    settings = {"method": "zhai", "step": 1e-5} if integrator is None else integrator
    runs, window = [], None
    for windowed in (False, True):
        model, w, start = build(windowed)
        window = w if windowed else window
        runs.append(rd.simulate(model, duration, list(channels), integrator=settings, output_rate=output_rate,
                                initial_state=start, window=w))
    return WindowComparison(runs[0], runs[1], window, after)


def expected_shifts(x0: float, distance: float, window) -> float:
    """Shifts of a window whose trigger marker starts at `x0` and travels `distance` [m]: one when
    it reaches the trigger and one per period beyond, floor((x0 + distance - x_trigger) / period) + 1."""
    return float(np.floor((x0 + distance - window.trigger_x) / window.period) + 1)
