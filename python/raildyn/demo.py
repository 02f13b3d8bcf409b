"""The demonstration case (until the flagship case file of the main job exists): a vertical
model of a high-speed car on rigid track with a flexible carbody and suspended equipment.

Carbody: rigid bounce, roll and pitch plus its first vertical bending mode, 11.625 Hz (seed 002
Tab. 1), 2 % modal damping, as a free-free beam of 25 m (mode shape in closed form, mass-
normalised). Bogies and suspension: Manchester benchmark vehicle 1 (Iwnicki 1998, values in the
project's reference README). Equipment: 6400 kg (seed 002 Tab. 3) on four rubber mounts tuned
to 8 Hz vertical (seed 002 §3, the isolation optimum), with its cooling-fan excitation, 3200 N at
25 Hz (seed 002 §2), applied 0.3 m ahead of and 0.2 m beside its centre of gravity.
The run starts from static equilibrium under gravity.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from raildyn import analysis, sensors
from raildyn.model import InterfaceNodeSpec, ModalBodySpec, Model, ModelBuilder
from raildyn.simulate import Result, simulate

CARBODY_LENGTH = 25.0  # m
BENDING_FREQUENCY = 11.625  # Hz, seed 002 Tab. 1
HALF_BOGIE_DISTANCE = 9.5  # m
HALF_WHEELBASE = 1.28  # m
EQUIPMENT_MASS = 6400.0  # kg
EQUIPMENT_FREQUENCY = 8.0  # Hz
MOUNTS = [(1.2, 0.6), (1.2, -0.6), (-1.2, 0.6), (-1.2, -0.6)]  # (x, y) from the carbody centre, m


def free_free_bending_shape(x: np.ndarray, length: float, mass: float) -> tuple[np.ndarray, np.ndarray]:
    """First free-free bending mode of a uniform beam, mass-normalised (integral of rho A phi^2 = 1),
    and its slope, at positions x measured from the beam centre."""
    bl = 4.730040745
    beta = bl / length
    s = x + length / 2
    sigma = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    shape = np.cosh(beta * s) + np.cos(beta * s) - sigma * (np.sinh(beta * s) + np.sin(beta * s))
    slope = beta * (np.sinh(beta * s) - np.sin(beta * s) - sigma * (np.cosh(beta * s) + np.cos(beta * s)))
    return shape / np.sqrt(mass), slope / np.sqrt(mass)  # mean of shape^2 over the length is 1


def _node(name: str, x: float, y: float, z: float, mass: float) -> InterfaceNodeSpec:
    phi, dphi = free_free_bending_shape(np.array([x]), CARBODY_LENGTH, mass)
    shapes = np.zeros((6, 1))
    shapes[2, 0] = phi[0]      # vertical (z down)
    shapes[4, 0] = -dphi[0]    # pitch = -dz/dx
    return InterfaceNodeSpec(name, (x, y, z), shapes)


def build_demo_model() -> Model:
    carbody_mass = 32000.0
    b = ModelBuilder(gravity=9.81)
    nodes = [_node("floor_centre", 0.0, 0.0, 0.0, carbody_mass),
             _node("floor_front_bogie", HALF_BOGIE_DISTANCE, 0.0, 0.0, carbody_mass),
             _node("floor_rear_bogie", -HALF_BOGIE_DISTANCE, 0.0, 0.0, carbody_mass)]
    for side, y in (("left", -1.0), ("right", 1.0)):
        for end, x in (("front", HALF_BOGIE_DISTANCE), ("rear", -HALF_BOGIE_DISTANCE)):
            nodes.append(_node(f"secondary_{end}_{side}", x, y, 0.97, carbody_mass))
    for i, (x, y) in enumerate(MOUNTS):
        nodes.append(_node(f"mount_{i + 1}", x, y, 1.2, carbody_mass))
    b.add_modal_body(
        "carbody", mass=carbody_mass, inertia=(56800.0, 1.97e6, 1.97e6),
        modes=ModalBodySpec(frequencies=[BENDING_FREQUENCY], damping_ratios=[0.02], nodes=nodes,
                            mode_names=["first_vertical_bending"]),
        dofs=["z", "roll", "pitch"], position=(0.0, 0.0, -1.8),
    )
    for name in ("floor_centre", "floor_front_bogie", "floor_rear_bogie"):
        b.add_node_marker(f"carbody_{name}", "carbody", name)

    for end, xb in (("front", HALF_BOGIE_DISTANCE), ("rear", -HALF_BOGIE_DISTANCE)):
        bogie = f"bogie_{end}"
        b.add_rigid_body(bogie, mass=2615.0, inertia=(1722.0, 1476.0, 3067.0), dofs=["z", "roll", "pitch"],
                         position=(xb, 0.0, -0.6))
        for side, y in (("left", -1.0), ("right", 1.0)):
            b.add_node_marker(f"carbody_secondary_{end}_{side}", "carbody", f"secondary_{end}_{side}")
            b.add_marker(f"{bogie}_secondary_{side}", bogie, (0.0, y, -0.2275))
            b.add_spring_damper(f"secondary_{end}_{side}", f"{bogie}_secondary_{side}",
                                f"carbody_secondary_{end}_{side}", stiffness=(0, 0, 430e3), damping=(0, 0, 20e3))
            for axle, xa in (("leading", HALF_WHEELBASE), ("trailing", -HALF_WHEELBASE)):
                box = f"{bogie}_{axle}_{side}"
                b.add_ground_marker(f"axlebox_{end}_{axle}_{side}", (xb + xa, y, -0.46))
                b.add_marker(f"{box}_primary", bogie, (xa, y, 0.14))
                b.add_spring_damper(f"primary_{end}_{axle}_{side}", f"axlebox_{end}_{axle}_{side}", f"{box}_primary",
                                    stiffness=(0, 0, 1220e3), damping=(0, 0, 4e3))
        b.add_marker(f"{bogie}_centre", bogie)

    a, c, h = 3.0, 2.0, 0.8
    b.add_rigid_body("equipment", mass=EQUIPMENT_MASS,
                     inertia=(EQUIPMENT_MASS * (c * c + h * h) / 12, EQUIPMENT_MASS * (a * a + h * h) / 12,
                              EQUIPMENT_MASS * (a * a + c * c) / 12),
                     dofs=["z", "roll", "pitch"], position=(0.0, 0.0, -0.2))
    k_mount = EQUIPMENT_MASS * (2 * np.pi * EQUIPMENT_FREQUENCY) ** 2 / len(MOUNTS)
    c_mount = 2 * 0.05 * np.sqrt(k_mount * EQUIPMENT_MASS / len(MOUNTS))
    for i, (x, y) in enumerate(MOUNTS):
        b.add_node_marker(f"carbody_mount_{i + 1}", "carbody", f"mount_{i + 1}")
        b.add_marker(f"equipment_mount_{i + 1}", "equipment", (x, y, -0.4))
        b.add_spring_damper(f"mount_{i + 1}", f"carbody_mount_{i + 1}", f"equipment_mount_{i + 1}",
                            stiffness=(k_mount, k_mount / 3, k_mount), damping=(c_mount, c_mount, c_mount))
    b.add_marker("equipment_cg", "equipment")
    b.add_marker("equipment_fan", "equipment", (0.3, 0.2, 0.0))
    b.add_harmonic_force("fan", "equipment_fan", amplitude=(0.0, 0.0, 3200.0), frequency=25.0)
    return b.finalize()


DEMO_SENSORS = [
    sensors.acceleration("carbody_floor_centre", "z", "floor_centre.acc_z"),
    sensors.acceleration("carbody_floor_front_bogie", "z", "floor_front_bogie.acc_z"),
    sensors.acceleration("carbody_floor_rear_bogie", "z", "floor_rear_bogie.acc_z"),
    sensors.acceleration("equipment_cg", "z", "equipment.acc_z"),
    sensors.acceleration("bogie_front_centre", "z", "bogie_front.acc_z"),
    sensors.coordinate("carbody.first_vertical_bending", "carbody.bending"),
    *[sensors.force(f"mount_{i + 1}", "fz", f"mount_{i + 1}.fz") for i in range(len(MOUNTS))],
    sensors.force("secondary_front_left", "fz", "secondary_front_left.fz"),
]


def run_demo(out_dir: str | Path = "demo_results", duration: float = 4.0, progress=None) -> tuple[Result, Path]:
    """Runs the demonstration case; writes ``demo.nc`` and ``demo.png`` into `out_dir`."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = build_demo_model()
    preload = analysis.equilibrium(model)
    result = simulate(model, duration, DEMO_SENSORS, integrator={"method": "zhai", "step": 1e-4},
                      output_rate=1000.0, initial_state=preload, path=out / "demo.nc", progress=progress,
                      attributes={"case": "raildyn demo: flexible carbody with suspended equipment (seed 002)"})
    figure = plot_demo(result, model, out / "demo.png")
    return result, figure


