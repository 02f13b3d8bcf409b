"""Loads on a vehicle (docs/vehicle.md): steady wind forces and moments on the carbody from a table
against vehicle speed (as seed 004 Fig. 6), gusts as a wind-speed history through quasi-steady
aerodynamic coefficients, harmonic excitation of an equipment (seed 002: 25 Hz, 3200 N in three
directions) and a rotating unbalance.

Wind wrenches act at the carbody's centre of gravity, in the track axes (x forward, y right,
z down; moments about x, y, z): a crosswind from the left pushes the car to +y.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from raildyn.errors import ModelError
from raildyn.model import ModelBuilder
from raildyn.vehicle.assemble import Vehicle

AIR_DENSITY = 1.225  #: [kg/m^3], ISA sea level
MAX_TABLE_ROWS = 100_000


def _table(x, rows, x_name: str, where: str, width: int = 6) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(x, dtype=float).ravel()
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    if not 1 <= x.size <= MAX_TABLE_ROWS or rows.shape != (x.size, width):
        raise ModelError(f"{where}: {x.size} values of '{x_name}' and a table of shape {rows.shape}: expected 1 to "
                         f"{MAX_TABLE_ROWS} rows of {width} values, one per {x_name}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(rows))):
        raise ModelError(f"{where}: the table holds a non-finite value: expected finite numbers")
    if np.any(np.diff(x) <= 0):
        k = int(np.flatnonzero(np.diff(x) <= 0)[0]) + 1
        raise ModelError(f"{where}: field '{x_name}[{k}]' = {x[k]:g} is invalid: expected > {x[k - 1]:g} "
                         "(strictly increasing)")
    return x, rows


@dataclass(frozen=True)
class WindTable:
    """Steady wind wrenches on the carbody [N, N m] (rows fx, fy, fz, mx, my, mz) against the
    vehicle's speed [m/s] at one crosswind speed, as an aerodynamic computation gives them
    (seed 004 Fig. 6 at a 15 m/s crosswind); interpolated linearly, held beyond the ends."""

    speeds: Sequence[float]
    wrenches: Sequence[Sequence[float]]

    def __post_init__(self):
        _table(self.speeds, self.wrenches, "speeds", "wind table")

    def at(self, speed: float) -> np.ndarray:
        v, w = _table(self.speeds, self.wrenches, "speeds", "wind table")
        return np.array([np.interp(speed, v, w[:, i]) for i in range(6)])


@dataclass(frozen=True)
class AerodynamicCoefficients:
    """Quasi-steady coefficients of the carbody against the apparent wind's yaw angle beta
    [rad] (rows C_Fx, C_Fy, C_Fz, C_Mx, C_My, C_Mz), for the reference area [m^2] and length [m]
    (EN 14067-6's convention: F = 1/2 rho U^2 A C_F, M = 1/2 rho U^2 A d C_M with the apparent
    wind U^2 = (V + w_x)^2 + w_y^2 and beta = atan(w_y / (V + w_x)))."""

    yaw_angles: Sequence[float]
    coefficients: Sequence[Sequence[float]]
    area: float = 10.0
    length: float = 3.0

    def __post_init__(self):
        _table(self.yaw_angles, self.coefficients, "yaw_angles", "aerodynamic coefficients")
        if not (self.area > 0 and self.length > 0):
            raise ModelError(f"aerodynamic coefficients: fields 'area' = {self.area!r}, 'length' = {self.length!r}: "
                             "expected values > 0")

    def wrench(self, speed: float, crosswind: np.ndarray, headwind: np.ndarray | float = 0.0) -> np.ndarray:
        """Wrenches (n x 6) [N, N m] for a crosswind history w_y [m/s] (from the left: +y) and a
        headwind w_x [m/s] at vehicle speed `speed`."""
        wy = np.atleast_1d(np.asarray(crosswind, dtype=float))
        u = speed + np.broadcast_to(np.asarray(headwind, dtype=float), wy.shape)
        beta, q = np.arctan2(wy, u), 0.5 * AIR_DENSITY * (u * u + wy * wy)
        b, c = _table(self.yaw_angles, self.coefficients, "yaw_angles", "aerodynamic coefficients")
        coeff = np.stack([np.interp(beta, b, c[:, i]) for i in range(6)], axis=1)
        scale = np.array([1.0, 1.0, 1.0, self.length, self.length, self.length]) * self.area
        return q[:, None] * coeff * scale


def one_minus_cosine_gust(times: np.ndarray, mean: float, peak: float, start: float, duration: float) -> np.ndarray:
    """A crosswind speed history [m/s]: `mean` with a (1 - cos) gust rising to `peak` and back
    over `duration` [s] from `start` [s] (a discrete gust shape of gust-response analysis)."""
    if not (duration > 0 and np.isfinite(start)):
        raise ModelError(f"gust: fields 'duration' = {duration!r}, 'start' = {start!r}: expected duration > 0 s")
    t = np.asarray(times, dtype=float)
    phase = np.clip((t - start) / duration, 0.0, 1.0)
    return mean + (peak - mean) * 0.5 * (1.0 - np.cos(2 * np.pi * phase))


def add_steady_wind(builder: ModelBuilder, vehicle: Vehicle, wrench: Sequence[float], name: str = "wind") -> str:
    """A constant wind wrench (fx, fy, fz, mx, my, mz) [N, N m] at the carbody's centre of
    gravity, e.g. ``WindTable.at(speed)``."""
    w = np.asarray(wrench, dtype=float)
    if w.shape != (6,) or not np.all(np.isfinite(w)):
        raise ModelError(f"wind '{name}': field 'wrench' = {w.tolist()}: expected 6 finite values [N, N m]")
    marker = builder.add_marker(f"{name}_point", vehicle.carbody)
    return builder.add_constant_force(name, marker, w)


def add_wind_history(builder: ModelBuilder, vehicle: Vehicle, times: Sequence[float], wrenches,
                     name: str = "wind") -> str:
    """A wind wrench history (n x 6) at the carbody's centre of gravity, e.g. a gust from
    ``AerodynamicCoefficients.wrench(speed, one_minus_cosine_gust(...))``."""
    marker = builder.add_marker(f"{name}_point", vehicle.carbody)
    return builder.add_time_history_force(name, marker, times, wrenches)


def add_equipment_excitation(builder: ModelBuilder, equipment: str, amplitude: Sequence[float], frequency: float,
                             phase: Sequence[float] = (0.0, 0.0, 0.0), name: str | None = None) -> str:
    """A harmonic force (three directions, amplitudes [N], phases [rad]) at the centre of gravity
    of `equipment` (seed 002: 3200 N at 25 Hz from the converter's cooling fan)."""
    name = name or f"{equipment}_excitation"
    marker = builder.add_marker(f"{name}_point", equipment)
    return builder.add_harmonic_force(name, marker, amplitude=amplitude, frequency=frequency, phase=phase)


def add_rotating_unbalance(builder: ModelBuilder, equipment: str, unbalance: float, speed_rpm: float,
                           axis: str = "x", name: str | None = None) -> str:
    """The rotating force of an unbalance `unbalance` = m e [kg m] turning at `speed_rpm` about
    `axis` of `equipment` (a fan or motor): magnitude m e w^2 rotating in the plane normal to the
    axis (right-hand sense about it), at the equipment's centre of gravity."""
    if axis not in ("x", "y", "z"):
        raise ModelError(f"rotating unbalance: field 'axis' = {axis!r} is invalid: expected 'x', 'y' or 'z'")
    if not (unbalance >= 0 and speed_rpm > 0):
        raise ModelError(f"rotating unbalance: fields 'unbalance' = {unbalance!r} kg m, 'speed_rpm' = {speed_rpm!r}: "
                         "expected unbalance >= 0 and speed > 0")
    w = 2 * np.pi * speed_rpm / 60.0
    force = unbalance * w * w
    i = "xyz".index(axis)
    a, b = (i + 1) % 3, (i + 2) % 3  # F_a = F cos(wt), F_b = F sin(wt): turning from a toward b
    amplitude, phase = np.zeros(3), np.zeros(3)
    amplitude[a], amplitude[b] = force, force
    phase[a] = np.pi / 2
    name = name or f"{equipment}_unbalance"
    marker = builder.add_marker(f"{name}_point", equipment)
    return builder.add_harmonic_force(name, marker, amplitude=amplitude, frequency=w / (2 * np.pi), phase=phase)


def add_speed_profile(builder: ModelBuilder, vehicle: Vehicle, distance: Sequence[float], speed: Sequence[float],
                      duration: float, step: float = 0.005) -> None:
    """The car follows the speed profile (``speed`` [m/s] at each ``distance`` [m]): the travel
    of the model (:meth:`raildyn.ModelBuilder.set_travel`: moving markers and contacts follow
    s(t) and V(t), the car's bodies feel the frame's inertia) and, on each wheelset, the brake
    (or traction) torque that decelerates it with the frame, reacted on its bogie frame as brake
    callipers are: T = -(M / n + I_yy / r^2) a(t) r per wheelset, M the car's mass, n the
    number of wheelsets, so the creep forces carry M a in the steady state. The torques are a
    time history sampled every `step` [s] over `duration` [s] (plus a step)."""
    from raildyn import _core

    builder.set_travel(distance, speed, vehicle.travelling_bodies)
    profile = _core.TravelProfile([float(v) for v in distance], [float(v) for v in speed])
    times = np.arange(0.0, duration + 2 * step, step)
    accel = np.array([profile.acceleration_at(t) for t in times])
    p = vehicle.parameters
    r = p.wheelset.radius
    per_wheelset = p.mass / len(vehicle.wheelsets) + p.wheelset.inertia[1] / r**2
    torque = -per_wheelset * accel * r  # about y, on the wheelset
    for k, w in enumerate(vehicle.wheelsets, start=1):
        bogie = vehicle.bogies[(k - 1) // 2]
        wrench = np.zeros((times.size, 6))
        wrench[:, 4] = torque
        axle = builder.add_marker(f"brake_{k}_axle", w)
        x_axle = vehicle.wheelset_x[k - 1]
        frame = builder.add_marker(f"brake_{k}_frame", bogie,
                                   (x_axle - vehicle_bogie_x(vehicle, bogie), 0.0, p.bogie.cg_height - r))
        builder.add_time_history_force(f"brake_{k}", axle, times, wrench)
        builder.add_time_history_force(f"brake_{k}_reaction", frame, times, -wrench)


def vehicle_bogie_x(vehicle: Vehicle, bogie: str) -> float:
    """The x of a bogie's centre: midway between its wheelsets."""
    k = vehicle.bogies.index(bogie)
    return 0.5 * (vehicle.wheelset_x[2 * k] + vehicle.wheelset_x[2 * k + 1])
