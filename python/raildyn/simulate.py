"""Running a model in time: ``raildyn.simulate``."""

from __future__ import annotations

import inspect
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from raildyn import _core
from raildyn._arguments import checked
from raildyn.errors import DivergenceError, ModelError
from raildyn.model import Model, State
from raildyn.results import MemorySink, NetCDFSink, check_output_path
from raildyn.sensors import Sensor

if TYPE_CHECKING:  # xarray (with pandas) is imported where a dataset is made, not with raildyn
    import xarray as xr

ProgressCallback = Callable[[float, float, float], bool | None]
MAX_CHUNK_SIZE = 1_000_000  # samples per chunk: bounds the buffer a run allocates


class IntegratorSettings(BaseModel):
    """Integrator and its options (see ``docs/engine.md`` for each method's equations)."""

    # no NaN or infinite setting (but an infinite divergence_limit): the core would refuse it
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    method: Literal["zhai", "imex_newmark", "newmark", "generalized_alpha", "arkode", "cvode"] = "zhai"
    step: float = Field(1e-4, ge=0.0, description="fixed step, or initial step of adaptive methods [s]")
    psi: float = Field(0.5, ge=0.0, le=1.0, description="Zhai psi")
    phi: float = Field(0.5, ge=0.0, le=1.0, description="Zhai phi")
    beta: float = Field(0.25, description="Newmark beta (newmark, imex_newmark)")
    gamma: float = Field(0.5, description="Newmark gamma (newmark, imex_newmark)")
    implicit_track: bool = Field(True, description="imex_newmark: the linear track implicit (rails, sleepers, "
                                 "ballast, slabs, with their pads', supports' and mortar's own terms); false: the "
                                 "rails' own stiffness and damping only")
    implicit_contacts: bool = Field(True, description="imex_newmark: a contact on a flexible rail implicit on both "
                                    "sides (the wheelset or wheel solved with the rails through the contact's "
                                    "tangent); false: the rail's side only")
    implicit_stiff_couplings: bool = Field(True, description="imex_newmark: explicit bodies joined by linear "
                                           "couplings stiff at the step (a wheelset and its axle boxes on their "
                                           "bearings) solved as one implicit group; false: explicit")
    sequential_blocks: bool = Field(True, description="imex_newmark: the implicit blocks solved in sequence (slabs "
                                    "and stiff groups, then the rails), each with its linear couplings to those "
                                    "solved before it at the step's end (block Gauss-Seidel); false: every coupling "
                                    "between blocks at the predictor (block Jacobi, conditionally stable)")
    step_accelerations: bool = Field(True, description="imex_newmark: the acceleration channels read the step's own "
                                     "accelerations a_{n+1} (the implicit blocks' from their solve, the explicit "
                                     "coordinates' M^-1 f at the predictor; no evaluation per sample); false: a whole "
                                     "evaluation of the model at each sampled state")
    rho_infinity: float = Field(0.8, ge=0.0, le=1.0, description="generalised-alpha spectral radius")
    max_newton_iterations: int = Field(8, ge=1)
    newton_rtol: float = Field(1e-8, gt=0.0)
    newton_atol: float = Field(1e-12, gt=0.0)
    rtol: float = Field(1e-6, gt=0.0)
    atol: float = Field(1e-9, gt=0.0)
    max_step: float = Field(0.0, ge=0.0)
    max_num_steps: int = Field(500000, ge=1)
    linear_solver: Literal["dense", "sparse"] = "dense"
    order: int = Field(0, ge=0)
    fixed_step: bool = False
    profile: bool = Field(False, description="wall time per stage (kinematics, force elements, generalised forces, "
                          "accelerations, implicit solves, sampling, output) in the statistics as seconds_*")
    divergence_limit: float = Field(1e4, gt=0.0, allow_inf_nan=True,
                                    description="a |coordinate| or |velocity| beyond it stops the run as diverged "
                                    "[m, rad, m/s, rad/s]; inf: only non-finite values")

    @model_validator(mode="after")
    def _fixed_step(self):
        if self.is_fixed_step and not self.step > 0.0:
            raise ValueError(f"step = {self.step!r} s: expected a fixed step > 0 s for method '{self.method}'")
        return self

    @classmethod
    def problems(cls, data: dict, where: str = "integrator") -> list[str]:
        """What is wrong with the settings `data` (empty when they are valid), each naming the
        field ``<where>.<name>``, its value and what was expected: the check of :meth:`parse`,
        also run on a case's ``solver`` when the case is read."""
        from raildyn.files import short_repr

        if not isinstance(data, dict):
            return [f"{where} = {short_repr(data)}: expected a mapping of integrator settings"]
        try:
            cls(**data)
        except ValidationError as err:
            return [f"{where}{''.join(f'.{p}' for p in e['loc'])} = {short_repr(e.get('input'))}: {e['msg']}"
                    if e["loc"] else f"{where}.{e['msg'].removeprefix('Value error, ')}" for e in err.errors()]
        except TypeError:  # keys that are not names
            return [f"{where} = {short_repr(data)}: expected settings named by text keys"]
        return []

    @classmethod
    def parse(cls, value: IntegratorSettings | str | dict | None) -> IntegratorSettings:
        if value is None:
            return cls()
        if isinstance(value, cls):
            return value
        data = {"method": value} if isinstance(value, str) else value
        problems = cls.problems(data)
        if problems:
            raise ModelError(f"invalid integrator settings: {'; '.join(problems)}")
        return cls(**data)

    @property
    def is_fixed_step(self) -> bool:
        return self.method in ("zhai", "imex_newmark", "newmark", "generalized_alpha") or (self.method == "arkode" and self.fixed_step)

    def to_core(self) -> _core.IntegratorOptions:
        options = _core.IntegratorOptions()
        for key, value in self.model_dump().items():
            setattr(options, key, value)
        return options


