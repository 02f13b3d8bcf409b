"""Verification of the engine (area ``engine``): integrators against closed forms, the 2-DOF
absorber of seed 002, energy conservation, order of accuracy, eigenvalues, static equilibrium."""

from __future__ import annotations

import numpy as np

from raildyn import analysis, references, samples, sensors
from raildyn.post import fit_sinusoid
from raildyn.simulate import simulate
from raildyn.verification import Check, case

AREA = "engine"

# Integrator settings exercised by the manual: (label, settings)
METHODS = [
    ("zhai", {"method": "zhai", "step": 1e-4}),
    ("newmark", {"method": "newmark", "step": 1e-4}),
    ("generalized_alpha", {"method": "generalized_alpha", "step": 1e-4}),
    ("arkode", {"method": "arkode", "rtol": 1e-9, "atol": 1e-13}),
    ("arkode_fixed", {"method": "arkode", "fixed_step": True, "step": 5e-4}),
    ("cvode_dense", {"method": "cvode", "rtol": 1e-9, "atol": 1e-13, "linear_solver": "dense"}),
    ("cvode_sparse", {"method": "cvode", "rtol": 1e-9, "atol": 1e-13, "linear_solver": "sparse"}),
]


@case("engine.sdof", AREA, "damped single mass, free vibration")
def sdof_free_vibration() -> list[Check]:
    m, k, c, x0 = 10.0, 1.0e4, 20.0, 0.01
    model = samples.single_mass(m, k, c)
    w, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    out = []
    for label, settings in METHODS:
        s = model.state()
        s["mass.z"] = x0
        r = simulate(model, 2.0, [sensors.coordinate("mass.z")], integrator=settings, initial_state=s,
                     output_rate=1000.0)
        t = r.dataset["time"].values
        err = np.max(np.abs(r.dataset["mass.z"].values - references.sdof_free_response(t, x0, w, zeta))) / x0
        out.append(Check(f"engine.sdof.{label}", AREA, f"max |x - x_exact| / x0 over 2 s ({label})", 0.0,
                         float(err), 1e-4, "closed form: x = e^(-zeta w t)(x0 cos wd t + zeta w x0/wd sin wd t)",
                         kind="independent"))
    return out


@case("engine.absorber_frf", AREA, "seed 002 eq. (5): main-mass acceleration response")
def absorber_frequency_response() -> list[Check]:
    p = samples.AbsorberParameters(xi=0.2)
    model = samples.absorber(p)
    lin = analysis.linearize(model)
    omega_a = 2 * np.pi * p.f_main
    lams = np.array([0.5, 0.85, 0.95, 1.0, 1.1, 1.5])
    force = np.array([1.0, 0.0])  # unit force on the main mass
    x = analysis.frequency_response(lin, lams * p.f_main, force)
    a1 = (lams * omega_a) ** 2 * np.abs(x[:, 0])
    normalised = a1 / ((1.0 / p.k1) * omega_a**2)
    ref = references.absorber_response(lams, p.mu, p.gamma, p.xi)
    out = [
        Check(f"engine.absorber_frf.linear.lambda={lam:g}", AREA, f"A1/(delta_st w_a^2) at lambda = {lam:g}, linearised",
              float(r), float(v), 1e-6, "seed 002 eq. (5), Tab. 3 (mu 0.196, gamma 0.9144), xi = 0.2", relative=True,
              kind="independent")
        for lam, r, v in zip(lams, ref, normalised)
    ]
    # Time domain: Zhai steady-state amplitude under F0 sin(w t).
    f0 = 3200.0
    for lam in (0.8, 1.0, 1.2):
        f = lam * p.f_main
        forced = samples.absorber(p, force_amplitude=f0, force_frequency=f)
        r = simulate(forced, 3.0, [sensors.acceleration("main_cg", "z")], integrator={"method": "zhai", "step": 2e-5},
                     output_rate=2000.0)
        t = r.dataset["time"].values
        keep = t >= 2.0
        amp = abs(fit_sinusoid(t[keep], r.dataset["main_cg.acc_z"].values[keep], f))
        value = amp / ((f0 / p.k1) * omega_a**2)
        out.append(Check(f"engine.absorber_frf.zhai.lambda={lam:g}", AREA,
                         f"A1/(delta_st w_a^2) at lambda = {lam:g}, Zhai time domain (steady state)",
                         float(references.absorber_response(lam, p.mu, p.gamma, p.xi)), value, 2e-3,
                         "seed 002 eq. (5), Tab. 3, xi = 0.2; F0 = 3200 N (seed 002 §2)", relative=True,
                         kind="independent"))
    return out


