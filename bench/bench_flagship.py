"""Benchmark of the flagship case (issue 6 item 5), the case shipped as
``raildyn/library/cases/flagship.yaml`` (what ``raildyn demo`` runs): the CRH3-type car of seed 004
with a flexible carbody (the built-in space frame) and seed 000's 8 t traction converter on 8
mounts, at 350 km/h over CRTS II slab track with the TB/T 3352 irregularity (seed 1), S1002 wheels
on 60E1 at 1:40, Hertz contact with Shen-Hedrick-Elkins creep, in a travelling window of six slabs.
Its standard channels (floor, bogie-frame and axle-box accelerations, Q and Y of every wheel, mount
forces, rail deflection and acceleration under the leading wheelset) stream to netCDF at the case's
output rate (2 kHz). Only the solver, the distance and optionally the number of carbody modes are
overridden here.

Prints one JSON object: wall time, CPU time, real-time factor (wall / simulated), steps/s,
coordinates, step, peak RSS (of the whole benchmark, and up to the end of the run before the
check loads its channels: ``peak_rss_run_mb``), the run's wall time by stage (``stages_s``: the evaluation's
kinematics, force elements, generalised forces and accelerations, the implicit solves, the rest
of the step, the sampling, the output, the rest; IntegratorSettings.profile) and a physical check: the sum of the wheel loads over the weight (mean
over the last half of the run; exit status 1 beyond 2 %) and the r.m.s. of the fluctuation of Q
about its mean.

    python3 bench/bench_flagship.py                          # 2 km (20.6 s), imex_newmark h = 1e-4 s
    python3 bench/bench_flagship.py --distance 200           # a shorter run
    python3 bench/bench_flagship.py --integrator zhai --step 1e-5 --distance 50   # the explicit reference
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

G = 9.81


def flagship(distance: float, integrator: str, step: float, modes: int | None = None, output_rate: float | None = None,
             gamma: float | None = None):
    """The shipped flagship case with the benchmark's solver, distance and (optionally) carbody
    modes, output rate and Newmark gamma (with beta = (gamma + 1/2)^2 / 4)."""
    from raildyn.case import flagship_case

    changes: dict = {"run": {"distance": distance}, "solver": {"method": integrator, "step": step}}
    if gamma is not None:
        changes["solver"].update(gamma=gamma, beta=(gamma + 0.5) ** 2 / 4.0)
    base = flagship_case()
    if base.irregularity is not None and base.irregularity.length < distance + 500.0:
        # one realisation over the whole run (the shipped case's covers 10 km)
        changes["irregularity"] = {"length": float(np.ceil((distance + 500.0) / 1000.0) * 1000.0)}
    if modes is not None:
        changes["vehicle"] = {"overrides": {"carbody": {"modes": "frame" if modes else "rigid", "num_modes": modes}}}
    if output_rate is not None:
        changes["outputs"] = {"rate": output_rate}
    return flagship_case().override(changes)


def weight(p) -> float:
    """The car's weight [N]: carbody, frames, wheelsets, axle boxes and equipment."""
    m = p.carbody.mass + 2 * p.bogie.mass + 4 * p.wheelset.mass + sum(e.mass for e in p.equipment)
    if p.axle_box is not None:
        m += 8 * p.axle_box.mass
    return m * G