class _InterruptFlag:
    """Ctrl-C (SIGINT) during a run, as a flag: while the run is in the C++ loop, Python's own
    handler would raise KeyboardInterrupt inside whatever Python code runs next, a chunk
    callback or a library's (netCDF, HDF5), where it can be lost; this handler only records
    it, the loop stops at its next progress check (every `progress_interval` wall seconds) and
    :func:`simulate` raises KeyboardInterrupt after closing the file. Installed only in the main
    thread and only over Python's default handler (a sweep's workers ignore SIGINT and keep
    doing so)."""

    def __init__(self):
        self.raised = False
        self._previous = None

    def _handler(self, signum, frame) -> None:
        self.raised = True

    def __enter__(self) -> _InterruptFlag:
        import signal
        import threading

        if threading.current_thread() is threading.main_thread() and \
                signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            self._previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        import signal

        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)


@dataclass
class Result:
    """A finished run: the dataset (lazy from the file when one was written), the run status,
    the solver statistics and the final state."""

    dataset: xr.Dataset
    status: str
    statistics: dict[str, float]
    wall_seconds: float
    final_state: State
    path: Path | None = None
    attributes: dict = field(default_factory=dict)

    @property
    def real_time_factor(self) -> float:
        """Wall time / simulated time (below 1: faster than real time)."""
        t = self.dataset["time"].values
        span = float(t[-1] - t[0]) if t.size > 1 else 0.0
        return self.wall_seconds / span if span > 0 else float("inf")


