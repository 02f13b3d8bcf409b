"""A sweep as data (docs/sweeps.md): a base case, the parameters it varies (by case field path),
the design (full grid, zipped lists or a Latin-hypercube sample), the seeds, and what the
summary keeps. ``Sweep.from_file`` reads YAML (``yaml.safe_load``, at most 1 MB), validates it
with pydantic and names the path of any wrong field; ``Sweep.grid`` / ``Sweep.zip`` /
``Sweep.lhs`` build one in Python. ``Sweep.points()`` gives every point as a validated case.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from raildyn.case import Case, flagship_case
from raildyn.errors import ModelError
from raildyn.files import listed, read_text_file, short_repr, validation_problems, yaml_mapping
from raildyn.sweep import design
from raildyn.sweep.paths import changes_for, parse_path, set_field

MAX_SWEEP_FILE_BYTES = 1_000_000  #: a sweep file larger than this is refused
MAX_POINTS = 100_000  #: a sweep of more points is refused
MAX_VALUES = 10_000  #: values of one parameter
MAX_PARAMETERS = 32
SEED_FIELD = "irregularity.seed"
#: channels whose r.m.s. and maximum the summary keeps by default (fnmatch patterns)
DEFAULT_CHANNELS = ("carbody_*.acc_*", "bogie_*.acc", "axle_box_*.acc")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Parameter(_Strict):
    """One varied field: its case field `path` (``run.speed``,
    ``vehicle.overrides.equipment[0].mounts[0].stiffness[2]``), the summary's `name` for it
    (default: the path), and its `values` (grid, zip; for lhs a list to pick from) or range
    [`low`, `high`] (lhs; `integer` for whole numbers)."""

    path: str
    name: str | None = None
    values: tuple[Any, ...] | None = Field(None, min_length=1, max_length=MAX_VALUES)
    low: float | None = None
    high: float | None = None
    integer: bool = False

    @model_validator(mode="after")
    def _checked(self):
        parse_path(self.path, "parameter")
        if self.values is None and (self.low is None or self.high is None):
            raise ValueError(f"parameter '{self.path}' gives neither 'values' nor 'low' and 'high': expected a list "
                             "of values (grid, zip, lhs) or a range (lhs)")
        if self.values is not None and (self.low is not None or self.high is not None):
            raise ValueError(f"parameter '{self.path}' gives both 'values' and a range: expected one of them")
        if self.low is not None and self.high is not None and not self.low < self.high:
            raise ValueError(f"parameter '{self.path}': low = {self.low}, high = {self.high}: expected low < high")
        if self.integer and self.low is not None and self.high is not None and \
                int(self.high) < self.low:
            raise ValueError(f"parameter '{self.path}': no whole number in [{self.low}, {self.high}]")
        return self

    @property
    def label(self) -> str:
        return self.name or self.path


class SummarySpec(_Strict):
    """What the summary keeps beside status and wall time: the r.m.s. about the mean and the
    maximum |value| of the `channels` (fnmatch patterns over channel names), and, with `post`,
    the ride and safety indices of ``raildyn.post.evaluate`` where raildyn has it."""

    channels: tuple[str, ...] = Field(DEFAULT_CHANNELS, max_length=2000)
    post: bool = True


class SweepSpec(_Strict):
    """The sweep file's fields (docs/sweeps.md)."""

    name: str = Field("sweep", min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    base: str = "flagship"
    overrides: dict[str, Any] = Field(default_factory=dict)
    design: Literal["grid", "zip", "lhs"] = "grid"
    parameters: tuple[Parameter, ...] = Field(min_length=1, max_length=MAX_PARAMETERS)
    samples: int | None = Field(None, ge=1, le=MAX_POINTS)
    seed: int = Field(0, ge=0)
    seeds: Literal["per_realisation", "per_point", "base"] = "per_realisation"
    realisations: int = Field(1, ge=1, le=MAX_POINTS)
    summary: SummarySpec = SummarySpec()

    @field_validator("name")
    @classmethod
    def _not_a_folder_step(cls, name: str) -> str:
        if set(name) == {"."}:
            raise ValueError(f"name {name!r} is a folder step (the default output folder is results/<name>): "
                             "expected a name with a letter, digit, '_' or '-'")
        return name

    @model_validator(mode="after")
    def _consistent(self):
        labels = [p.label for p in self.parameters]
        if len(set(labels)) != len(labels) or {"point", "realisation"} & set(labels):
            raise ValueError(f"parameter names {labels}: expected distinct names other than 'point' and "
                             "'realisation'")
        if self.design == "lhs":
            if self.samples is None:
                raise ValueError("design 'lhs' needs 'samples': expected the number of points")
        else:
            if self.samples is not None:
                raise ValueError(f"'samples' = {self.samples} is for design 'lhs': expected no 'samples' with design "
                                 f"'{self.design}'")
            ranged = [p.path for p in self.parameters if p.values is None]
            if ranged:
                raise ValueError(f"parameters {ranged} give a range: expected 'values' with design '{self.design}'")
        return self


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its index (row-major over the dimensions), its parameter values
    (by name), its position along the summary's dimensions, its seed (None when its case has
    none), its validated case and that case's text."""

    index: int
    values: dict
    position: tuple[int, ...]
    seed: int | None
    case: Case
    text: str

    @property
    def key(self) -> str:
        """SHA-256 of the point's full case text (``Case.to_text()``): finished points are
        recognised by it."""
        return hashlib.sha256(self.text.encode()).hexdigest()


