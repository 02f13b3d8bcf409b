"""Case files: a whole run described as data (docs/cases.md) - the vehicle (a built-in one or a
file, with overrides), the track, the wheel and rail profiles, the speed and run length, loads,
the solver and the outputs. ``Case.from_file`` reads YAML (or TOML), validates it with pydantic
and names the path of any wrong field; ``Case.build`` makes the model; ``run_case`` runs it to a
results file.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator
from pydantic_core import PydanticCustomError

from raildyn.errors import ModelError
from raildyn.files import (check_plain_data, listed, read_text_file, short_repr, short_text, validation_problems,
                           writable_location, yaml_mapping)
from raildyn.simulate import IntegratorSettings

MAX_CASE_FILE_BYTES = 1_000_000  #: a case file larger than this is refused
MAX_SENSORS = 2000
MAX_RUN_DISTANCE = 1.0e6  #: [m]: a longer run is refused (the window keeps memory fixed, but time is not)
#: [m/s]: a faster run is refused (1080 km/h, far above the wheel-rail record of 574.8 km/h)
MAX_SPEED = 300.0
MAX_OUTPUT_RATE = 1.0e6  #: [Hz]: a higher output rate is refused
MAX_TABLE_HALF_WIDTH = 0.05  #: [m]: the contact table's lateral extent each side (flange contact is within 10 mm)
MAX_SEED = 2**63 - 1  #: an irregularity seed above it is refused (the results file stores it as a 64-bit integer)
MAX_NAME_LENGTH = 100  #: characters of a case's name (the results file's name)

Positive = Annotated[float, Field(gt=0.0)]


class _Strict(BaseModel):
    # no NaN or infinite number anywhere in a case: each would fail the run later or pass through it
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class VehicleSpec(_Strict):
    """A built-in vehicle (``raildyn.vehicle.BUILT_IN``) or a vehicle file, and overrides: a
    mapping of the vehicle file's fields merged into it (nested mappings merge, lists replace),
    e.g. ``{carbody: {modes: frame, num_modes: 10}}``."""

    base: str = "crh3_seed004"
    overrides: dict[str, Any] = Field(default_factory=dict)


NonNegative = Annotated[float, Field(ge=0.0)]
Count = Annotated[int, Field(ge=1, le=400)]


class _Parameters(_Strict):
    """A group of track parameters filling one of ``raildyn.track``'s dataclasses: each field left
    out keeps the dataclass's default (docs/track.md gives the values and their sources)."""

    def build(self, dataclass):
        return dataclass(**self.model_dump(exclude_none=True))


class FastenerSpec(_Parameters):
    """Rail pad and fastener per support (``raildyn.track.FastenerParameters``): vertical and
    (rails in 3D) lateral stiffness [N/m] and damping [N s/m], the pad's width [m] for its roll
    restraint. Fastened and slab track."""

    stiffness: Positive | None = None
    damping: NonNegative | None = None
    lateral_stiffness: NonNegative | None = None
    lateral_damping: NonNegative | None = None
    pad_width: Annotated[float, Field(gt=0.0, le=0.5)] | None = None


class SlabSpec(_Parameters):
    """The track slab (``raildyn.track.SlabParameters``, CRTS II by default): its size [m], the
    joint gap [m], concrete E [Pa], nu and density [kg/m^3], modal damping ratio, fasteners per
    rail and slab, the rail seats' lateral offset [m], the highest elastic mode kept [Hz] and the
    plate mesh (elements along, across; at most 80 x 32)."""

    length: Annotated[float, Field(gt=0.5, le=30.0)] | None = None
    width: Annotated[float, Field(gt=0.5, le=10.0)] | None = None
    thickness: Annotated[float, Field(gt=0.01, le=2.0)] | None = None
    gap: Annotated[float, Field(ge=0.0, le=1.0)] | None = None
    youngs_modulus: Positive | None = None
    poisson_ratio: Annotated[float, Field(ge=0.0, lt=0.5)] | None = None
    density: Positive | None = None
    damping_ratio: Annotated[float, Field(ge=0.0, lt=1.0)] | None = None
    fasteners: Annotated[int, Field(ge=1, le=50)] | None = None
    rail_offset: Positive | None = None
    max_frequency: Annotated[float, Field(gt=0.0, le=5000.0)] | None = None
    mesh: tuple[Annotated[int, Field(ge=2, le=80)], Annotated[int, Field(ge=2, le=32)]] | None = None


class MortarSpec(_Parameters):
    """The CA mortar under each slab (``raildyn.track.MortarParameters``): stiffness and damping
    per unit area [N/m^3, N s/m^3], lumped on a grid of points (along, across; at most 40 x 10)."""

    stiffness: Positive | None = None
    damping: NonNegative | None = None
    grid: tuple[Annotated[int, Field(ge=1, le=40)], Annotated[int, Field(ge=1, le=10)]] | None = None


