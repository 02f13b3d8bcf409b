"""Running stability of the built-in cars (issue 14): for each car on its own wheels (S1002 at
its flange-back distance) on 60E1 1:40, rigid track, Shen-Hedrick-Elkins creep (mu = 0.3), the
least-damped lateral mode of the linearised car against speed (root locus), and the linear
critical speed where it loses its damping. Prints a Markdown table (docs/vehicle.md, "Running
stability of the built-in cars") and draws the loci.

    python3 examples/built_in_stability.py [--speeds 50:600:50] [--out built_in_stability.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import raildyn as rd
from raildyn import contact, track, vehicle
from raildyn.vehicle import stability
from raildyn.vehicle.assemble import contact_setup, static_equilibrium


def locus(name: str, speeds_km_h) -> list[tuple[float, float, float, str]]:
    """(speed [km/h], frequency [Hz], damping ratio, dominant body) of the least-damped lateral
    mode at each speed."""
    p = vehicle.load_vehicle(name)
    setup = contact_setup(p)
    table = contact.contact_table(setup, np.linspace(-0.012, 0.012, 241))
    out = []
    for v in speeds_km_h:
        b = rd.ModelBuilder()
        car = vehicle.add_vehicle(b, p, track.rigid_rails(), setup, table, speed=v / 3.6, two_point=False)
        model = b.finalize()
        m = stability.lateral_modes(model, static_equilibrium(model, car))[0]
        out.append((float(v), m.damped_frequency, m.damping_ratio, m.dominant))
    return out


def critical_speed(rows) -> float:
    """The speed [km/h] where the least damping ratio first crosses zero (linear between the
    rows), or inf if it stays positive."""
    for (v0, _, z0, _), (v1, _, z1, _) in zip(rows[:-1], rows[1:]):
        if z0 > 0 >= z1:
            return v0 + z0 * (v1 - v0) / (z0 - z1)
    return float("inf")


def main(out: Path, speeds_km_h) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = {name: locus(name, speeds_km_h) for name in vehicle.BUILT_IN}
    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    print("| car | V_max [km/h] | " + " | ".join(f"{v:g}" for v in speeds_km_h) + " | critical [km/h] |")
    print("|---|---|" + "---|" * len(speeds_km_h) + "---|")
    for name, rows in results.items():
        v_max = vehicle.load_vehicle(name).max_speed * 3.6
        cells = " | ".join(f"{z:+.3f} ({f:.2f} Hz)" for _, f, z, _ in rows)
        print(f"| {name} | {v_max:.0f} | {cells} | {critical_speed(rows):.0f} |")
        ax.plot([r[0] for r in rows], [r[2] for r in rows], "o-", label=name)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set(xlabel="speed [km/h]", ylabel="least damping ratio of the lateral modes", title="built-in cars")
    ax.legend()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return {name: {"critical_speed_km_h": critical_speed(rows), "rows": rows} for name, rows in results.items()}


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--speeds", default="50:600:50", help="start:stop:step [km/h]")
    parser.add_argument("--out", type=Path, default=Path("built_in_stability.png"))
    args = parser.parse_args()
    lo, hi, step = (float(v) for v in args.speeds.split(":"))
    main(args.out, np.arange(lo, hi + 1e-9, step))
