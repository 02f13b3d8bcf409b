"""Peer benchmark ROSE-DD140 (issue 16, item 4): ROSE's DOUBLEDEKKER half car (10 DOF) at 140 km/h
over 2.0001 s on a finite Euler-Bernoulli rail (400 nodes at 0.3 m, consistent mass, no rotary
inertia, 0.3 m overhang past the last of 200 sleepers) on pads (with their mass), sleepers and soil
springs, global Rayleigh damping of the coupled model, four unilateral Hertz contacts
(C_H = 1.152e9 N/m^1.5) and ROSE's random unevenness (default_rng(14)) under every wheel, built
from the peer's input definition (reference peer-cases.md, section 1; bench/peers/README.md says
what matches ROSE and what does not). Prints one JSON object: raildyn's build and run wall and CPU
times, the peer's measured times (section 6), the ratio, and the physical checks: the static
wheel loads against the closed form (M_c / 4 + M_b / 2 + M_w) g, the static Hertz compression
against (F / C_H)^(2/3), the mean contact force over the run against the static load, and the
step-size convergence of the r.m.s. dynamic contact force (at h and h / 4).

    python3 bench/peers/rose_dd140.py                    # h = 2.5e-4 s, convergence at h / 4
    python3 bench/peers/rose_dd140.py --no-convergence   # the timed run only
    python3 bench/peers/rose_dd140.py --step 5e-6        # the step the pads needed before issue 16
    python3 bench/peers/rose_dd140.py --no-convergence --repeat 12   # the run 12 times: its least wall time

The step: ROSE's own 2.5e-4 s. imex_newmark integrates the rail with its sleepers as one implicit
block (the pads and soil inside it) and the contacts' rail side through their Hertz tangent
(docs/engine.md, "The implicit linear track"); the car is explicit. Before that, ROSE's stiff and
heavily damped pads (750 MN/m, 750 kN s/m plus a1 k = 227 kN s/m of Rayleigh damping) on the
rail's nodes limited the run to h of about 5e-6 s.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time

import numpy as np

PEER_SOLVER_SECONDS = 22.26    #: ROSE's main() (peer-cases.md section 6)
PEER_PROCESS_SECONDS = 24.04   #: ROSE's whole process (GNU time)
DURATION = 2.0001              #: [s] ROSE's last sample
SPEED = 140.0 / 3.6            #: [m/s]
GRAVITY = 9.81

# 1.1 vehicle (already halved: one rail)
CART_MASS, CART_PITCH = 25_000.0, 64_400.0
BOGIE_MASS, BOGIE_PITCH = 3_000.0, 155.0
WHEEL_MASS = 1_500.0
SECONDARY = (2.708e6, 64_000.0)  # per bogie: N/m, N s/m
PRIMARY = (4.8e6, 250.0)         # per wheel
CART_X, BOGIE_ARM, AXLE_ARM = 20.0, 9.95, 1.25
# 1.2 track
RAIL = dict(E=210e9, I=2.24e-5, A=69.6e-4, rho=7860.0)
NODES, NODE_SPACING, SLEEPERS = 400, 0.3, 200
# 1.3 contact
HERTZ_G = 9.1e-7                 # m/N^(2/3)
# 1.2 Rayleigh: zeta = 0.02 at 6.283 and 125.66 rad/s
RAYLEIGH = (0.02, 6.283, 125.66)


def static_wheel_load() -> float:
    """(M_c / 4 + M_b / 2 + M_w) g [N]: each wheel's share of the half car's weight."""
    return (CART_MASS / 4 + BOGIE_MASS / 2 + WHEEL_MASS) * GRAVITY


def wheel_positions() -> list[float]:
    """x of wheels 1-4 at t = 0 [m]: 8.8, 11.3, 28.7, 31.2."""
    return [CART_X + s * BOGIE_ARM + a * AXLE_ARM for s in (-1, 1) for a in (-1, 1)]


def build(irregularity: bool = True, mass: str = "consistent"):
    """The model and the channels; returns (model, wheel names, contact names, seated state)."""
    import raildyn as rd
    from raildyn import contact, track
    from raildyn.analysis import solve_equilibrium
    from raildyn.irregularity import cosine_sum_irregularity, rose_irregularity

    b = rd.ModelBuilder(gravity=0.0)  # ROSE loads the vehicle's weight only (no track self-weight)
    b.set_rayleigh_damping(*track.rayleigh_coefficients(*RAYLEIGH))
    section = track.RailSection("rose_rail", area=RAIL["A"], second_moment_y=RAIL["I"], second_moment_z=RAIL["I"],
                                torsion_constant=RAIL["I"], youngs_modulus=RAIL["E"], shear_modulus=RAIL["E"] / 2,
                                density=RAIL["rho"], shear_coefficient=1.0, source="ROSE-DD140 (peer-cases.md 1.2)")
    support = track.PadSleeperSupport()  # ROSE's values are the defaults
    rail = track.add_rail(b, "rail", section, spans=SLEEPERS - 1, spacing=2 * NODE_SPACING, elements_per_span=2,
                          x0=0.0, overhang=(0, 1), beam="euler_bernoulli", mass=mass, rotary_inertia=False,
                          material_damping=0.0, support_mass=support.pad_mass / 2)
    assert rail.x.size == NODES and abs(rail.x[-1] - 119.7) < 1e-9
    track.add_pad_sleeper_supports(b, rail, support)
    b.set_speed(SPEED)
    # vehicle: cart, two bogies, four wheels (positions along the track at t = 0)
    b.add_rigid_body("cart", mass=CART_MASS, inertia=(1.0, CART_PITCH, 1.0), dofs=["z", "pitch"],
                     position=(CART_X, 0.0, -2.0))
    b.add_constant_force("cart_weight", b.add_marker("cart_cg", "cart"), (0, 0, CART_MASS * GRAVITY))
    xs = wheel_positions()
    profile = cosine_sum_irregularity(rose_irregularity(), xs[0] - 1.0, xs[-1] + SPEED * DURATION + 1.0,
                                      name="rose") if irregularity else None
    constant = contact.hertz_constant(HERTZ_G)
    wheels, contacts = [], []
    for k, side in enumerate((-1, 1)):
        bogie = f"bogie{k + 1}"
        xb = CART_X + side * BOGIE_ARM
        b.add_rigid_body(bogie, mass=BOGIE_MASS, inertia=(1.0, BOGIE_PITCH, 1.0), dofs=["z", "pitch"],
                         position=(xb, 0.0, -1.0))
        b.add_constant_force(f"{bogie}_weight", b.add_marker(f"{bogie}_cg", bogie), (0, 0, BOGIE_MASS * GRAVITY))
        b.add_spring_damper(f"secondary{k + 1}", b.add_marker(f"cart_over_{bogie}", "cart", (side * BOGIE_ARM, 0, 0)),
                            f"{bogie}_cg", stiffness=(0, 0, SECONDARY[0]), damping=(0, 0, SECONDARY[1]))
        for a in (-1, 1):
            w = f"wheel{len(wheels) + 1}"
            xw = xb + a * AXLE_ARM
            b.add_rigid_body(w, mass=WHEEL_MASS, dofs=["z"], position=(xw, 0.0, -0.5))
            top = b.add_marker(f"{w}_cg", w)
            b.add_constant_force(f"{w}_weight", top, (0, 0, WHEEL_MASS * GRAVITY))
            b.add_spring_damper(f"primary{len(wheels) + 1}", b.add_marker(f"{bogie}_over_{w}", bogie, (a * AXLE_ARM, 0, 0)),
                                top, stiffness=(0, 0, PRIMARY[0]), damping=(0, 0, PRIMARY[1]))
            point = track.add_rail_point(b, f"{w}_contact", rail, xw)
            contacts.append(contact.add_hertz_contact(b, f"{w}_rail", point, top, constant, irregularity=profile))
            wheels.append(w)
    model = b.finalize()
    # seat the wheels at the closed-form compression, then solve the static state (the track,
    # the sleepers and the car settle together, the irregularity under each wheel included)
    start = model.state()
    delta0 = contact.static_compression(static_wheel_load(), constant)
    for w in wheels:
        start[f"{w}.z"] = delta0
    statics = solve_equilibrium(model, start)
    return model, wheels, contacts, statics


def _outputs(model, contacts, state) -> tuple[np.ndarray, np.ndarray]:
    """The contact forces N [N] and compressions [m] of the elements at `state`."""
    from raildyn import sensors
    import raildyn as rd

    channels = [sensors.force(c, q) for c in contacts for q in ("N", "compression")]
    r = rd.sample(model, channels, initial_state=state, integrator={"method": "imex_newmark", "step": 1e-5})
    value = lambda c, q: float(r.dataset[f"{c}.{q}"].values[0])  # noqa: E731
    return np.array([value(c, "N") for c in contacts]), np.array([value(c, "compression") for c in contacts])


def run(model, contacts, state, step: float) -> tuple[dict, float, float]:
    """Runs 2.0001 s with imex_newmark at `step`; returns (per contact N time history, wall, cpu)."""
    import raildyn as rd
    from raildyn import sensors

    channels = [sensors.force(c, "N") for c in contacts]
    wall, cpu = time.perf_counter(), time.process_time()
    r = rd.simulate(model, DURATION, channels, initial_state=state, output_rate=1.0 / step,
                    integrator={"method": "imex_newmark", "step": step})
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return {c: np.asarray(r.dataset[f"{c}.N"].values) for c in contacts}, wall, cpu


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--step", type=float, default=2.5e-4, help="imex_newmark step [s] (default ROSE's own)")
    ap.add_argument("--no-convergence", action="store_true", help="skip the run at step / 4")
    ap.add_argument("--repeat", type=int, default=1, help="run the timed run this many times and report the least "
                    "wall time (and the median; a shared host's speed varies between runs)")
    args = ap.parse_args(argv)
    wall, cpu = time.perf_counter(), time.process_time()
    model, wheels, contacts, statics = build()
    build_wall, build_cpu = time.perf_counter() - wall, time.process_time() - cpu
    loads, compressions = _outputs(model, contacts, statics.state)
    f0 = static_wheel_load()
    from raildyn import contact

    walls = []
    for _ in range(max(args.repeat, 1)):
        forces, wall_once, cpu_once = run(model, contacts, statics.state, args.step)
        if not walls or wall_once < min(walls):
            run_cpu = cpu_once
        walls.append(wall_once)
    run_wall = min(walls)
    out = {
        "case": "ROSE-DD140",
        "peer": "PlatypusBytes/ROSE @ b92ff30 (PuggleSolvers 1.3.0)",
        "coordinates": model.num_coordinates,
        "integrator": {"method": "imex_newmark", "step": args.step, "steps": int(round(DURATION / args.step))},
        "raildyn": {"build_wall_s": build_wall, "build_cpu_s": build_cpu, "run_wall_s": run_wall,
                    "run_cpu_s": run_cpu, "total_wall_s": build_wall + run_wall, "runs": len(walls),
                    "run_wall_median_s": float(np.median(walls)),
                    "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024},
        "peer_seconds": {"solver_wall": PEER_SOLVER_SECONDS, "process_wall": PEER_PROCESS_SECONDS},
        "ratio": {"peer_solver_over_raildyn_run": PEER_SOLVER_SECONDS / run_wall,
                  "peer_process_over_raildyn_build_and_run": PEER_PROCESS_SECONDS / (build_wall + run_wall)},
    }
    mean = np.array([float(np.mean(f)) for f in forces.values()])
    checks = {
        "static_wheel_loads_sum_N": float(loads.sum()),
        "static_wheel_loads_sum_closed_form_N": 4 * f0,
        "static_wheel_loads_N": loads.tolist(),
        "static_compression_mm": (compressions * 1e3).tolist(),
        "static_compression_closed_form_mm": contact.static_compression(f0, contact.hertz_constant(HERTZ_G)) * 1e3,
        "mean_contact_force_N": mean.tolist(),
        "mean_over_static": (mean / f0).tolist(),
        "statics_iterations": statics.iterations,
    }
    rms = np.array([float(np.sqrt(np.mean((f - f.mean()) ** 2))) for f in forces.values()])
    checks["rms_dynamic_contact_force_N"] = rms.tolist()
    if not args.no_convergence:
        fine, fine_wall, _ = run(model, contacts, statics.state, args.step / 4)
        rms_fine = np.array([float(np.sqrt(np.mean((f - f.mean()) ** 2))) for f in fine.values()])
        checks["rms_dynamic_contact_force_at_step_over_4_N"] = rms_fine.tolist()
        checks["rms_relative_change"] = ((rms - rms_fine) / rms_fine).tolist()
        checks["run_wall_at_step_over_4_s"] = fine_wall
    out["checks"] = checks
    print(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