def stages(statistics: dict, wall: float) -> dict:
    """The run's wall time by stage [s] (IntegratorSettings.profile): the evaluation's four stages
    and the implicit solves inside the integrator, the rest of its step (predictor, update,
    divergence check, window shifts), the sensors' sampling, the output (the chunks handed to
    Python and written to netCDF) and what is left (the run's set-up in C++ and Python)."""
    get = lambda key: float(statistics.get(key, 0.0))  # noqa: E731
    evaluation = ("kinematics", "force_elements", "generalized_forces", "accelerations")
    out = {name: get(f"seconds_{name}") for name in evaluation}
    out["implicit_solves"] = get("seconds_implicit_solves")
    out["step_other"] = get("seconds_integration") - sum(out.values())
    out["sampling"] = get("seconds_sampling")
    out["output"] = get("seconds_output")
    out["rest"] = wall - get("seconds_integration") - out["sampling"] - out["output"]
    return {k: round(v, 3) for k, v in out.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--distance", type=float, default=2000.0, help="travel [m] (default 2 km)")
    ap.add_argument("--modes", type=int, default=None, help="carbody frame modes (default: the case's 10; 0: rigid)")
    ap.add_argument("--integrator", default="imex_newmark")
    ap.add_argument("--step", type=float, default=1e-4, help="[s]")
    ap.add_argument("--output-rate", type=float, default=None, help="[Hz] (default: the case's 2 kHz)")
    ap.add_argument("--gamma", type=float, default=None,
                    help="Newmark gamma, with beta = (gamma + 1/2)^2 / 4 (default: the case's 1/2)")
    ap.add_argument("--keep", type=Path, default=None, help="write the results here (default: a temporary file)")
    a = ap.parse_args()
    import raildyn as rd

    case = flagship(a.distance, a.integrator, a.step, a.modes, a.output_rate, a.gamma)
    t0 = time.perf_counter()
    built = case.build()
    setup_s = time.perf_counter() - t0
    t_end = a.distance / case.run.speed
    with tempfile.TemporaryDirectory() as tmp:
        path = a.keep or Path(tmp) / "flagship.nc"
        cpu0 = time.process_time()
        # what raildyn.case.run_case does, timed without the build
        integrator = case.integrator().model_copy(update={"profile": True})
        r = rd.simulate(built.model, t_end, built.sensors, integrator=integrator, output_rate=case.outputs.rate,
                        initial_state=built.start, path=path, window=built.window)
        cpu_s = time.process_time() - cpu0
        run_rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # before the check's arrays
        ds = r.dataset
        q_names = [n for n in ds.data_vars if n.endswith(".Q")]
        # channel by channel (a 100 km run has 2 million samples per channel)
        total, squares, count, largest = 0.0, 0.0, 0, -np.inf
        for name in q_names:
            q = ds[name].values
            late = q[q.size // 2:]
            total = total + late
            squares += float(((late - late.mean()) ** 2).sum())
            count += late.size
            largest = max(largest, float(q.max()))
        answer = {"sum_Q_over_weight": round(float(np.mean(total) / weight(case.vehicle_parameters())), 5),
                  "rms_Q_fluctuation_n": round(float(np.sqrt(squares / count)), 2),
                  "max_Q_n": round(largest, 1)}
        channels = len(ds.data_vars)
        ds.close()
    steps = round(t_end / a.step)
    out = {"benchmark": "flagship", "case": case.name, "distance_m": a.distance, "speed_m_s": case.run.speed,
           "simulated_s": round(t_end, 4), "integrator": a.integrator, "step_s": a.step,
           "gamma": case.integrator().gamma,
           "carbody_modes": case.vehicle_parameters().carbody.num_modes,
           "irregularity": case.irregularity.spectrum if case.irregularity else None,
           "coordinates": built.model.num_coordinates, "internal_states": built.model.num_internal_states,
           "channels": channels, "output_rate_hz": case.outputs.rate, "setup_s": round(setup_s, 2),
           "wall_s": round(r.wall_seconds, 3), "cpu_s": round(cpu_s, 3),
           "real_time_factor": round(r.real_time_factor, 3), "steps_per_s": round(steps / r.wall_seconds),
           "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
           "peak_rss_run_mb": round(run_rss_mb, 1),
           "window_shifts": r.statistics.get("track_shifts", 0),
           "stages_s": stages(r.statistics, r.wall_seconds), **answer}
    print(json.dumps(out))
    if not abs(answer["sum_Q_over_weight"] - 1.0) < 0.02:
        print("answer check failed: the wheel loads do not carry the weight", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
