"""Running stability: the hunting mode's damping against speed from the linearised vehicle, the
linear critical speed where it reaches zero, and the nonlinear critical speed by stepping the
speed down from a hunting limit cycle (docs/vehicle.md)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from raildyn.analysis import Mode, modes
from raildyn.errors import ModelError
from raildyn.model import Model, State

#: build(speed) -> (model, static state): the vehicle on its track at `speed` [m/s]
Build = Callable[[float], tuple[Model, State]]


@dataclass(frozen=True)
class HuntingMode:
    """The least-damped mode in which the wheelsets move laterally and in yaw."""

    speed: float            #: [m/s]
    frequency: float        #: damped frequency [Hz]
    damping_ratio: float
    wheelset_share: float   #: the wheelsets' lateral and yaw share of the mode's kinetic energy
    mode: Mode


def hunting_mode(model: Model, state: State, speed: float, max_frequency: float = 15.0,
                 min_wheelset_share: float = 0.2) -> HuntingMode:
    """Among the oscillatory modes below `max_frequency` [Hz] whose wheelset lateral and yaw
    coordinates carry at least `min_wheelset_share` of the kinetic energy (mass-weighted shape),
    the least damped."""
    names = model.coordinate_names
    mass = np.diag(model.mass_matrix())
    lateral = np.array([n.split(".")[0].startswith("wheelset") and n.endswith((".y", ".yaw")) for n in names])
    best: HuntingMode | None = None
    for m in modes(model, state):
        if m.kind != "oscillatory" or m.damped_frequency > max_frequency:
            continue
        energy = np.abs(m.shape) ** 2 * mass
        share = float(energy[lateral].sum() / energy.sum())
        if share >= min_wheelset_share and (best is None or m.damping_ratio < best.damping_ratio):
            best = HuntingMode(speed, m.damped_frequency, m.damping_ratio, share, m)
    if best is None:
        raise ModelError(f"hunting mode at {speed} m/s: no oscillatory mode below {max_frequency} Hz with a "
                         f"wheelset lateral share of at least {min_wheelset_share}: expected a vehicle on its "
                         "wheel-rail contacts")
    return best


#: what a lateral mode moves: the lateral, roll and yaw coordinates of every rigid body
LATERAL_COORDINATES = (".y", ".roll", ".yaw")


def lateral_modes(model: Model, state: State, max_frequency: float = 15.0, min_frequency: float = 0.2,
                  min_share: float = 0.5) -> list[Mode]:
    """The oscillatory modes between `min_frequency` and `max_frequency` [Hz] whose lateral, roll
    and yaw coordinates carry at least `min_share` of the kinetic energy (mass-weighted shape),
    least damped first: the running-stability modes (hunting, carbody hunting, sway), without the
    vertical, pitch and longitudinal ones and the zero-frequency pairs of free coordinates."""
    names = model.coordinate_names
    mass = np.diag(model.mass_matrix())
    lateral = np.array([n.endswith(LATERAL_COORDINATES) for n in names])
    out = []
    for m in modes(model, state):
        if m.kind != "oscillatory" or not min_frequency <= m.damped_frequency <= max_frequency:
            continue
        energy = np.abs(m.shape) ** 2 * mass
        if energy[lateral].sum() >= min_share * energy.sum():
            out.append(m)
    return sorted(out, key=lambda m: m.damping_ratio)


def hunting_damping(build: Build, speeds: Sequence[float], **options) -> list[HuntingMode]:
    """The hunting mode at each speed (root locus against speed)."""
    out = []
    for v in speeds:
        model, state = build(float(v))
        out.append(hunting_mode(model, state, float(v), **options))
    return out


def linear_critical_speed(build: Build, low: float, high: float, tolerance: float = 0.05,
                          **options) -> HuntingMode:
    """The speed in [low, high] [m/s] where the hunting mode's damping ratio crosses zero, by
    bisection to `tolerance` [m/s] (damped at `low`, undamped at `high`)."""
    lo, hi = hunting_mode(*build(low), low, **options), hunting_mode(*build(high), high, **options)
    if not (lo.damping_ratio > 0 > hi.damping_ratio):
        raise ModelError(f"linear critical speed: the hunting damping ratio is {lo.damping_ratio:+.4f} at {low} m/s "
                         f"and {hi.damping_ratio:+.4f} at {high} m/s: expected positive at 'low' and negative at "
                         "'high'")
    while hi.speed - lo.speed > tolerance:
        # secant on the damping ratio, kept inside the bracket, then bisection as a safeguard
        v = lo.speed + lo.damping_ratio * (hi.speed - lo.speed) / (lo.damping_ratio - hi.damping_ratio)
        v = min(max(v, lo.speed + 0.1 * (hi.speed - lo.speed)), hi.speed - 0.1 * (hi.speed - lo.speed))
        mid = hunting_mode(*build(v), v, **options)
        if mid.damping_ratio > 0:
            lo = mid
        else:
            hi = mid
    v = lo.speed + lo.damping_ratio * (hi.speed - lo.speed) / (lo.damping_ratio - hi.damping_ratio)
    return hunting_mode(*build(v), v, **options)