def simulate(model: Model, t_end: float, sensors: Sequence[Sensor], **options) -> Result:
    """Integrates `model` from `initial_state` (default: the reference state at t = 0) to `t_end`.

    Sensors are sampled at `output_rate` [Hz] (default: 1 kHz, or the step rate of a fixed-step
    integrator if lower). With `path`, samples are streamed to a netCDF4 file in chunks of
    `chunk_size` (memory stays bounded for any run length) and the returned dataset reads that file
    lazily; without it they are kept in memory. `window` (from :func:`raildyn.track.travelling_window`)
    lets the track section travel with the loads, so any run length costs the same per step.
    `model_attributes` go into the file's group ``model`` beside ``description`` (e.g. the carbody
    frame's tuning report, ``carbody_frame_tuning``). The folder of `path` must exist unless
    `create_folders` (then it is made with its parents). `progress(t_sim, t_end, wall_seconds)` is
    called about every `progress_interval` wall seconds; returning False stops the run cleanly
    (status ``stopped``); an exception it raises stops the run too and is raised again after the
    file is closed with status ``failed`` and a message naming the callback.

    Raises :class:`raildyn.DivergenceError` (with ``time``, ``component``, ``state`` and ``hint``)
    when the state becomes non-finite or runs away (beyond the integrator's ``divergence_limit``),
    or a step takes a component out of its range (a wheelset beyond its contact table), after
    closing the file with ``status = "diverged"``, ``t_reached`` (the last sample written),
    ``failure_time``, ``failure_component``, ``failure_hint`` and ``failure_state``. A
    :class:`raildyn.ModelError` means invalid input, found before the first step (an argument of
    the wrong type names the argument and what was expected). Ctrl-C closes the file with status
    ``interrupted``, ``t_reached`` and ``samples`` and raises KeyboardInterrupt. Every closed file
    has ``samples`` and ``t_reached`` (the start time when no sample was written).
    """
    initial_state = options.get("initial_state")
    start_time = (initial_state if initial_state is not None else model.state()).time
    if not (np.isfinite(t_end) and t_end > start_time):
        raise ModelError(f"simulate: argument 't_end' = {t_end!r} is invalid: expected a finite end time after the "
                         f"start, t > {start_time:g} s (raildyn.sample gives the sensors at one state)")
    return _simulate(model, t_end, sensors, **options)


@checked
def sample(model: Model, sensors: Sequence[Sensor], *, initial_state: State | None = None, **options) -> Result:
    """The sensors at one state, `initial_state` (default: the reference state): a Result of one
    sample at its time, e.g. the static wheel loads of an equilibrium, ``sample(model,
    [sensors.force("contact_1_right", "Q")], initial_state=rd.equilibrium(model)).dataset``
    (what ``simulate`` with t_end at the start gave; it now refuses a run of no duration).
    `options` are :func:`simulate`'s (``path``, ``attributes``, ...)."""
    time = (initial_state if initial_state is not None else model.state()).time
    return _simulate(model, time, sensors, initial_state=initial_state, **options)


