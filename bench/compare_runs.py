"""Compare flagship runs channel by channel against a reference run (docs/track.md, "Performance"):
the results files of `bench/bench_flagship.py --keep FILE`, the reference first. Per run it prints
one JSON object:

- `q`: over the 8 treads' Q channels (not the second points'), the mean relative difference of the
  r.m.s. fluctuation from the reference's, for all frequencies and low-passed at 200 and 80 Hz
  (4th-order Butterworth, forwards and backwards), and the waveform's r.m.s. difference over the
  reference's r.m.s. (`waveform`);
- `channels`: the relative difference of the r.m.s. of each acceleration, mount-force and Y
  channel the two files share;
- `second_points_loaded`: the share of samples in which the second contact points carry load
  (over 1 N), and the reference's;
- all over the run from 0.1 of its length, the reference read at the run's sample times (linear
  interpolation where the output rates differ).

    python3 bench/bench_flagship.py --distance 1000 --output-rate 1000 --keep ref.nc
    python3 bench/bench_flagship.py --distance 1000 --output-rate 1000 --step 1e-3 --gamma 0.51 --keep fast.nc
    python3 bench/compare_runs.py ref.nc fast.nc
"""

from __future__ import annotations

import argparse
import json

import numpy as np
import xarray as xr
from scipy import signal


def lowpass(x: np.ndarray, band: float | None, rate: float) -> np.ndarray:
    if band is None:
        return x
    return signal.sosfiltfilt(signal.butter(4, band, fs=rate, output="sos"), x)


def compare(reference: xr.Dataset, run: xr.Dataset) -> dict:
    t_ref, t = reference["time"].values, run["time"].values
    rate_ref, rate = 1.0 / (t_ref[1] - t_ref[0]), 1.0 / (t[1] - t[0])
    start = len(t) // 10

    def pair(name: str, band: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        x = np.interp(t, t_ref, lowpass(reference[name].values, band, rate_ref))
        return x[start:], lowpass(run[name].values, band, rate)[start:]

    treads = [n for n in run.data_vars if n.endswith(".Q") and "second" not in n and n in reference.data_vars]
    q = {}
    for label, band in (("all", None), ("below_200_hz", 200.0), ("below_80_hz", 80.0)):
        rms, waveform = [], []
        for name in treads:
            x, y = pair(name, band)
            rms.append(np.std(y) / np.std(x) - 1.0)
            waveform.append(np.sqrt(np.mean((x - y) ** 2)) / np.std(x))
        q[label] = {"rms": round(float(np.mean(rms)), 5), "waveform": round(float(np.mean(waveform)), 4)}
    channels = {}
    for name in run.data_vars:
        if name in reference.data_vars and (".acc" in name or "mount" in name or name.endswith(".Y")) \
                and "second" not in name:
            x, y = pair(name)
            if np.std(x) > 0.0:
                channels[name] = round(float(np.std(y) / np.std(x) - 1.0), 5)

    def loaded(ds: xr.Dataset) -> float:
        names = [n for n in ds.data_vars if n.endswith("_second.Q")]
        return round(float(np.mean([np.mean(ds[n].values > 1.0) for n in names])), 4) if names else 0.0

    return {"q": q, "channels": channels,
            "second_points_loaded": {"run": loaded(run), "reference": loaded(reference)}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("reference")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    reference = xr.open_dataset(a.reference)
    for path in a.runs:
        with xr.open_dataset(path) as run:
            print(json.dumps({"run": path, "reference": a.reference, **compare(reference, run)}))


if __name__ == "__main__":
    main()
