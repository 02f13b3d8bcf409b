"""Benchmark of the flexible track (issue 3): a 100 kN load moving over a UIC60 rail on
discrete fasteners or on ballasted track, in a travelling window, through raildyn.simulate
(Zhai, h = 1e-5 s, deflection under the load and the middle support's force at 1 kHz to netCDF).
Prints one JSON object.

    python3 bench/bench_track.py --track ballasted --window-spans 40 --distance 100
    python3 bench/bench_track.py --sweep                       # window length x track type
    python3 bench/bench_track.py --memory 1000,10000           # peak memory against distance [m]

Each measurement of --sweep and --memory runs in a fresh process (its own peak RSS).
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def one_run(track_type: str, window_spans: int, distance: float, speed: float, dt: float) -> dict:
    import numpy as np

    import raildyn as rd
    from raildyn import sensors, track

    b = rd.ModelBuilder(gravity=0.0)
    rail = track.add_rail(b, "rail", track.rail_section("UIC60"), spans=window_spans, spacing=0.6, elements_per_span=4)
    if track_type == "ballasted":
        layers = track.add_ballasted_supports(b, rail, track.BallastedSupport())
        support = layers["subgrade"][window_spans // 2]
    else:
        support = track.add_fasteners(b, rail, track.FastenerParameters(60e6, 50e3))[window_spans // 2]
    b.add_moving_marker("load_point", "rail", x0=-3.0, speed=speed)
    b.add_harmonic_force("load", "load_point", amplitude=(0, 0, 0), frequency=0.0, constant=(0, 0, 1e5))
    model = b.finalize()
    window = track.travelling_window(model, rail, "load_point")
    duration = distance / speed
    channels = [sensors.displacement("load_point", "z"), sensors.force(support, "fz")]
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        r = rd.simulate(model, duration, channels, integrator={"method": "zhai", "step": dt}, output_rate=1000.0,
                        path=Path(tmp) / "track.nc", window=window)
        wall = time.perf_counter() - t0
        w = r.dataset["load_point.dis_z"].values
        mean_deflection = float(np.mean(w[len(w) // 2:]))
        r.dataset.close()
    assert 3e-4 < mean_deflection < 3e-3, f"deflection {mean_deflection} m: the benchmark's answer is wrong"
    steps = duration / dt
    return {"benchmark": "track_moving_load", "track": track_type, "window_spans": window_spans,
            "window_m": window_spans * 0.6, "coordinates": model.num_coordinates, "distance_m": distance,
            "speed_m_s": speed, "dt": dt, "wall_s": wall, "steps_per_s": steps / wall,
            "real_time_factor": wall / duration, "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "track_shifts": r.statistics["track_shifts"], "mean_deflection_m": mean_deflection}


def in_subprocess(*args: str) -> dict:
    out = subprocess.run([sys.executable, __file__, *args], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--track", choices=["fastened", "ballasted"], default="ballasted")
    p.add_argument("--window-spans", type=int, default=40)
    p.add_argument("--distance", type=float, default=100.0, help="travel [m]")
    p.add_argument("--speed", type=float, default=97.22, help="[m/s] (350 km/h)")
    p.add_argument("--dt", type=float, default=1e-5)
    p.add_argument("--sweep", action="store_true")
    p.add_argument("--memory", default="", help="comma-separated distances [m]")
    a = p.parse_args()
    if a.sweep:
        runs = [in_subprocess("--track", t, "--window-spans", str(n), "--distance", "50")
                for t in ("fastened", "ballasted") for n in (40, 80, 160)]
        print(json.dumps({"benchmark": "track_window_sweep", "runs": runs}))
    elif a.memory:
        runs = [in_subprocess("--track", a.track, "--distance", d) for d in a.memory.split(",")]
        print(json.dumps({"benchmark": "track_memory_vs_distance", "runs": runs,
                          "peak_rss_growth": runs[-1]["peak_rss_mb"] / runs[0]["peak_rss_mb"]}))
    else:
        print(json.dumps(one_run(a.track, a.window_spans, a.distance, a.speed, a.dt)))


if __name__ == "__main__":
    main()