class Sweep:
    """A validated sweep: the spec, the base case (with the sweep's overrides) and the design."""

    def __init__(self, spec: SweepSpec, base: Case, origin: str = "sweep"):
        self.spec = spec
        self.origin = origin
        try:
            self.base = base.override(spec.overrides) if spec.overrides else base
        except ModelError as err:
            raise ModelError(f"invalid sweep {origin}: field 'overrides': {err}") from None
        self._points: list[Point] | None = None

    # construction ------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: dict, where: str = "sweep", folder: str | os.PathLike | None = None,
                  base: Case | None = None) -> Sweep:
        """A sweep from plain data; `base` (a Case) replaces the field ``base``, which is
        otherwise ``flagship`` or a case file (relative to `folder`). A ``base_case`` (the base
        case in full, with the sweep's overrides applied, as :meth:`to_text` and a sweep's
        ``OUT/sweep.yaml`` write it) is the base then, and the overrides are not applied again."""
        if isinstance(data, dict) and "base_case" in data and base is None:
            data = dict(data)
            written = data.pop("base_case")
            if not isinstance(written, dict):
                raise ModelError(f"invalid sweep {where}: field 'base_case' = {short_repr(written)}: expected the "
                                 "base case's fields (a mapping)")
            base = Case.from_dict(written, f"{where}: field 'base_case'")
            data.pop("overrides", None)  # already in base_case
        try:
            spec = SweepSpec.model_validate(data)
        except ValidationError as err:
            raise ModelError(f"invalid sweep {where}: " + listed((_problem(e) for e in validation_problems(err)),
                                                                 err.error_count())) from None
        if base is None:
            base = _base_case(spec.base, folder, where)
        return cls(spec, base, where)

    @classmethod
    def from_file(cls, path: str | os.PathLike) -> Sweep:
        """A sweep file (YAML, at most 1 MB); its ``base`` case file is found relative to it."""
        origin = os.fspath(path)
        text = read_text_file(origin, "sweep file", MAX_SWEEP_FILE_BYTES)
        data = yaml_mapping(text, "sweep file", origin, "a mapping of the sweep's fields (docs/sweeps.md)")
        return cls.from_dict(data, os.path.basename(origin), folder=Path(origin).parent)

    @classmethod
    def grid(cls, base: Case | str, parameters: dict, **fields) -> Sweep:
        """Every combination of ``{path: values}``, e.g.
        ``Sweep.grid(case, {"run.speed": [60.0, 80.0], "vehicle.overrides.carbody.num_modes": [10, 20]})``."""
        return cls._build(base, "grid", parameters, fields)

    @classmethod
    def zip(cls, base: Case | str, parameters: dict, **fields) -> Sweep:
        """The lists of ``{path: values}`` side by side (equal lengths)."""
        return cls._build(base, "zip", parameters, fields)

    @classmethod
    def lhs(cls, base: Case | str, parameters: dict, samples: int, seed: int = 0, **fields) -> Sweep:
        """A Latin-hypercube sample over ``{path: (low, high)}`` ranges (or value lists)."""
        return cls._build(base, "lhs", parameters, {**fields, "samples": samples, "seed": seed})

    @classmethod
    def _build(cls, base, kind: str, parameters: dict, fields: dict) -> Sweep:
        entries = []
        for path, spec in parameters.items():
            if isinstance(spec, dict):
                entries.append({"path": path, **spec})
            elif kind == "lhs" and isinstance(spec, tuple) and len(spec) == 2:
                entries.append({"path": path, "low": spec[0], "high": spec[1]})
            else:
                entries.append({"path": path, "values": list(spec)})
        data = {**fields, "design": kind, "parameters": entries}
        if isinstance(base, Case):
            return cls.from_dict(data, fields.get("name", "sweep"), base=base)
        return cls.from_dict({**data, "base": str(base)}, fields.get("name", "sweep"))

    # content -----------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self.spec.name

    def to_text(self) -> str:
        """The sweep as YAML (the base case written in full under ``base_case``)."""
        import yaml

        data = self.spec.model_dump(mode="json", exclude_none=True)
        data["base_case"] = self.base.model_dump(mode="json")
        return yaml.safe_dump(data, sort_keys=False)

    def dimensions(self) -> list[design.Dimension]:
        return self._design()[0]

    def _design(self):
        s = self.spec
        where = f"sweep {self.origin}"
        if s.design == "grid":
            dims, pts = design.grid(s.parameters)
        elif s.design == "zip":
            dims, pts = design.zipped(s.parameters, where)
        else:
            dims, pts = design.latin_hypercube(s.parameters, s.samples, s.seed)
        dims, pts = design.with_realisations(dims, pts, s.realisations)
        if len(pts) > MAX_POINTS:
            raise ModelError(f"{where}: {len(pts)} points: expected at most {MAX_POINTS}")
        return dims, pts

    def points(self) -> list[Point]:
        """Every point: the base case with its parameter values (and its seed) applied through
        ``Case.override`` and validated; a vehicle override is validated as a vehicle file too.
        An invalid point is refused with its index and values."""
        if self._points is not None:
            return self._points
        s = self.spec
        _, pts = self._design()
        base = self.base.model_dump(mode="json")
        paths = [p.path for p in s.parameters]
        seeded = s.seeds != "base" and SEED_FIELD not in paths
        vehicles_checked: set[str] = set()
        out = []
        for index, dp in enumerate(pts):
            data = base
            where = f"sweep {self.origin}: point {index} ({_describe(dp.values)})"
            for p in s.parameters:
                data = set_field(data, p.path, dp.values[p.label], where)
            touched = list(paths)
            if seeded and data.get("irregularity") is not None and data["irregularity"].get("spectrum"):
                # per_realisation: every combination of realisation r runs on the same track, the
                # base case's seed + r (a before/after comparison keeps its realisation)
                realisation = dp.position[-1] if s.realisations > 1 else 0
                seed = design.point_seed(s.seed, index) if s.seeds == "per_point" else \
                    int(base["irregularity"]["seed"]) + realisation
                data = set_field(data, SEED_FIELD, seed, where)
                touched.append(SEED_FIELD)
            try:
                case = self.base.override(changes_for(data, touched))
                vehicle_text = json.dumps(case.vehicle.model_dump(mode="json"), sort_keys=True)
                if vehicle_text not in vehicles_checked:
                    case.vehicle_parameters()
                    vehicles_checked.add(vehicle_text)
            except ModelError as err:
                raise ModelError(f"{where}: {err}") from None
            seed = case.irregularity.seed if case.irregularity is not None and case.irregularity.spectrum else None
            out.append(Point(index, dict(dp.values), dp.position, seed, case, case.to_text()))
        self._points = out
        return out


def _describe(values: dict) -> str:
    parts = []
    for k, v in values.items():
        parts.append(f"{k} = {short_repr(v, 40)}")
    return ", ".join(parts)


def _base_case(base: str, folder, where: str) -> Case:
    if base == "flagship":
        return flagship_case()
    path = Path(base)
    if not path.is_absolute() and folder is not None:
        path = Path(folder) / path
    if not path.exists():
        raise ModelError(f"invalid sweep {where}: field 'base' = {short_repr(base)}: no such case file: "
                         "expected 'flagship' or "
                         "a case file (relative to the sweep file)")
    return Case.from_file(path)


def _problem(e: dict) -> str:
    from raildyn.vehicle.parameters import field_path

    value = short_repr(e.get("input"))
    loc = field_path(e["loc"])[1:]
    return f"field '{loc}' = {value}: {e['msg']}" if loc else f"{e['msg']}"