@checked
def _simulate(
    model: Model,
    t_end: float,
    sensors: Sequence[Sensor],
    *,
    integrator: IntegratorSettings | str | dict | None = None,
    output_rate: float | None = None,
    initial_state: State | None = None,
    path: str | Path | None = None,
    chunk_size: int = 16384,
    progress: ProgressCallback | None = None,
    progress_interval: float = 0.5,
    attributes: dict | None = None,
    window=None,
    model_attributes: dict | None = None,
    create_folders: bool = False,
) -> Result:
    """:func:`simulate` without its check that the run has a duration (:func:`sample` runs none)."""
    settings = IntegratorSettings.parse(integrator)
    start_time = (initial_state if initial_state is not None else model.state()).time
    if path is not None:
        path = check_output_path(path, create_folders)
    if not (1 <= int(chunk_size) <= MAX_CHUNK_SIZE):
        raise ModelError(f"simulate: field 'chunk_size' = {chunk_size!r} is invalid: expected 1 to {MAX_CHUNK_SIZE} samples")
    if not sensors:
        raise ModelError("simulate: field 'sensors' is empty: expected at least one sensor")
    state = initial_state if initial_state is not None else model.state()
    if state.model is not model:
        raise ModelError("simulate: field 'initial_state' belongs to another model")
    if output_rate is None:
        output_rate = min(1000.0, 1.0 / settings.step) if settings.is_fixed_step and settings.step > 0 else 1000.0
    if not (np.isfinite(output_rate) and output_rate > 0):
        raise ModelError(f"simulate: field 'output_rate' = {output_rate!r} is invalid: expected a rate > 0 Hz")
    run = _core.RunOptions()
    run.t_end = float(t_end)
    run.output_interval = 1.0 / float(output_rate)
    run.chunk_size = int(chunk_size)
    run.progress_interval = float(progress_interval)
    core_window = window.to_core() if window is not None else _core.TrackWindow()
    sim = _core.Simulation(model.core, settings.to_core(), [s.to_core() for s in sensors], run, core_window)

    from raildyn import __version__

    attrs = {
        "raildyn_version": __version__,
        "integrator": settings.method,
        "integrator_settings": settings.model_dump(),
        "output_rate": float(output_rate),
        "t_end": float(t_end),
        "model": model.describe(max_items=0),  # the counts; the whole description in the file's group "model"
        **(attributes or {}),
    }
    channels = sim.channels
    core_state = state.to_core()
    sink = NetCDFSink(path, channels, attrs, chunk_size, groups={"model": {"description": model.describe(), **(model_attributes or {})}}) \
        if path is not None else MemorySink(channels, attrs)

    def on_chunk(times: np.ndarray, values: np.ndarray) -> None:
        sink.write(times, values)

    def written() -> dict:
        return {"samples": sink.samples, "t_reached": sink.last_time if sink.last_time is not None else start_time}

    callback_failure: list[BaseException] = []
    try:
        with _InterruptFlag() as interrupt:
            def on_progress(t_sim: float, t_end_: float, wall: float) -> bool:
                if interrupt.raised:
                    return False  # the loop stops here; KeyboardInterrupt is raised below
                try:
                    answer = progress(t_sim, t_end_, wall) if progress is not None else None
                except Exception as err:  # the caller's callback: the run stops, the error is raised again below
                    callback_failure.append(err)
                    return False
                return answer is None or bool(answer)

            summary = sim.run(core_state, on_chunk, on_progress)
        if callback_failure:
            raise callback_failure[0]
        if interrupt.raised and summary.status != "completed":
            raise KeyboardInterrupt
    except DivergenceError as err:
        sink.close({"status": "diverged", "message": str(err), "failure_time": err.time,
                    "failure_component": err.component or "", "failure_hint": getattr(err, "hint", ""),
                    "failure_state": dict(getattr(err, "state", {})), **written()})
        raise
    except KeyboardInterrupt:
        sink.close({"status": "interrupted", "message": "stopped by the user (interrupt)", **written()})
        raise
    except BaseException as err:
        message = str(err)
        if callback_failure and err is callback_failure[0]:
            message = f"the progress callback raised {type(err).__name__}: {err}"
        sink.close({"status": "failed", "message": message, **written()})
        raise
    statistics = {k: float(v) for k, v in summary.statistics.items()}
    final = {"status": summary.status, "message": "", "wall_seconds": summary.wall_seconds,
             "samples": summary.samples, "t_reached": summary.t_reached,
             **{f"solver_{k}": v for k, v in statistics.items()}}
    sink.close(final)
    if isinstance(sink, NetCDFSink):
        from raildyn.results import open_results

        dataset = open_results(sink.path)
        out_path = sink.path
    else:
        dataset = sink.dataset()
        out_path = None
    return Result(dataset=dataset, status=summary.status, statistics=statistics, wall_seconds=summary.wall_seconds,
                  final_state=State.from_core(model, core_state), path=out_path, attributes=final)


# simulate's keyword arguments are _simulate's: one list of names, types and defaults, shown as
# simulate's signature and checked against their annotations at each call
simulate.__signature__ = inspect.signature(_simulate)
simulate.__annotations__ = dict(_simulate.__wrapped__.__annotations__)
simulate = checked(simulate)