class BallastSpec(_Parameters):
    """Zhai's sleeper-ballast-subgrade support per rail and sleeper
    (``raildyn.track.BallastedSupport``): rail pad, half sleeper [kg], ballast block [kg] and
    subgrade stiffness [N/m] and damping [N s/m], the shear coupling of neighbouring ballast
    blocks, and (rails in 3D) the pad's lateral values and the sleeper's lateral resistance."""

    pad_stiffness: Positive | None = None
    pad_damping: NonNegative | None = None
    sleeper_mass: Positive | None = None
    ballast_mass: Positive | None = None
    ballast_stiffness: Positive | None = None
    ballast_damping: NonNegative | None = None
    subgrade_stiffness: Positive | None = None
    subgrade_damping: NonNegative | None = None
    shear_stiffness: NonNegative | None = None
    shear_damping: NonNegative | None = None
    pad_lateral_stiffness: NonNegative | None = None
    pad_lateral_damping: NonNegative | None = None
    pad_width: Annotated[float, Field(gt=0.0, le=0.5)] | None = None
    ballast_lateral_stiffness: NonNegative | None = None
    ballast_lateral_damping: NonNegative | None = None


#: the parameter groups each track kind builds from (any other group given is an error)
TRACK_GROUPS = {"rigid": (), "fastened": ("fastener",), "ballasted": ("ballast",),
                "slab": ("fastener", "slab", "mortar")}


class TrackSpec(_Strict):
    """The track: ``rigid``, ``fastened`` (rails on discrete fasteners), ``ballasted`` (Zhai's
    sleeper-ballast-subgrade layers) or ``slab`` (CRTS II slabs on CA mortar), the rail section,
    elements per fastener span, and the travelling window: ``window`` spans (fastened, ballasted)
    or slabs (slab), long enough for the car (docs/track.md). The track's parameters come in
    groups (`fastener`, `slab`, `mortar`, `ballast`), each used by the kinds in TRACK_GROUPS;
    `support_spacing` is the fastener or sleeper spacing of fastened and ballasted track (on slab
    track it follows from the slab: its period over its fasteners)."""

    kind: Literal["rigid", "fastened", "ballasted", "slab"] = "slab"
    rail: str = "UIC60"
    elements_per_span: int = Field(4, ge=1, le=16)
    window: int | None = Field(None, ge=1, le=10000)
    support_spacing: Annotated[float, Field(ge=0.3, le=1.5)] | None = None
    fastener: FastenerSpec | None = None
    slab: SlabSpec | None = None
    mortar: MortarSpec | None = None
    ballast: BallastSpec | None = None

    @model_validator(mode="before")
    @classmethod
    def _former_fields(cls, data):
        if isinstance(data, dict):
            for old in ("fastener_stiffness", "fastener_damping"):
                if old in data:
                    raise ValueError(f"field '{old}' is no longer read: give track.fastener.{old.split('_')[1]} "
                                     "(it applies to fastened and slab track)")
        return data

    @model_validator(mode="after")
    def _groups_of_the_kind(self):
        used = TRACK_GROUPS[self.kind]
        for group in ("fastener", "slab", "mortar", "ballast"):
            if getattr(self, group) is not None and group not in used:
                raise ValueError(f"field '{group}' is given for {self.kind} track, which does not use it: expected "
                                 f"only {', '.join(used) or 'no parameter group'} there")
        if self.support_spacing is not None and self.kind not in ("fastened", "ballasted"):
            raise ValueError(f"field 'support_spacing' is given for {self.kind} track: expected it on fastened or "
                             "ballasted track only (a slab's fastener spacing is its period over its fasteners)")
        return self

    def parameters(self, group: str, dataclass):
        """The `group`'s dataclass (its defaults where the case leaves a field out)."""
        spec = getattr(self, group)
        return spec.build(dataclass) if spec is not None else dataclass()

    @property
    def spacing(self) -> float:
        """The fastener or sleeper spacing of fastened and ballasted track [m]."""
        return self.support_spacing if self.support_spacing is not None else DEFAULT_SUPPORT_SPACING


DEFAULT_SUPPORT_SPACING = 0.6  #: [m] fastened and ballasted track


class ProfilesSpec(_Strict):
    """Wheel profile (default: the vehicle's), rail head (``60E1``, ``60E2`` or a profile file),
    the rail's inclination, and the contact table's extent and step [m]."""

    wheel: str | None = None
    rail: str = "60E1"
    inclination: float = Field(1 / 40, ge=0.0, le=0.1)
    table_half_width: float = Field(0.012, gt=0.0, le=MAX_TABLE_HALF_WIDTH)
    table_step: float = Field(1e-4, ge=1e-5, le=1e-3)
    law: Literal["linear", "shen_hedrick_elkins", "polach", "fastsim"] = "shen_hedrick_elkins"
    friction: float = Field(0.3, gt=0.0, le=2.0)
    two_point: bool = True