@case("engine.fixed_points", AREA, "seed 002 Fig. 5: fixed points P and Q")
def absorber_fixed_points() -> list[Check]:
    out = []
    base = samples.AbsorberParameters()
    lam_p, lam_q = references.absorber_fixed_points(base.mu, base.gamma)
    for xi in (0.02, 0.1, 0.3, 1.0):
        p = samples.AbsorberParameters(xi=xi)
        lin = analysis.linearize(samples.absorber(p))
        omega_a = 2 * np.pi * p.f_main
        for label, lam in (("P", lam_p), ("Q", lam_q)):
            x = analysis.frequency_response(lin, [lam * p.f_main], np.array([1.0, 0.0]))[0, 0]
            value = (lam * omega_a) ** 2 * abs(x) / (omega_a**2 / p.k1)
            out.append(Check(f"engine.fixed_points.{label}.xi={xi:g}", AREA,
                             f"response at {label} (lambda = {lam:.5f}), xi = {xi:g}",
                             references.fixed_point_height(p.mu, lam), float(value), 1e-6,
                             "Den Hartog fixed-point theory; seed 002 Fig. 5 (all xi pass P and Q)", relative=True,
                             kind="independent"))
    # Den Hartog's tuning gamma = 1/(1 + mu) makes P and Q equally high.
    p = samples.AbsorberParameters(gamma=1 / (1 + base.mu), xi=0.1)
    lin = analysis.linearize(samples.absorber(p))
    lp, lq = references.absorber_fixed_points(p.mu, p.gamma)
    xs = analysis.frequency_response(lin, [lp * p.f_main, lq * p.f_main], np.array([1.0, 0.0]))[:, 0]
    heights = np.abs(xs)  # displacement response: Den Hartog's equal heights are for X1, not A1
    out.append(Check("engine.fixed_points.equal_height", AREA, "X1(Q)/X1(P) at gamma = 1/(1+mu)", 1.0,
                     float(heights[1] / heights[0]), 1e-6,
                     "Den Hartog: equal fixed points of the displacement response at f = 1/(1+mu)", kind="independent"))
    return out


# Bounds on max |E - E0| / E0 over 5 s at the METHODS settings (highest mode: h w = 0.02 for the
# fixed 1e-4 s step, 0.1 for ARKODE's fixed 5e-4 s step). Newmark's trapezoidal rule conserves the
# energy of a linear system exactly (round-off and Newton tolerance remain); Zhai's explicit
# method and generalised-alpha (rho_inf = 0.8) have errors of order (h w)^2 and (h w)^3; the
# adaptive methods' errors follow their tolerances.
ENERGY_BOUNDS = {
    "zhai": 1e-3, "newmark": 1e-10, "generalized_alpha": 1e-4,
    "arkode": 1e-8, "arkode_fixed": 1e-4, "cvode_dense": 2e-5, "cvode_sparse": 2e-5,
}


@case("engine.energy", AREA, "energy conservation of an undamped chain")
def energy_conservation() -> list[Check]:
    n, m, k = 10, 100.0, 1.0e6
    model = samples.chain(n, m, k)
    out = []
    for label, settings in METHODS:
        s = model.state()
        s[f"m{n - 1}.z"] = 1e-3
        r = simulate(model, 5.0, [sensors.energy("kinetic"), sensors.energy("potential")], integrator=settings,
                     initial_state=s, output_rate=1000.0)
        e = r.dataset["energy.kinetic"].values + r.dataset["energy.potential"].values
        drift = float(np.max(np.abs(e - e[0])) / e[0])
        out.append(Check(f"engine.energy.{label}", AREA, f"max |E - E0| / E0 over 5 s, 10-mass chain ({label})", 0.0,
                         drift, ENERGY_BOUNDS[label], "conservation of T + V for a conservative system",
                         kind="independent"))
    return out


ORDER_CASES = [  # label, settings without the step, steps, expected order
    ("zhai", {"method": "zhai"}, (5e-3, 2.5e-3, 1.25e-3), 2.0),
    ("newmark", {"method": "newmark"}, (5e-3, 2.5e-3, 1.25e-3), 2.0),
    ("generalized_alpha", {"method": "generalized_alpha"}, (5e-3, 2.5e-3, 1.25e-3), 2.0),
    ("arkode_fixed", {"method": "arkode", "fixed_step": True, "order": 4}, (2.5e-2, 1.25e-2, 6.25e-3), 4.0),
]


