"""Rigid track, for comparison with the flexible models (seed 004's rigid-track cases): the rail
does not deflect, so a point on it is fixed to the ground and the track adds no coordinates."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from raildyn.errors import ModelError
from raildyn.model import ModelBuilder
from raildyn.track.rail import Rail


@dataclass(frozen=True)
class RigidRail:
    """A rail that does not deflect, at lateral position `y` [m]."""

    name: str
    y: float = 0.0


def rigid_rails(name: str = "", offset: float = 0.75) -> tuple[RigidRail, RigidRail]:
    """Left and right rigid rails `offset` either side of the centre line (1.5 m between rail
    centres by default, as the slab track's seats)."""
    prefix = f"{name}_" if name else ""
    return RigidRail(f"{prefix}left_rail", -offset), RigidRail(f"{prefix}right_rail", offset)


def add_rail_point(builder: ModelBuilder, name: str, rail: Rail | RigidRail, x0: float,
                   speed: float | None = None) -> str:
    """A point on `rail` under a load travelling with the model's travel from `x0`: a moving
    marker on a flexible rail, a ground marker (zero displacement) on a rigid one. Wheel-rail
    coupling and moving forces attach to it the same way on every track type. A `speed` [m/s]
    given here must agree with the model's travel (:meth:`raildyn.ModelBuilder.set_speed`)."""
    if not (np.isfinite(x0) and (speed is None or np.isfinite(speed))):
        raise ModelError(f"rail point '{name}': fields 'x0' = {x0!r}, 'speed' = {speed!r}: expected finite values")
    if isinstance(rail, RigidRail):
        return builder.add_ground_marker(name, (float(x0), rail.y, 0.0))
    if isinstance(rail, Rail):
        return builder.add_moving_marker(name, rail.name, x0=float(x0), speed=None if speed is None else float(speed))
    raise ModelError(f"rail point '{name}': field 'rail' = {rail!r} is invalid: expected a Rail or a RigidRail")