class IrregularitySpec(_Strict):
    """Track irregularity (docs/irregularity.md): a realisation of a spectrum (``tbt3352``: the
    Chinese ballastless high-speed spectrum; ``german_low`` / ``german_high``) with a `seed`, a
    wavelength `band` [m] and a sampling `step` [m], or a measured file (`file`, CSV; `unit`
    when its columns carry none). A synthesised realisation covers the track from
    REALISATION_ORIGIN over `length` [m] whatever the run, so every run of a comparison (any
    speed, run length or track kind) meets the same rails at the same place. `lead_in` and
    `lead_out` [m]: irregularity-free lengths at the start and the end of the leading wheel's
    run, each faded over `taper` [m] (a raised cosine)."""

    spectrum: Literal["tbt3352", "german_low", "german_high"] | None = "tbt3352"
    file: str | None = None
    unit: str | None = None
    seed: int = Field(1, ge=0, le=MAX_SEED)
    band: tuple[Positive, Positive] = (1.0, 120.0)
    step: float = Field(0.1, gt=0.0, le=1.0)
    length: float = Field(10_000.0, ge=500.0, le=400_000.0)
    lead_in: float = Field(0.0, ge=0.0, le=MAX_RUN_DISTANCE)
    lead_out: float = Field(0.0, ge=0.0, le=MAX_RUN_DISTANCE)
    taper: float = Field(10.0, ge=0.0, le=1000.0)

    @model_validator(mode="before")
    @classmethod
    def _measured_alone(cls, data):
        # a measured file alone replaces the default spectrum (no 'spectrum: null' needed)
        if isinstance(data, dict) and data.get("file") is not None and "spectrum" not in data:
            return {**data, "spectrum": None}
        return data

    @model_validator(mode="after")
    def _one_source(self):
        if self.spectrum is None and self.file is None:
            raise ValueError("fields 'spectrum' and 'file' are both null: expected a spectrum (tbt3352, german_low, "
                             "german_high) or a measured file")
        if self.spectrum is not None and self.file is not None:
            raise ValueError(f"fields 'spectrum' = {self.spectrum!r} and 'file' = {short_repr(self.file)} are both "
                             "given: expected one of them (a measured file alone needs no spectrum)")
        if not self.band[0] < self.band[1]:
            raise ValueError(f"band = {self.band}: expected (shortest, longest) wavelength in m, shortest first")
        return self


class WindSpec(_Strict):
    """A steady wind wrench on the carbody against vehicle speed: ``speeds`` [m/s] and one row
    (fx, fy, fz, mx, my, mz) [N, N m] each (seed 004 Fig. 6's form), taken at the case's speed."""

    speeds: tuple[float, ...]
    wrenches: tuple[tuple[float, float, float, float, float, float], ...]


class ExcitationSpec(_Strict):
    """A harmonic force at an equipment's centre of gravity: amplitudes (x, y, z) [N], frequency
    [Hz], phases [rad] (seed 002: 3200 N at 25 Hz)."""

    equipment: str
    amplitude: tuple[float, float, float]
    frequency: float = Field(ge=0.0)
    phase: tuple[float, float, float] = (0.0, 0.0, 0.0)


class LoadsSpec(_Strict):
    wind: WindSpec | None = None
    equipment_excitation: tuple[ExcitationSpec, ...] = ()


class SensorSpec(_Strict):
    """One output channel: ``kind`` displacement / velocity / acceleration of a marker (e.g. an
    equipment's centre of gravity, ``<equipment>_cg``), force of an element (its output), a
    coordinate, its rate or its acceleration (``coordinate``, ``coordinate_rate``,
    ``coordinate_acceleration``), or an internal state; ``target`` the marker, element,
    coordinate or state name; ``component`` x, y, z (rx, ry, rz) or the element's output."""

    kind: Literal["displacement", "velocity", "acceleration", "force", "coordinate", "coordinate_rate",
                  "coordinate_acceleration", "internal_state"]
    target: str
    component: str = ""
    name: str | None = None


class OutputsSpec(_Strict):
    """Output rate [Hz], the standard channel set of the car and track (``standard``: carbody
    floor accelerations at the centre, above each bogie and at the side-beam middles, bogie
    frame and axle box accelerations, Q and Y of each wheel's contacts (tread and flange), mount
    forces, the rail under the leading wheels and, on slab track, the slab there: its heave,
    heave acceleration and the CA mortar force at its centre), and extra channels."""

    rate: float = Field(2000.0, gt=0.0, le=MAX_OUTPUT_RATE)
    standard: bool = True
    channels: tuple[SensorSpec, ...] = Field((), max_length=MAX_SENSORS)

    @model_validator(mode="after")
    def _some_channel(self):
        if not self.standard and not self.channels:
            raise ValueError("'standard' is false and 'channels' is empty: expected 'standard: true' or some "
                             "'channels'")
        return self


