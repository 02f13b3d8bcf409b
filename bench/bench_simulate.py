"""Benchmark of a whole run from Python: a chain of N masses through raildyn.simulate, streaming
its sensors to a netCDF file. Prints one JSON object (steps/s, real-time factor, peak memory).

    python3 bench/bench_simulate.py --masses 100000 --steps 2000
    python3 bench/bench_simulate.py --masses 1000 --flat-memory     # peak memory vs run length

Each measurement runs in a fresh process, so peak RSS belongs to that run alone. The result is
asserted while timed (the chain's energy must stay within 1e-3 of its start), so a fast wrong
answer does not count.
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


def one_run(masses: int, steps: int, dt: float, method: str) -> dict:
    import numpy as np

    import raildyn as rd
    from raildyn import samples, sensors

    model = samples.chain(masses, 100.0, 1.0e6)
    state = model.state()
    state[f"m{masses - 1}.z"] = 1e-3
    channels = [sensors.coordinate("m0.z"), sensors.coordinate(f"m{masses - 1}.z"), sensors.force("k0", "fz"),
                sensors.energy("kinetic"), sensors.energy("potential")]
    with tempfile.TemporaryDirectory() as tmp:
        # warm-up (first-touch allocations, module imports)
        rd.simulate(model, 10 * dt, channels, integrator={"method": method, "step": dt}, initial_state=state,
                    output_rate=1.0 / dt)
        t0 = time.perf_counter()
        result = rd.simulate(model, steps * dt, channels, integrator={"method": method, "step": dt},
                             initial_state=state, output_rate=1.0 / (10 * dt), path=Path(tmp) / "bench.nc")
        wall = time.perf_counter() - t0
        ds = result.dataset
        energy = ds["energy.kinetic"].values + ds["energy.potential"].values
        drift = float(np.max(np.abs(energy - energy[0])) / energy[0])
        ds.close()
    assert drift < 1e-3, f"energy drift {drift}: the benchmark's answer is wrong"
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return {"benchmark": "python_simulate_chain", "masses": masses, "method": method, "steps": steps, "dt": dt,
            "wall_s": wall, "steps_per_s": steps / wall, "real_time_factor": wall / (steps * dt),
            "peak_rss_mb": peak_mb, "energy_drift": drift, "samples_written": steps // 10 + 1}


def in_subprocess(masses: int, steps: int, dt: float, method: str) -> dict:
    out = subprocess.run([sys.executable, __file__, "--masses", str(masses), "--steps", str(steps), "--dt", str(dt),
                          "--method", method], check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--masses", type=int, default=1000)
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--dt", type=float, default=1e-5)
    p.add_argument("--method", default="zhai")
    p.add_argument("--flat-memory", action="store_true", help="peak memory at 1x, 10x and 100x the run length")
    a = p.parse_args()
    if a.flat_memory:
        runs = [in_subprocess(a.masses, a.steps * f, a.dt, a.method) for f in (1, 10, 100)]
        growth = runs[-1]["peak_rss_mb"] / runs[0]["peak_rss_mb"]
        print(json.dumps({"benchmark": "python_simulate_chain_flat_memory", "masses": a.masses, "runs": runs,
                          "peak_rss_growth_100x_length": growth}))
    else:
        print(json.dumps(one_run(a.masses, a.steps, a.dt, a.method)))


if __name__ == "__main__":
    main()
