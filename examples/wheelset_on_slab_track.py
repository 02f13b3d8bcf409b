"""A loaded S1002 wheelset through the wheel-rail contact element at 300 km/h over CRTS II slab
track (two UIC60 rails on slabs and CA mortar) in a travelling window of four slabs, against the
same wheelset on rigid track: wheel loads Q, the rail deflection under the wheel, and the CA
mortar force under the slab the wheelset is on (issues 3 and 4).

    python3 examples/wheelset_on_slab_track.py [--distance 30] [--out wheelset_on_slab_track.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import raildyn as rd
from raildyn import contact, sensors, track
from raildyn.contact import geometry

SPEED = 300 / 3.6  # m/s
CAR_LOAD = 6.0e4   # N on the axle: a quarter of a 24 t car body and bogie share (assumed)


def build(kind: str):
    """The wheelset on `kind` ("slab" or "rigid") track; returns the model, the window (or None)
    and the channels."""
    setup = geometry.WheelsetOnTrack(contact.s1002(), contact.inclined(contact.rail_60e1(), 1 / 40))
    table = contact.contact_table(setup, np.linspace(-0.008, 0.008, 81))
    b = rd.ModelBuilder(gravity=9.81)
    window, channels = None, []
    if kind == "slab":
        st = track.add_slab_track(b, "track", track.rail_section("UIC60"), slabs=4, elements_per_span=4)
        left, right = st.rails
        channels.append(sensors.force(st.mortar[2][10], "fz"))
    else:
        left, right = track.rigid_rails()
    b.add_rigid_body("ws", mass=1813.0, inertia=(1120.0, 112.0, 1120.0), dofs=["y", "z", "roll", "yaw", "pitch"])
    b.add_marker("axle", "ws")
    b.add_constant_force("car", "axle", (0, 0, CAR_LOAD))
    for side, rail in (("right", right), ("left", left)):
        track.add_rail_point(b, f"rail_{side}", rail, -0.1, SPEED)
    contact.add_wheelset_contacts(b, "contact", "axle", ("rail_right", "rail_left"), setup, table, SPEED)
    model = b.finalize()
    if kind == "slab":
        window = track.travelling_window(model, st.rails, "rail_right", period_spans=st.period_spans,
                                         bodies=[("track_slab", 1)])
    # each wheel's load is its two contacts' (the tread's and the flange root's, which share it on
    # S1002 / 60E1 1:40 near the centre)
    channels += [sensors.force(f"contact_{side}{point}", "Q") for side in ("right", "left") for point in ("", "_second")]
    channels += [sensors.displacement("rail_right", "z"), sensors.coordinate("ws.y")]
    # start where the static wheel load compresses the Hertz contacts (the track then settles
    # under it in the first metres: plotted from 1 m on)
    start = model.state()
    start["ws.z"] = contact.seated_drop(setup, table, 0.5 * (1813.0 * 9.81 + CAR_LOAD))
    return model, window, channels, start


def main(out: Path, distance: float = 30.0) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)
    summary = {}
    for kind in ("rigid", "slab"):
        model, window, channels, start = build(kind)
        r = rd.simulate(model, distance / SPEED, channels, integrator={"method": "zhai", "step": 1e-5},
                        output_rate=5000.0, window=window, initial_state=start)
        ds = r.dataset
        x = ds["time"].values * SPEED
        late = x > 0.5 * x[-1]
        shown = x >= 1.0
        q = ds["contact_right.Q"].values + ds["contact_right_second.Q"].values
        axes[0].plot(x[shown], q[shown] / 1e3, label=kind)
        axes[1].plot(x[shown], 1e3 * ds["rail_right.dis_z"].values[shown], label=kind)
        summary[kind] = {"mean_Q_kN": float(q[late].mean() / 1e3), "std_Q_kN": float(q[late].std() / 1e3),
                         "mean_rail_deflection_mm": float(1e3 * ds["rail_right.dis_z"].values[late].mean()),
                         "real_time_factor": r.real_time_factor}
        if kind == "slab":
            mortar = [v for v in ds.data_vars if "mortar" in v][0]
            axes[2].plot(x[shown], ds[mortar].values[shown] / 1e3, label=mortar)
            summary[kind]["window_shifts"] = r.statistics["track_shifts"]
    axes[0].set(xlabel="distance [m]", ylabel="Q, right wheel [kN]", title="wheel load at 300 km/h")
    axes[1].set(xlabel="distance [m]", ylabel="rail deflection under the wheel [mm]", title="rail")
    axes[2].set(xlabel="distance [m]", ylabel="force [kN]", title="a CA mortar point (moves with the window)")
    for ax in axes:
        ax.legend()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return summary


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--distance", type=float, default=30.0)
    parser.add_argument("--out", type=Path, default=Path("wheelset_on_slab_track.png"))
    args = parser.parse_args()
    print(main(args.out, args.distance))