class SpeedProfileSpec(_Strict):
    """The speed over distance: `speed` [m/s] at each `distance` [m] (from 0, increasing), linear
    in distance between them, held after the last (docs/engine.md, "Travel")."""

    distance: tuple[float, ...] = Field(min_length=2, max_length=100000)
    speed: tuple[Annotated[float, Field(gt=0.0, le=MAX_SPEED)], ...] = Field(min_length=2, max_length=100000)

    @model_validator(mode="after")
    def _table(self):
        if len(self.distance) != len(self.speed):
            raise ValueError(f"{len(self.distance)} distances and {len(self.speed)} speeds: expected one speed each")
        if self.distance[0] != 0.0 or any(b <= a for a, b in zip(self.distance, self.distance[1:])):
            raise ValueError("distance must start at 0 m and increase strictly")
        return self


class RunSpec(_Strict):
    """Speed [m/s] (constant) or a speed profile over distance, and the run length [m]."""

    speed: float = Field(97.22, gt=0.0, le=MAX_SPEED)
    profile: SpeedProfileSpec | None = None
    distance: Positive = 2000.0

    @model_validator(mode="after")
    def _bounded(self):
        if self.distance > MAX_RUN_DISTANCE:
            raise ValueError(f"distance = {self.distance} m: expected at most {MAX_RUN_DISTANCE:g} m per run")
        if self.profile is not None and "speed" in self.model_fields_set and self.speed != self.profile.speed[0]:
            raise ValueError(f"speed = {self.speed} m/s differs from the profile's first speed "
                             f"{self.profile.speed[0]} m/s: expected one of them, or both equal")
        if self.profile is not None:
            object.__setattr__(self, "speed", float(self.profile.speed[0]))
        return self

    def duration(self) -> float:
        """The simulated time to travel the distance [s]."""
        if self.profile is None:
            return self.distance / self.speed
        from raildyn import _core

        return _core.TravelProfile(list(self.profile.distance), list(self.profile.speed)).time_at(self.distance)


class Case(_Strict):
    """A whole run as data (docs/cases.md)."""

    name: str = Field("case", min_length=1, max_length=MAX_NAME_LENGTH)
    description: str = ""
    vehicle: VehicleSpec = VehicleSpec()
    track: TrackSpec = TrackSpec()
    profiles: ProfilesSpec = ProfilesSpec()
    irregularity: IrregularitySpec | None = None
    run: RunSpec = RunSpec()
    loads: LoadsSpec = LoadsSpec()
    solver: dict[str, Any] = Field(default_factory=dict)
    outputs: OutputsSpec = OutputsSpec()

    @field_validator("name")
    @classmethod
    def _file_name(cls, value: str) -> str:
        # the results file is <name>.nc in the output folder: no path, no control character
        bad = [c for c in value if c in "/\\" or ord(c) < 32 or ord(c) == 127]
        if bad or value in (".", ".."):
            raise ValueError(f"{short_repr(value)} cannot name a file (it holds {short_repr(''.join(bad[:3]))}): "
                             "expected a name without '/', '\\' or control characters")
        return value

    @model_validator(mode="after")
    def _solver_settings(self):
        # the solver's settings checked as the run will take them (with the track's default
        # step), so that validate refuses what run would
        defaults = {"method": "zhai", "step": 1e-5 if self.track.kind != "rigid" else 5e-5}
        problems = IntegratorSettings.problems({**defaults, **self.solver}, where="solver")
        if not problems:
            # as the run checks it: a fixed step samples every whole number of steps
            settings = IntegratorSettings(**{**defaults, **self.solver})
            rate, h = self.outputs.rate, settings.step
            ratio = 1.0 / (rate * h) if settings.is_fixed_step else 1.0
            if ratio < 1.0 - 1e-9:
                problems.append(f"field 'outputs.rate' = {rate:g} Hz: expected at most the step rate of the "
                                f"{settings.method} integrator, {1.0 / h:g} Hz (solver.step = {h:g} s)")
            elif abs(ratio - round(ratio)) > 1e-6 * ratio:
                problems.append(f"field 'outputs.rate' = {rate:g} Hz: expected the step rate {1.0 / h:g} Hz over a "
                                f"whole number (an output interval of whole steps of {h:g} s)")
        if problems:
            raise PydanticCustomError("solver", "{problems}", {"problems": "; ".join(problems)})
        return self

    @classmethod
    def from_dict(cls, data: dict, where: str = "case") -> Case:
        try:
            return cls.model_validate(data)
        except ValidationError as err:
            raise ModelError(f"invalid case {where}: " + listed((_problem(e) for e in validation_problems(err)),
                                                                err.error_count())) from None

    @classmethod
    def from_file(cls, path: str | os.PathLike) -> Case:
        """A case file: YAML (``.yaml``/``.yml``) or TOML (``.toml``), at most 1 MB."""
        origin = os.fspath(path)
        text = read_text_file(origin, "case file", MAX_CASE_FILE_BYTES)
        if origin.endswith(".toml"):
            import tomllib

            try:
                data = tomllib.loads(text)
            except (ValueError, RecursionError) as err:  # TOMLDecodeError, an integer past the digit limit, nesting
                reason = str(err) if not isinstance(err, RecursionError) else "nested too deep"
                raise ModelError(f"case file {origin}: not valid TOML ({short_text(reason)}): expected a case "
                                 "(docs/cases.md)") from None
            check_plain_data(data, "case file", origin)
        else:
            data = yaml_mapping(text, "case file", origin, "a mapping of the case's fields (docs/cases.md)")
        return cls.from_dict(data, os.path.basename(origin))

    def override(self, changes: dict) -> Case:
        """This case with `changes` merged in (nested mappings merge, other values replace) and
        validated again, e.g. ``case.override({"run": {"distance": 100.0}})``."""
        return Case.from_dict(_merge(self.model_dump(mode="json"), changes, "case"), "override")

    def to_file(self, path: str | os.PathLike) -> Path:
        """Writes the case as YAML (it reads back equal)."""
        import yaml

        path = Path(path)
        path.write_text(yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False))
        return path

    def to_text(self) -> str:
        import yaml

        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)

    def vehicle_parameters(self):
        """The vehicle with the case's overrides applied (validated as a vehicle file)."""
        from raildyn import vehicle

        base = vehicle.load_vehicle(self.vehicle.base).model_dump(mode="json")
        merged = _merge(base, self.vehicle.overrides, "vehicle.overrides")
        return vehicle.VehicleParameters.from_dict(merged, where="vehicle")

    def integrator(self) -> IntegratorSettings:
        defaults = {"method": "zhai", "step": 1e-5 if self.track.kind != "rigid" else 5e-5}
        return IntegratorSettings.parse({**defaults, **self.solver})

    def check(self) -> CheckedCase:
        """Everything about this case that can be checked without building its model
        (docs/cases.md, "What validate checks"): the vehicle with its overrides, every file the
        case and its vehicle name (each must be a readable regular file and parse: wheel and rail
        profiles, the carbody's modal file, an imported contact table, a measured irregularity),
        the travelling window against the car, the irregularity over the run (a synthesised
        realisation long enough, the lead-in and lead-out), the loads' equipment and wind table,
        the speed profile. ``raildyn validate`` runs it; every build runs it first. What it
        cannot know before the model exists: the targets of ``outputs.channels``, and whether
        the run diverges."""
        return _check(self)

    def build(self) -> BuiltCase:
        """The model of this case, its track window, its channels and its starting state."""
        return _build(self, self.check())


