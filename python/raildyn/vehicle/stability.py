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


RIGID = ("x", "y", "z", "roll", "pitch", "yaw")
RUNNING_GEAR = ("wheelset", "bogie", "axle_box")
#: the names :func:`mode_name` gives
MODE_NAMES = ("bogie hunting", "bogie lateral", "carbody hunting", "carbody yaw", "carbody lower sway",
              "carbody upper sway", "carbody bounce", "carbody pitch", "bogie bounce", "bogie pitch",
              "wheelset vertical", "longitudinal", "equipment", "track")  # and "carbody <flexible mode>"


def _group(coordinate: str) -> str:
    """running_gear, carbody, carbody_flexible, track or equipment: whose coordinate it is."""
    body, _, dof = coordinate.partition(".")
    if body.startswith(RUNNING_GEAR):
        return "running_gear"
    if body == "carbody":
        return "carbody" if dof in RIGID else "carbody_flexible"
    if "[" in dof or body.startswith("track") or body.endswith("_rail"):
        return "track"
    return "equipment"


def mode_name(model: Model, mode: Mode) -> str:
    """What moves in `mode`, by the kinetic energy (mass-weighted shape) of the car's bodies and
    directions (docs/vehicle.md, "Modes by name"): ``bogie hunting`` (lateral, the frames and
    wheelsets carry most, the wheelsets' lateral and yaw at least a fifth), ``bogie lateral``,
    ``carbody hunting`` (lateral, mostly the carbody, with the running gear's share at least a
    fifth), ``carbody yaw``, ``carbody lower sway`` / ``carbody upper sway`` (its roll centre
    below / above the centre of gravity), ``carbody bounce`` / ``pitch``, ``bogie bounce`` /
    ``pitch``, ``wheelset vertical``, ``longitudinal``, ``equipment``, ``track``, or
    ``carbody <mode>`` for a flexible carbody mode (``carbody diamond_1``)."""
    return _name(_Coordinates.of(model), mode)


@dataclass(frozen=True)
class _Coordinates:
    """What :func:`mode_name` reads of a model, computed once for all its modes: the coordinate
    names, the mass matrix's diagonal, each coordinate's group and dof, and which are the
    wheelsets' lateral and yaw and the bogie frames' coordinates."""

    names: list[str]
    mass: np.ndarray
    group: np.ndarray
    dof: np.ndarray
    wheelset_lateral: np.ndarray
    frames: np.ndarray

    @classmethod
    def of(cls, model: Model) -> _Coordinates:
        names = model.coordinate_names
        return cls(names, np.diag(model.mass_matrix()), np.array([_group(n) for n in names]),
                   np.array([n.partition(".")[2] for n in names]),
                   np.array([n.startswith("wheelset") and n.endswith((".y", ".yaw")) for n in names]),
                   np.array([n.startswith("bogie") for n in names]))


def _name(c: _Coordinates, mode: Mode) -> str:
    names, group, dof = c.names, c.group, c.dof
    energy = np.abs(mode.shape) ** 2 * c.mass
    total = float(energy.sum())
    if not total > 0:
        return "track"
    share = {g: float(energy[group == g].sum()) / total for g in ("running_gear", "carbody", "carbody_flexible",
                                                                  "track", "equipment")}
    largest = max(share, key=share.get)
    if largest == "track":
        return "track"
    if largest == "carbody_flexible":
        flexible = np.flatnonzero(group == "carbody_flexible")
        return "carbody " + names[int(flexible[np.argmax(energy[flexible])])].partition(".")[2]
    if largest == "equipment":
        return "equipment"
    rigid = np.isin(group, ("running_gear", "carbody"))
    lateral = float(energy[rigid & np.isin(dof, ("y", "roll", "yaw"))].sum())
    vertical = float(energy[rigid & np.isin(dof, ("z", "pitch"))].sum())
    longitudinal = float(energy[rigid & (dof == "x")].sum())
    if longitudinal > max(lateral, vertical):
        return "longitudinal"
    if lateral >= vertical:
        if largest == "running_gear":
            return "bogie hunting" if energy[c.wheelset_lateral].sum() >= 0.2 * total else "bogie lateral"
        if share["running_gear"] >= 0.2:
            return "carbody hunting"
        amplitude = {d: (mode.shape[names.index(f"carbody.{d}")], float(energy[names.index(f"carbody.{d}")]))
                     if f"carbody.{d}" in names else (0.0, 0.0) for d in ("y", "roll", "yaw")}
        if amplitude["yaw"][1] >= amplitude["y"][1] + amplitude["roll"][1]:
            return "carbody yaw"
        # the lateral displacement at a height h above the centre of gravity is y + roll h (z
        # down, roll positive right side down): zero at the roll centre h = -y / roll; below the
        # centre of gravity: the lower sway ("lower-centre roll", the lower frequency)
        y, roll = amplitude["y"][0], amplitude["roll"][0]
        above = abs(roll) > 0.0 and float(np.real(-y / roll)) > 0.0
        return "carbody upper sway" if above else "carbody lower sway"
    if largest == "carbody":
        z, pitch = (float(energy[names.index(f"carbody.{d}")]) if f"carbody.{d}" in names else 0.0
                    for d in ("z", "pitch"))
        return "carbody bounce" if z >= pitch else "carbody pitch"
    frames = c.frames
    if energy[frames].sum() < 0.5 * share["running_gear"] * total:
        return "wheelset vertical"
    z = float(energy[frames & (dof == "z")].sum())
    return "bogie bounce" if z >= float(energy[frames & (dof == "pitch")].sum()) else "bogie pitch"


def named_modes(model: Model, state: State, min_frequency: float = 0.2, max_frequency: float = 30.0
                ) -> list[tuple[str, Mode]]:
    """The oscillatory modes between `min_frequency` and `max_frequency` [Hz], each with its
    :func:`mode_name`, by frequency."""
    coordinates = _Coordinates.of(model)
    return [(_name(coordinates, m), m) for m in modes(model, state)
            if m.kind == "oscillatory" and min_frequency <= m.damped_frequency <= max_frequency]


def find_mode(model: Model, state: State, name: str, band: tuple[float, float] = (0.2, 30.0)) -> Mode:
    """The least-damped mode named `name` (:func:`mode_name`) with its damped frequency in `band`
    [Hz], e.g. ``find_mode(model, state, "bogie hunting", (8.0, 10.0))``."""
    found = named_modes(model, state, *band)
    matches = [m for n, m in found if n == name]
    if not matches:
        present = sorted({n for n, _ in found})
        raise ModelError(f"find_mode: field 'name' = {name!r}: no such mode between {band[0]:g} and {band[1]:g} Hz: "
                         f"expected one of {present}")
    return min(matches, key=lambda m: m.damping_ratio)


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
