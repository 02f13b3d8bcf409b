"""A 100 kN wheel load at 350 km/h over UIC60 rail, on direct fastening, on Zhai's ballasted
track and on CRTS II-type slab track, each in a travelling window (24 m; four 6.5 m slabs):
deflection under the load, the force in the fastener or pad under the window centre, and the point
receptance of the three tracks.

    python3 examples/track_moving_load.py [--distance 60] [--out track_moving_load.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import raildyn as rd
from raildyn import sensors, track

SPEED = 350 / 3.6  # m/s
LOAD = 1e5  # N


def build(kind: str, moving_load: bool = True):
    """The track, its loaded rail, the support element under the window centre and the window's
    arguments (period in spans, shifted support bodies)."""
    b = rd.ModelBuilder(gravity=0.0)
    section = track.rail_section("UIC60")
    period, bodies = 1, []
    if kind == "slab":
        st = track.add_slab_track(b, "track", section, slabs=4, elements_per_span=4)
        rail, support = st.rails[0], st.fasteners["left_rail"][20]
        period, bodies = st.period_spans, [("track_slab", 1)]
    else:
        rail = track.add_rail(b, "rail", section, spans=40, spacing=0.6, elements_per_span=4)
        if kind == "ballasted":
            support = track.add_ballasted_supports(b, rail, track.BallastedSupport())["pad"][20]
        else:
            support = track.add_fasteners(b, rail, track.FastenerParameters(60e6, 50e3))[20]
    if moving_load:
        track.add_rail_point(b, "wheel", rail, x0=-3.0, speed=SPEED)
        b.add_constant_force("wheel_load", "wheel", (0, 0, LOAD))
    return b.finalize(), (rail, support, period, bodies)


def main(out: Path, distance: float = 60.0) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)
    summary = {}
    for kind in ("fastened", "ballasted", "slab"):
        model, (rail, support, period, bodies) = build(kind)
        window = track.travelling_window(model, rail, "wheel", period_spans=period, bodies=bodies)
        r = rd.simulate(model, distance / SPEED, [sensors.displacement("wheel", "z"), sensors.force(support, "fz")],
                        integrator={"method": "zhai", "step": 1e-5}, output_rate=5000.0, window=window)
        ds = r.dataset
        t = ds["time"].values
        axes[0].plot(t * SPEED, 1e3 * ds["wheel.dis_z"].values, label=kind)
        axes[1].plot(t * SPEED, ds[f"{support}.fz"].values / 1e3, label=kind)
        freqs = np.linspace(20, 1500, 741)
        still, (still_rail, *_) = build(kind, moving_load=False)  # linearisation needs fixed markers
        mid_span = 0.0 if kind == "slab" else 0.3  # slab fasteners at +-0.325 m, the others at 0 and 0.6 m
        x = track.receptance(still, still_rail, mid_span, [mid_span], freqs)[:, 0]
        axes[2].semilogy(freqs, np.abs(x), label=kind)
        late = t > 0.5 * t[-1]
        summary[kind] = {"mean_deflection_mm": float(1e3 * ds["wheel.dis_z"].values[late].mean()),
                         "window_shifts": r.statistics["track_shifts"], "real_time_factor": r.real_time_factor}
    axes[0].set(xlabel="distance travelled [m]", ylabel="deflection under the load [mm]",
                title="100 kN at 350 km/h, travelling window")
    axes[1].set(xlabel="distance travelled [m]", ylabel="force [kN]",
                title="support at the window centre (moves with the load)")
    axes[2].set(xlabel="frequency [Hz]", ylabel="|receptance| [m/N]", title="point receptance, mid-span")
    for ax in axes:
        ax.legend()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return summary


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--distance", type=float, default=60.0)
    parser.add_argument("--out", type=Path, default=Path("track_moving_load.png"))
    args = parser.parse_args()
    print(main(args.out, args.distance))