@dataclass
class CheckedCase:
    """What :meth:`Case.check` found and the build reuses: the vehicle (overrides applied), the
    travelling window (`window` slabs or spans, 0 on rigid track; its `period` [m], the leading
    wheel's shift `trigger` and `start_x` [m]) and the irregularity (None: smooth track)."""

    vehicle: Any
    window: int
    period: float
    trigger: float
    start_x: float
    irregularity: Any


@dataclass
class BuiltCase:
    model: Any
    window: Any
    sensors: list
    start: Any  #: the static equilibrium of car and track at t = 0
    vehicle: Any
    track: Any
    #: the start's solve: iterations, newton_steps, pseudo_transient_steps, bounded_steps,
    #: continuation_stages, ... (raildyn.analysis.EquilibriumSolution.statistics)
    equilibrium: dict = field(default_factory=dict)


def _problem(e: dict) -> str:
    from raildyn.vehicle.parameters import field_path

    if e["type"] == "solver":  # the solver's own problems, each with its field and value
        return e["msg"]
    loc = field_path(e["loc"])[1:]
    return f"field '{loc}' = {short_repr(e.get('input'))}: {e['msg']}" if loc else e["msg"]


def _merge(base: dict, overrides: dict, where: str) -> dict:
    """`base` with `overrides` merged in (nested mappings merge; other values replace)."""
    out = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value, f"{where}.{key}")
        else:
            out[key] = copy.deepcopy(value)
    return out


WINDOWS = {"slab": 6, "ballasted": 64, "fastened": 64}  #: default windows: slabs / spans covering a 25 m car


def _named(field: str, value, read, *args, **kwargs):
    """read(*args, **kwargs), its ModelError prefixed with the case's `field` and its `value`."""
    try:
        return read(*args, **kwargs)
    except ModelError as err:
        raise ModelError(f"case: field '{field}' = {short_repr(value)}: {err}") from None