def steady_mask(t: np.ndarray) -> np.ndarray:
    """Samples after the start-up transient: t >= 1 s, or the last three quarters of a short run."""
    return t >= min(1.0, 0.25 * float(t[-1]))


def plot_demo(result: Result, model: Model, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.signal import welch

    ds = result.dataset
    t = ds["time"].values
    fs = 1.0 / float(t[1] - t[0])
    steady = steady_mask(t)
    fig, axes = plt.subplots(2, 2, figsize=(12, 7.5), constrained_layout=True)
    ax = axes[0, 0]
    for name in ("floor_centre.acc_z", "equipment.acc_z"):
        ax.plot(t, ds[name].values, lw=0.7, label=name)
    ax.set(xlabel="time [s]", ylabel="vertical acceleration [m/s²]", title="Carbody floor and equipment")
    ax.legend()
    ax = axes[0, 1]
    for name in ("floor_centre.acc_z", "floor_front_bogie.acc_z", "equipment.acc_z"):
        f, p = welch(ds[name].values[steady], fs=fs, nperseg=min(1024, int(steady.sum())))
        ax.semilogy(f, p, label=name)
    ax.set(xlim=(0, 60), xlabel="frequency [Hz]", ylabel="PSD [(m/s²)²/Hz]", title="Acceleration PSD (Welch, Hann)")
    ax.set_ylim(bottom=ax.get_ylim()[1] * 1e-12)
    ax.legend()
    ax = axes[1, 0]
    for i in range(len(MOUNTS)):
        ax.plot(t, ds[f"mount_{i + 1}.fz"].values / 1e3, lw=0.7, label=f"mount {i + 1}")
    ax.set(xlabel="time [s]", ylabel="mount vertical force [kN]", title="Mount forces (static load included)")
    ax.legend(ncol=2)
    ax = axes[1, 1]
    found = [m for m in analysis.modes(model) if m.kind == "oscillatory"][:8]
    ax.barh([f"{m.frequency:.2f} Hz ({m.dominant})" for m in found], [100 * m.damping_ratio for m in found])
    ax.set(xlabel="damping ratio [%]", title="Modes of the linearised vehicle")
    ax.invert_yaxis()
    fig.suptitle("raildyn demo: flexible carbody, suspended equipment, 25 Hz fan excitation")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