@case("engine.order", AREA, "observed order of accuracy on a smooth problem")
def order_of_accuracy() -> list[Check]:
    model = samples.single_mass(1.0, (2 * np.pi) ** 2)  # 1 Hz undamped oscillator
    out = []

    def final_error(settings: dict) -> float:
        # state error sqrt(dx^2 + (dv/w)^2) at t = 2 s: amplitude and phase error alike
        s = model.state()
        s["mass.z"] = 1.0
        r = simulate(model, 2.0, [sensors.coordinate("mass.z"), sensors.coordinate_rate("mass.z")],
                     integrator=settings, initial_state=s, output_rate=4.0)
        w, t = 2 * np.pi, 2.0
        dx = float(r.dataset["mass.z"].values[-1]) - np.cos(w * t)
        dv = float(r.dataset["mass.z.rate"].values[-1]) + w * np.sin(w * t)
        return float(np.hypot(dx, dv / w))

    for label, settings, steps, expected in ORDER_CASES:
        errors = [final_error({**settings, "step": h}) for h in steps]
        order = float(np.polyfit(np.log(steps), np.log(errors), 1)[0])
        out.append(Check(f"engine.order.{label}", AREA, f"observed order, x(2 s) of a 1 Hz oscillator ({label})",
                         expected, order, 0.15, f"theory: order {expected:g} of the method", kind="independent"))
    # Adaptive methods: the global error follows the tolerance (tolerance proportionality).
    for label, method in (("arkode", "arkode"), ("cvode", "cvode")):
        tols = (1e-6, 1e-7, 1e-8)
        errors = [final_error({"method": method, "rtol": tol, "atol": tol * 1e-3}) for tol in tols]
        slope = float(np.polyfit(np.log(tols), np.log(errors), 1)[0])
        out.append(Check(f"engine.order.{label}_tolerance", AREA,
                         f"d log(error) / d log(rtol), x(2 s) of a 1 Hz oscillator ({label})", 1.0, slope, 0.35,
                         "tolerance proportionality of an error-controlled method (a convergence study: the "
                         "controller's aim, not a theorem)", kind="consistency"))
    return out


@case("engine.cross", AREA, "Zhai and CVODE on the same problem")
def zhai_vs_cvode() -> list[Check]:
    p = samples.AbsorberParameters(xi=0.2)
    model = samples.absorber(p, force_amplitude=3200.0, force_frequency=p.f_main)
    channels = [sensors.acceleration("main_cg", "z"), sensors.displacement("absorber_cg", "z")]
    zhai = simulate(model, 1.0, channels, integrator={"method": "zhai", "step": 1e-5}, output_rate=1000.0)
    cvode = simulate(model, 1.0, channels, integrator={"method": "cvode", "rtol": 1e-10, "atol": 1e-14},
                     output_rate=1000.0)
    out = []
    for name in ("main_cg.acc_z", "absorber_cg.dis_z"):
        a, b = zhai.dataset[name].values, cvode.dataset[name].values
        out.append(Check(f"engine.cross.{name}", AREA, f"max |zhai - cvode| / max |cvode|, {name}", 0.0,
                         float(np.max(np.abs(a - b)) / np.max(np.abs(b))), 1e-3,
                         "cross-check of two of raildyn's integrators (absorber, 3200 N at 11.625 Hz)",
                         kind="consistency"))
    return out


@case("engine.eigen", AREA, "eigenvalues of a chain of masses")
def chain_eigenvalues() -> list[Check]:
    n, m, k = 10, 50.0, 2.0e5
    found = [mode.frequency for mode in analysis.modes(samples.chain(n, m, k))]
    exact = references.fixed_free_chain_frequencies(n, m, k)
    out = [Check(f"engine.eigen.chain.mode{j + 1}", AREA, f"natural frequency of mode {j + 1}, fixed-free chain of {n}",
                 float(exact[j]), float(found[j]), 1e-8, "closed form: w_j = 2 sqrt(k/m) sin((2j-1) pi/(2(2n+1)))",
                 unit="Hz", relative=True, kind="independent") for j in (0, 1, 4, 9)]
    mass, stiffness, damping = 10.0, 1.0e4, 60.0
    mode = analysis.modes(samples.single_mass(mass, stiffness, damping))[0]
    out.append(Check("engine.eigen.damping_ratio", AREA, "damping ratio of a single mass", damping / (2 * np.sqrt(
        stiffness * mass)), mode.damping_ratio, 1e-8, "closed form: zeta = c / (2 sqrt(k m))", relative=True,
        kind="independent"))
    return out


@case("engine.equilibrium", AREA, "static equilibrium of a hanging chain")
def hanging_chain() -> list[Check]:
    n, m, k, g = 5, 80.0, 4.0e5, 9.81
    model = samples.chain(n, m, k, gravity=g)
    # spring j carries the n - j masses below it
    exact = np.cumsum([(n - j) * m * g / k for j in range(n)])
    out = []
    for method in ("newton", "kinsol"):
        state = analysis.equilibrium(model, method=method)
        value = state[f"m{n - 1}.z"]
        out.append(Check(f"engine.equilibrium.{method}", AREA, f"static deflection of the lowest mass ({method})",
                         float(exact[-1]), value, 1e-9, "closed form: sum over springs of the weight below / k",
                         unit="m", relative=True, kind="independent"))
    return out