def _check(case: Case) -> CheckedCase:
    from raildyn import contact, track
    from raildyn.contact import wear
    from raildyn.vehicle import loads
    from raildyn.vehicle.carbody import modal_file_data

    p = case.vehicle_parameters()
    pr = case.profiles
    # every file named, read and parsed as the build will (profiles, modal file, contact table)
    if pr.wheel is not None:
        _named("profiles.wheel", pr.wheel, wear.wheel_profile, pr.wheel)
    _named("profiles.rail", pr.rail, wear.rail_profile, pr.rail, pr.inclination)
    ws = p.wheelset
    if ws.worn is None:
        _named("vehicle: wheelset.profile", ws.profile, wear.wheel_profile, ws.profile, mirror=ws.profile_mirror)
    if ws.contact_table is not None:
        t = ws.contact_table
        _named("vehicle: wheelset.contact_table.file", t.file, contact.read_contact_table, t.file, t.form,
               step=t.step, half_width=t.half_width)
    if p.carbody.modes == "file" and p.carbody.num_modes > 0:
        _named("vehicle: carbody.modes_file", p.carbody.modes_file, modal_file_data, p)
    equipment = [e.name for e in p.equipment]
    for k, e in enumerate(case.loads.equipment_excitation):
        if e.equipment not in equipment:
            raise ModelError(f"case: field 'loads.equipment_excitation[{k}].equipment' = {short_repr(e.equipment)}: "
                             f"the vehicle has no such equipment: expected one of {equipment}")
    if case.loads.wind is not None:
        loads.WindTable(case.loads.wind.speeds, case.loads.wind.wrenches).at(case.run.speed)
    _named("track.rail", case.track.rail, track.rail_section, case.track.rail)
    for group in TRACK_GROUPS[case.track.kind]:  # each group's dataclass checks its own values
        _named(f"track.{group}", getattr(case.track, group), case.track.parameters, group, {
            "fastener": track.FastenerParameters, "slab": track.SlabParameters, "mortar": track.MortarParameters,
            "ballast": track.BallastedSupport}[group])
    duration = case.run.duration()
    if not (np.isfinite(duration) and duration > 0):
        raise ModelError(f"case: field 'run' gives a duration of {duration!r} s: expected a finite run")
    # the window (slabs or spans), its period and where the leading wheel triggers a shift; the
    # leading wheel starts one period behind the trigger (on rigid track: at 0)
    start_x, n, trigger, period = 0.0, 0, 0.0, 0.0
    if case.track.kind != "rigid":
        n = case.track.window or WINDOWS[case.track.kind]
        if case.track.kind == "slab":
            period = case.track.parameters("slab", track.SlabParameters).period
        else:
            period = case.track.spacing
        trigger = window_trigger(p, n * period, period)
        start_x = trigger - period
    return CheckedCase(p, n, period, trigger, start_x, _irregularity(case, p, start_x))


def _build(case: Case, checked: CheckedCase) -> BuiltCase:
    import raildyn as rd
    from raildyn import contact, progress, track, vehicle
    from raildyn.contact.geometry import WheelsetOnTrack
    from raildyn.vehicle import loads
    from raildyn.analysis import solve_equilibrium
    from raildyn.vehicle.assemble import contact_setup, seated_state

    p = checked.vehicle
    pr = case.profiles
    setup = contact_setup(p, rail=pr.rail, inclination=pr.inclination)
    if pr.wheel is not None:
        wheel = contact.wear.wheel_profile(pr.wheel)
        setup = WheelsetOnTrack(wheel, setup.rail_right, flange_back=setup.flange_back,
                                radius_right=setup.radius_right)
    imported = p.wheelset.contact_table
    if imported is not None:  # the car's contact geometry from another code's table (docs/contact.md)
        table = contact.read_contact_table(imported.file, imported.form, step=imported.step,
                                           half_width=imported.half_width)
    else:
        count = int(round(2 * pr.table_half_width / pr.table_step)) + 1
        table = contact.contact_table(setup, np.linspace(-pr.table_half_width, pr.table_half_width, count))
    speed = case.run.speed
    section = track.rail_section(case.track.rail)
    start_x, n, trigger, rough = checked.start_x, checked.window, checked.trigger, checked.irregularity

    def assemble(kind: str):
        """The model on track `kind`."""
        b = rd.ModelBuilder()
        built_track, window_args = None, {}
        if kind == "rigid":
            rails = track.rigid_rails()
        elif kind == "slab":
            built_track = track.add_slab_track(b, "track", section, slabs=n,
                                               fastener=case.track.parameters("fastener", track.FastenerParameters),
                                               slab=case.track.parameters("slab", track.SlabParameters),
                                               mortar=case.track.parameters("mortar", track.MortarParameters),
                                               elements_per_span=case.track.elements_per_span)
            rails = built_track.rails
            window_args = {"period_spans": built_track.period_spans, "bodies": [("track_slab", 1)],
                           "trigger_x": trigger}
        else:
            rails = []
            for name, y in (("left_rail", -0.75), ("right_rail", 0.75)):
                rail = track.add_rail(b, name, section, spans=n, spacing=case.track.spacing,
                                      elements_per_span=case.track.elements_per_span, y=y)
                if kind == "ballasted":
                    track.add_ballasted_supports(b, rail, case.track.parameters("ballast", track.BallastedSupport))
                else:
                    track.add_fasteners(b, rail, case.track.parameters("fastener", track.FastenerParameters))
                rails.append(rail)
            built_track = rails
            window_args = {"trigger_x": trigger}
        x0 = start_x - vehicle.wheelset_positions(p)[0]
        car = vehicle.add_vehicle(b, p, rails, setup, table, speed=speed, x0=x0, law=pr.law, friction=pr.friction,
                                  two_point=pr.two_point, irregularity=rough)
        if case.run.profile is not None:
            loads.add_speed_profile(b, car, case.run.profile.distance, case.run.profile.speed, case.run.duration())
        if case.loads.wind is not None:
            loads.add_steady_wind(b, car, loads.WindTable(case.loads.wind.speeds, case.loads.wind.wrenches).at(speed))
        for k, e in enumerate(case.loads.equipment_excitation):
            loads.add_equipment_excitation(b, e.equipment, e.amplitude, e.frequency, e.phase,
                                           name=f"{e.equipment}_excitation_{k + 1}")
        return b.finalize(), car, rails, built_track, window_args

    with progress.stage("model"):
        model, car, rails, built_track, window_args = assemble(case.track.kind)
    window = None
    if case.track.kind != "rigid":
        window = track.travelling_window(model, rails, car.first_contact_marker, **window_args)
    # the car and the track settle together: the static equilibrium at t = 0, the rail points
    # under the wheels where they are then (docs/cases.md, "Starting state")
    with progress.stage("statics"):
        settled = solve_equilibrium(model, seated_state(model, car), held=car.held_coordinates)
    sensors = standard_sensors(model, car, case, built_track) if case.outputs.standard else []
    sensors += [_sensor(s) for s in case.outputs.channels]
    if not sensors:
        raise ModelError("case: field 'outputs' gives no channel: expected 'standard: true' or some 'channels'")
    return BuiltCase(model, window, sensors, settled.state, car, built_track, settled.statistics)


REALISATION_ORIGIN = -200.0  #: [m] where every synthesised realisation of a case starts along the track


def _irregularity(case: Case, p, start_x: float):
    """The case's irregularity: a measured file, or the realisation of its spectrum over the
    track from REALISATION_ORIGIN over `irregularity.length` (the same whatever the run), which
    must cover 5 m behind the trailing wheel's start to 5 m past the leading wheel's end; faded
    in and out where the case asks."""
    spec = case.irregularity
    if spec is None:
        return None
    from raildyn import irregularity
    from raildyn.vehicle import wheelset_positions

    if spec.file is not None:
        rough = _named("irregularity.file", spec.file, irregularity.read_irregularity, spec.file, unit=spec.unit,
                       step=spec.step)
    else:
        # one realisation over track distance, the same for every run of the case's track: from
        # REALISATION_ORIGIN over `length`, which must hold the run (the trailing wheel's start
        # to 5 m past the leading wheel's end)
        xs = wheelset_positions(p)
        first, last = start_x - (xs[0] - xs[-1]) - 5.0, start_x + case.run.distance + 5.0
        if first < REALISATION_ORIGIN or last > REALISATION_ORIGIN + spec.length:
            raise ModelError(f"case: field 'irregularity.length' = {spec.length:g} m is too short: the run needs the "
                             f"track from {first:g} to {last:g} m and the realisation covers {REALISATION_ORIGIN:g} to "
                             f"{REALISATION_ORIGIN + spec.length:g} m: expected a length of at least "
                             f"{last - REALISATION_ORIGIN:.0f} m")
        rough = irregularity.synthesize(spec.spectrum, spec.length, step=spec.step, band=tuple(spec.band),
                                        seed=spec.seed, start=REALISATION_ORIGIN)
    if spec.lead_in == 0.0 and spec.lead_out == 0.0:
        return rough
    end = start_x + case.run.distance  # where the leading wheel ends
    faded = (spec.lead_in + spec.taper if spec.lead_in > 0 else 0.0) + \
        (spec.lead_out + spec.taper if spec.lead_out > 0 else 0.0)
    if faded > case.run.distance:
        raise ModelError(f"case: fields 'irregularity.lead_in' = {spec.lead_in:g} m, 'lead_out' = {spec.lead_out:g} m "
                         f"and 'taper' = {spec.taper:g} m leave no irregular track in the run of "
                         f"{case.run.distance:g} m: expected lead_in + lead_out + their tapers <= run.distance")
    lead_in = (start_x + spec.lead_in, start_x + spec.lead_in + spec.taper) if spec.lead_in > 0 else (-np.inf, -np.inf)
    lead_out = (end - spec.lead_out - spec.taper, end - spec.lead_out) if spec.lead_out > 0 else (None, None)
    return rough.tapered(*lead_in, *lead_out)


def window_trigger(p, window_length: float, period: float) -> float:
    """Where the leading wheel triggers a window shift [m from the window's centre]: midway in
    the range that keeps the leading wheel a period inside the front end and, after a shift,
    the trailing wheel half a period inside the rear end."""
    from raildyn.vehicle import wheelset_positions

    xs = wheelset_positions(p)
    spread = xs[0] - xs[-1]
    front = window_length / 2 - period
    rear = -window_length / 2 + period / 2 + spread + period
    if rear > front:
        raise ModelError(f"track window of {window_length:g} m is too short for the car ({spread:g} m between the "
                         f"outer wheelsets): expected at least {spread + 2.5 * period:g} m (field 'track.window')")
    return 0.5 * (front + rear)


def _sensor(s: SensorSpec):
    from raildyn import sensors

    if s.kind == "force":
        return sensors.force(s.target, s.component, s.name)
    if s.kind in ("coordinate", "coordinate_rate", "coordinate_acceleration", "internal_state"):
        if s.component:
            raise ModelError(f"case: field 'outputs.channels' = {s.target!r}: a {s.kind} channel has no component "
                             f"(given {s.component!r}): expected none")
        return getattr(sensors, s.kind)(s.target, s.name)
    return getattr(sensors, s.kind)(s.target, s.component, s.name)


def standard_sensors(model, car, case: Case, built_track=None) -> list:
    """The standard channels (OutputsSpec): named by the element or marker they measure."""
    from raildyn import sensors

    out = []
    points = [f"carbody_{n}" for n in ("floor_centre", "floor_bogie_1", "floor_bogie_2", "side_beam_middle_right",
                                       "side_beam_middle_left")]
    for marker in points:
        out += [sensors.acceleration(marker, c) for c in ("y", "z")]
    for bogie in car.bogies:
        out += [sensors.coordinate_acceleration(f"{bogie}.{c}") for c in ("y", "z")]
    for box in car.axle_boxes:
        out.append(sensors.coordinate_acceleration(f"{box}.z"))
    for c in car.contacts:  # the tread and, with two-point contact, the flange candidate of each wheel
        out += [sensors.force(c, "Q"), sensors.force(c, "Y")]
    names = set(model.force_element_names)
    for e in car.parameters.equipment:
        for m in range(1, len(e.mounts) + 1):
            if f"mount_{e.name}_{m}" in names:
                out += [sensors.force(f"mount_{e.name}_{m}", c) for c in ("fx", "fy", "fz")]
    if case.track.kind != "rigid":
        for point in car.rail_points[:2]:
            out += [sensors.displacement(point, "z"), sensors.acceleration(point, "z")]
    if case.track.kind == "slab":
        # the slab the leading wheelset starts on (the window relabels the slabs, so this is the
        # slab at that place in the window): its heave and the mortar point under its centre
        track_ = built_track
        lead = car.wheelset_x[0]
        k = int(np.argmin([abs(track_.slab_x(i) - lead) for i in range(len(track_.slabs))]))
        out += [sensors.coordinate(f"{track_.slabs[k]}.z"), sensors.coordinate_acceleration(f"{track_.slabs[k]}.z")]
        middle = track_.mortar[k][len(track_.mortar[k]) // 2]
        out.append(sensors.force(middle, "fz"))
    return out


def flagship_case() -> Case:
    """The flagship case shipped with raildyn (``raildyn/library/cases/flagship.yaml``)."""
    from importlib import resources

    with resources.as_file(resources.files("raildyn.library").joinpath("cases").joinpath("flagship.yaml")) as p:
        return Case.from_file(p)


def run_case(case: Case, path: str | os.PathLike | None = None, progress=None, chunk_size: int = 16384,
             create_folders: bool = False):
    """Runs `case` (a Case or a case file's path) from its starting state over its distance,
    streaming its channels to the netCDF file `path` (None: kept in memory). The file carries the
    whole case (attribute ``case``, YAML), its name, the speed and the distance next to what
    :func:`raildyn.simulate` writes, and a tuned frame carbody's report (group ``model``, attribute
    ``carbody_frame_tuning``, read by :func:`raildyn.results.frame_tuning`); `progress(t_sim, t_end, wall)` and
    `create_folders` as there (the path is checked before the build)."""
    from raildyn.results import check_output_path
    from raildyn.simulate import simulate

    if not isinstance(case, Case):
        case = Case.from_file(case)
    if path is not None:
        path = check_output_path(path, create_folders)
        writable_location(path, "results file")  # before the build, which takes seconds
    built = case.build()
    attributes = {"case": case.to_text(), "case_name": case.name, "speed": case.run.speed,
                  "distance": case.run.distance, "track": case.track.kind}
    if case.irregularity is not None:
        attributes["irregularity"] = case.irregularity.spectrum or case.irregularity.file
        attributes["seed"] = case.irregularity.seed
    from raildyn.vehicle import frame_tuning

    tuning = frame_tuning(built.vehicle)
    model_attributes = {"carbody_frame_tuning": tuning.to_dict()} if tuning is not None else None
    return simulate(built.model, case.run.duration(), built.sensors, integrator=case.integrator(),
                    output_rate=case.outputs.rate, initial_state=built.start, path=path, chunk_size=chunk_size,
                    progress=progress, attributes=attributes, window=built.window, model_attributes=model_attributes)
