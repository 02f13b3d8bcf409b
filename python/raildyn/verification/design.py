"""Verification area ``design``: the equipment design methods of seeds 000, 002 and 003
(raildyn.design, docs/design.md) against the seeds' numbers, against closed forms, and against
the engine (the 6-DOF frequencies of an equipment on its mounts, the absorber on a modal
carbody)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from raildyn.design import seeds
from raildyn.verification import Check, case

AREA = "design"


@case("design.seed002_absorber", AREA, "seed 002 Tab. 3: the equipment tuned as an absorber of the first bending")
def seed002_absorber() -> list[Check]:
    """Seed 002 Tab. 3 with its criterion gamma = 1 / sqrt(1 + mu) (eq. 7: the fixed-point optimum
    of the carbody's acceleration): mu = 6400 / 32650, gamma_opt, f_d = gamma 11.625 Hz and the
    rubber's total dynamic stiffness m (2 pi f_d)^2 (seed 002 §4 eq. 5). Tolerances: half a unit of
    the table's last digit; the stiffness 1e-3 (f_d printed to 4 digits carries 1e-3 into f^2)."""
    from raildyn.design import tune_absorber

    t = tune_absorber(seeds.SEED002_EQUIPMENT_MASS, seeds.SEED002_CARBODY_MASS, seeds.SEED002_ELASTIC[
        "vertical_bending_1"], "acceleration")
    src = "seed 002 Tab. 3"
    return [
        Check("design.seed002_absorber.mu", AREA, "mass ratio mu = m_d / m_b", 0.196, t.mu, 5e-4, src, kind="independent"),
        Check("design.seed002_absorber.gamma", AREA, "optimum frequency ratio 1 / sqrt(1 + mu)", 0.9144, t.gamma,
              5e-5, src, kind="independent"),
        Check("design.seed002_absorber.frequency", AREA, "tuned frequency of the equipment", 10.63, t.frequency,
              5e-3, src, unit="Hz", kind="independent"),
        Check("design.seed002_absorber.stiffness", AREA, "total dynamic stiffness of the rubber springs", 28550.0,
              t.stiffness / 1e3, 1e-3, src, unit="N/mm", relative=True, kind="independent"),
    ]


@case("design.seed002_isolation", AREA, "seed 002 §4: the isolation window from the sqrt(2) and 0.4 rules")
def seed002_isolation() -> list[Check]:
    """Condition 1 on the first vertical bending (11.625 Hz), condition 2 on the highest rigid mode
    (yaw, 1.029 Hz, of Tab. 2's five): 2.57 < f_n < 8.22 Hz (printed to 0.01 Hz); the 25 Hz fan is
    isolated at the top of the window; the transmissibility is 1 at r = sqrt(2) for any damping."""
    from raildyn.design import isolates, isolation_window, transmissibility

    w = isolation_window(seeds.SEED002_ELASTIC["vertical_bending_1"], list(seeds.SEED002_RIGID.values()))
    t = [float(transmissibility(np.sqrt(2.0), z)) for z in (0.0, 0.06, 0.5, 2.0)]
    src = "seed 002 §4"
    return [
        Check("design.seed002_isolation.lower", AREA, "lower bound 1.029 / 0.4", 2.57, w.lower, 5e-3, src, unit="Hz",
              kind="independent"),
        Check("design.seed002_isolation.upper", AREA, "upper bound 11.625 / sqrt(2)", 8.22, w.upper, 5e-3, src,
              unit="Hz", kind="independent"),
        Check("design.seed002_isolation.fan", AREA, "25 Hz fan isolated at f_n = 8.22 Hz (1 = yes)", 1.0,
              float(isolates(w.upper, seeds.SEED002_EXCITATION)), 0.0, src, kind="independent"),
        Check("design.seed002_isolation.crossover", AREA, "max |T(sqrt 2) - 1| over zeta = 0, 0.06, 0.5, 2", 0.0,
              float(np.max(np.abs(np.array(t) - 1))), 1e-12, "T(r) = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + "
              "(2 zeta r)^2)), a property of the closed form", kind="independent"),
        # §3: the isolation design chose 8 Hz, which must lie inside the window
        Check("design.seed002_isolation.choice_lower", AREA, "lower bound of the window, at most the seed's 8 Hz "
              "isolation design", 8.0, w.lower, 0.0, src + " and §5 (8 Hz)", unit="Hz", kind="inequality",
              bound="upper"),
        Check("design.seed002_isolation.choice_upper", AREA, "upper bound of the window, at least the seed's 8 Hz "
              "isolation design", 8.0, w.upper, 0.0, src + " and §5 (8 Hz)", unit="Hz", kind="inequality",
              bound="lower"),
    ]


@case("design.seed000_table2", AREA, "seed 000 Tab. 2: which criterion gives 9.55 Hz and which 0.896")
def seed000_table2() -> list[Check]:
    """Seed 000 Tab. 2 prints Me = 8000 kg, Mc = 32000 kg, fc = 11.94 Hz, mu = 0.245, gamma_opt =
    0.896 and fe = 9.55 Hz, which no single criterion joins: 9.55 Hz is Den Hartog's 1 / (1 + mu)
    with the table's masses (mu = 0.25: 0.800 x 11.94 = 9.552 Hz); 0.896 is 1 / sqrt(1 + mu) (its
    eq. 19) with mu = 0.245 = 8000 / 32650, seed 002's carbody mass. Both rows are reproduced with
    their own criterion (tolerances half the last printed digit)."""
    from raildyn.design import optimum_frequency_ratio, tune_absorber

    dh = tune_absorber(seeds.SEED000_MASS, seeds.SEED000_CARBODY_MASS, seeds.SEED000_BENDING, "den_hartog")
    mu_row = seeds.SEED000_MASS / seeds.SEED002_CARBODY_MASS
    src = "seed 000 Tab. 2"
    return [
        Check("design.seed000_table2.frequency_den_hartog", AREA, "fe = 11.94 / (1 + 8000 / 32000) (Den Hartog)",
              9.55, dh.frequency, 5e-3, src, unit="Hz", kind="independent"),
        Check("design.seed000_table2.mu", AREA, "mu = 8000 / 32650 (the printed 0.245)", 0.245, mu_row, 5e-4, src,
              kind="independent"),
        Check("design.seed000_table2.gamma_sqrt", AREA, "gamma = 1 / sqrt(1 + 0.245) (eq. 19)", 0.896,
              optimum_frequency_ratio(mu_row, "acceleration"), 5e-4, src, kind="independent"),
    ]


@case("design.fixed_points", AREA, "each criterion equalises the fixed points of its own response")
def fixed_points() -> list[Check]:
    """At mu = 0.196: gamma = 1 / (1 + mu) makes P and Q equally high in the displacement response,
    gamma = 1 / sqrt(1 + mu) in the acceleration response (1e-9); the responses of zeta = 0.05 and
    0.4 both pass through P and Q (1e-9); Den Hartog's zeta = sqrt(3 mu / (8 (1 + mu)^3)) is within
    2 % of the numerical minimax damping (it averages the slopes at P and Q)."""
    from raildyn.design import (den_hartog_damping, fixed_point_heights, minimax_damping, optimum_frequency_ratio,
                                primary_response)
    from raildyn.references import absorber_fixed_points

    mu = seeds.SEED002_EQUIPMENT_MASS / seeds.SEED002_CARBODY_MASS
    out = []
    for criterion, quantity in (("den_hartog", "displacement"), ("acceleration", "acceleration")):
        g = optimum_frequency_ratio(mu, criterion)
        hp, hq = fixed_point_heights(mu, g, quantity)
        out.append(Check(f"design.fixed_points.{criterion}.equal", AREA, f"{criterion}: (H_P - H_Q) / H_P of the "
                         f"{quantity}", 0.0, (hp - hq) / hp, 1e-9, "Den Hartog's fixed points", kind="independent"))
        lp, lq = absorber_fixed_points(mu, g)
        through = max(abs(float(primary_response(lam, mu, g, z, quantity)) - h) / h
                      for z in (0.05, 0.4) for lam, h in ((lp, hp), (lq, hq)))
        out.append(Check(f"design.fixed_points.{criterion}.through", AREA, f"{criterion}: largest relative gap of "
                         "the zeta = 0.05, 0.4 curves at P, Q", 0.0, through, 1e-9, "seed 002 eq. 5", kind="independent"))
    g = optimum_frequency_ratio(mu, "den_hartog")
    out.append(Check("design.fixed_points.den_hartog_damping", AREA, "Den Hartog's optimum zeta against the minimax "
                     "damping of the displacement", minimax_damping(mu, g, "displacement"), den_hartog_damping(mu),
                     2e-2, "numerical minimax over lambda (raildyn.design.minimax_damping)", relative=True,
                     kind="consistency"))
    return out


@case("design.den_hartog", AREA, "Den Hartog's optimum absorber: the fixed points' height and the peak above them")
def den_hartog() -> list[Check]:
    """Den Hartog (Mechanical Vibrations, 1956, sec. 3.3): tuned by gamma = 1 / (1 + mu), the
    displacement response of the main mass passes through two fixed points of equal height
    X_1 / delta_st = sqrt(1 + 2 / mu), so no damping gives a lower peak: with his optimum zeta the
    largest response (8001 frequencies) is at least that height. At the seeds' mass ratios 0.196
    (seed 002) and 0.25 (seed 000 Tab. 2)."""
    from raildyn.design import den_hartog_damping, fixed_point_heights, optimum_frequency_ratio
    from raildyn.design.absorber import peak_response

    out = []
    for mu in (0.196, 0.25):
        g = optimum_frequency_ratio(mu, "den_hartog")
        height = float(np.sqrt(1 + 2 / mu))
        src = "Den Hartog (1956): X_1 / delta_st = sqrt(1 + 2 / mu) at the fixed points"
        out += [
            Check(f"design.den_hartog.mu={mu:g}.fixed_point", AREA, f"mu = {mu:g}: height of the fixed point P of the "
                  "displacement response", height, fixed_point_heights(mu, g, "displacement")[0], 1e-9, src,
                  relative=True, kind="independent"),
            Check(f"design.den_hartog.mu={mu:g}.peak", AREA, f"mu = {mu:g}: peak displacement response with "
                  "zeta = sqrt(3 mu / (8 (1 + mu)^3)), at least the fixed points' height", height,
                  peak_response(mu, g, den_hartog_damping(mu), "displacement"), 0.0, src, kind="inequality",
                  bound="lower"),
        ]
    return out


@case("design.equivalent_mass", AREA, "equivalent mass at the end of a free-free beam")
def equivalent_mass_at_the_end() -> list[Check]:
    """A uniform free-free beam's bending modes, normalised to int phi^2 dx = L, are 2 at the free
    ends (Blevins 1979, Table 8-1), so the mass-normalised shape there is 2 / sqrt(M) and the
    equivalent mass 1 / phi^2 = M / 4 for every mode: the beam carbody of vehicle.modal.beam
    (0.25 m elements) with a node at its end, design.equivalent_mass (1e-6: the FE shapes)."""
    from raildyn import modal
    from raildyn.design import equivalent_mass
    from raildyn.verification.vehicle_modal import BEAM, BEAM_LENGTH

    data = modal.beam_carbody(modal.CarbodyBeam.uniform(BEAM_LENGTH, BEAM, 0.25), {"end": (-BEAM_LENGTH / 2, 0, 0)},
                              modes=12)
    quarter = BEAM.mass * BEAM_LENGTH / 4
    return [Check(f"design.equivalent_mass.beam_end.{mode}", AREA, f"equivalent mass of {mode.replace('_', ' ')} at "
                  "the free end", quarter, equivalent_mass(data, mode, ["end"], direction).mass, 1e-6,
                  "Blevins 1979, Table 8-1: the free-free shape is 2 at the ends: m_eq = M / 4", unit="kg",
                  relative=True, kind="independent")
            for mode, direction in (("vertical_bending_1", "z"), ("vertical_bending_2", "z"), ("lateral_bending_1", "y"))]


@case("design.seed000_statics", AREA, "seed 000 Fig. 3: per-mount static stiffness and reaction against mount count")
def seed000_statics() -> list[Check]:
    """Seed 000 §2.3: each of q equal mounts sized by eq. 9 for 9.55 Hz, static = dynamic / 1.5;
    the converter's static reactions by eqs. 6-8. Fig. 3's trend: both the per-mount static
    stiffness and the largest reaction fall from 4 to 6 to 8 mounts (the check counts the steps
    that do not fall). The 4-mount reactions against the closed form of four corner mounts of
    equal stiffness, F_i = m g / 4 (1 + e_x x_i / A^2 + e_y y_i / B^2) (1e-9)."""
    from raildyn import references
    from raildyn.design import static_response, vertical_stiffness_for_frequency

    stiff, peak = [], []
    for q in (4, 6, 8):
        s = vertical_stiffness_for_frequency(seeds.SEED000_MASS, seeds.SEED000_TARGET, q,
                                             seeds.SEED000_DYNAMIC_TO_STATIC)
        stiff.append(s.static)
        peak.append(static_response(seeds.seed000_converter(q), seeds.SEED000_DYNAMIC_TO_STATIC).reactions[:, 2].max())
    e = seeds.seed000_converter(4)
    r = static_response(e, seeds.SEED000_DYNAMIC_TO_STATIC).reactions[:, 2]
    a, b = seeds.SEED000_SIZE[0] / 2, seeds.SEED000_SIZE[1] / 2
    ex, ey, _ = seeds.SEED000_ECCENTRICITY
    w = seeds.SEED000_MASS * 9.81
    closed = references.four_corner_reactions(w, (ex, ey), a, b, [m.position[:2] for m in e.mounts])
    src = "seed 000 Fig. 3"
    return [
        Check("design.seed000_statics.stiffness_falls", AREA, "largest step 4 -> 6 -> 8 of the per-mount static "
              f"stiffness ({', '.join(f'{k / 1e6:.2f}' for k in stiff)} MN/m), below 0", 0.0,
              float(np.max(np.diff(stiff))), 0.0, src, unit="N/m", kind="inequality", bound="upper"),
        Check("design.seed000_statics.reaction_falls", AREA, "largest step 4 -> 6 -> 8 of the largest static reaction "
              f"({', '.join(f'{f / 1e3:.1f}' for f in peak)} kN), below 0", 0.0, float(np.max(np.diff(peak))), 0.0, src,
              unit="N", kind="inequality", bound="upper"),
        Check("design.seed000_statics.four_corner", AREA, "4 mounts: max |F_z - closed form| / (m g / 4)", 0.0,
              float(np.abs(r - closed).max() / (w / 4)), 1e-9, "statics of four equal corner mounts, W / 4 (1 + e_x x "
              "/ A^2 + e_y y / B^2)", kind="independent"),
    ]


@lru_cache(maxsize=4)
def _optimised(count: int):
    from raildyn.design import optimise_mounts

    return optimise_mounts(seeds.seed000_converter(count), seeds.seed000_bounds(count), seeds.SEED000_TARGET)


@case("design.seed000_decoupling", AREA, "seed 000 §5: decoupling above 96 % after optimisation, 4/6/8 mounts")
def seed000_decoupling() -> list[Check]:
    """Seed 000 eq. 13 (its weights) by differential evolution (seed 1, at most 400 generations)
    over each mount's vertical stiffness within 0.25-2 x eq. 9's [assumed limits], the mounts 0.3 m
    above the centre of gravity [assumed]. After: the average decoupling degree above 96 % (§5:
    'all of the average decoupling degrees are more than 96 %'), the vertical frequency at 9.55 Hz
    (0.01 Hz, Fig. 9's dashed line: the optimiser's own target, a consistency check). Before (equal
    eq. 9 mounts): the vertical frequency between 8.5 and 9 Hz (Fig. 9), one inequality row per
    bound."""
    out = []
    src = "seed 000 §5, Figs. 8-9"
    for q in (4, 6, 8):
        r = _optimised(q)
        out += [
            Check(f"design.seed000_decoupling.{q}.mean_after", AREA, f"{q} mounts: average decoupling degree after "
                  f"(before {100 * r.vibration_before.mean_decoupling:.1f} %), at least 96 %", 0.96,
                  r.vibration_after.mean_decoupling, 0.0, src, kind="inequality", bound="lower"),
            Check(f"design.seed000_decoupling.{q}.vertical_after", AREA, f"{q} mounts: vertical frequency after",
                  seeds.SEED000_TARGET, r.vibration_after.frequency("z"), 0.01, "the optimiser's target (" + src + ")",
                  unit="Hz", kind="consistency"),
            Check(f"design.seed000_decoupling.{q}.vertical_before.lower", AREA, f"{q} mounts: vertical frequency "
                  "before, at least 8.5 Hz", 8.5, r.vibration_before.frequency("z"), 0.0, src, unit="Hz",
                  kind="inequality", bound="lower"),
            Check(f"design.seed000_decoupling.{q}.vertical_before.upper", AREA, f"{q} mounts: vertical frequency "
                  "before, at most 9 Hz", 9.0, r.vibration_before.frequency("z"), 0.0, src, unit="Hz",
                  kind="inequality", bound="upper"),
        ]
    return out


def _engine_frequencies(equipment) -> np.ndarray:
    """The equipment on its mounts to ground in the engine (six dofs, no gravity): the linearised
    model's frequencies [Hz]."""
    import raildyn as rd

    b = rd.ModelBuilder(gravity=0.0)
    b.add_rigid_body("equipment", mass=equipment.mass, inertia=equipment.inertia)
    for i, (m, r) in enumerate(zip(equipment.mounts, np.asarray([m.position for m in equipment.mounts])
                                   - np.asarray(equipment.eccentricity))):
        b.add_marker(f"equipment_mount_{i}", "equipment", r)
        b.add_ground_marker(f"carbody_mount_{i}", r)
        b.add_spring_damper(f"mount_{i}", f"carbody_mount_{i}", f"equipment_mount_{i}", stiffness=m.stiffness)
    return np.sort([m.frequency for m in rd.modes(b.finalize()) if m.kind == "oscillatory"])


@case("design.engine", AREA, "the design formulas against the engine's linearised models")
def engine() -> list[Check]:
    """(1) The optimised 4-mount converter's six frequencies (eq. 10) against the engine's modes of
    the same body on the same three-direction mounts (1e-6). (2) An absorber on a modal carbody:
    the built-in frame's first vertical bending alone, a 6400 kg mass on four vertical springs at
    the mounts (x = +-1.2 m on the sole bars), tuned by 1 / sqrt(1 + mu) with mu from the equivalent
    mass 1 / phi^2 there: the engine's two frequencies against the 2-DOF model's (1e-6)."""
    import raildyn as rd
    from raildyn import modal, references
    from raildyn.design import equivalent_mass, free_vibration, tune_absorber

    e = _optimised(4).after
    design = free_vibration(e).frequencies
    computed = _engine_frequencies(e)
    out = [Check("design.engine.six_dof", AREA, "optimised 4-mount converter: max |f_engine / f_eq10 - 1| over the "
                 "six modes", 0.0, float(np.max(np.abs(computed / design - 1))) if computed.size == 6 else np.nan, 1e-6,
                 "raildyn.modes of the equipment on its mounts", kind="consistency")]
    nodes = {f"mount_{k}": (x, y, 0.0) for k, (x, y) in enumerate(((1.2, 1.55), (1.2, -1.55), (-1.2, 1.55),
                                                                    (-1.2, -1.55)))}
    data = modal.frame_carbody(nodes=nodes, modes=5, damping_ratio=0.0).select(modes=["vertical_bending_1"])
    eq = equivalent_mass(data, "vertical_bending_1", list(nodes))
    t = tune_absorber(seeds.SEED002_EQUIPMENT_MASS, eq.mass, float(data.frequencies[0]), "acceleration")
    b = rd.ModelBuilder(gravity=0.0)
    data.add_to(b, "carbody", dofs=[])
    b.add_rigid_body("equipment", mass=t.absorber_mass, dofs=["z"], position=(0.0, 0.0, 0.5))
    for name, pos in nodes.items():
        b.add_marker(f"equipment_{name}", "equipment", (pos[0], pos[1], 0.0))
        b.add_spring_damper(name, f"carbody_{name}", f"equipment_{name}", stiffness=(0.0, 0.0, t.stiffness / 4))
    engine_f = np.sort([m.frequency for m in rd.modes(b.finalize()) if m.kind == "oscillatory"])
    # the absorber joined to the main mass by k2, the main mass to the ground by k1
    two_dof = references.chain_frequencies([t.absorber_mass, eq.mass],
                                           [t.stiffness, eq.mass * (2 * np.pi * t.main_frequency) ** 2])
    out.append(Check("design.engine.absorber", AREA, f"absorber on the frame's bending ({t.main_frequency:.2f} Hz, "
                     f"m_eq = {eq.mass:.0f} kg, mu = {t.mu:.3f}): max |f_engine / f_2dof - 1|", 0.0,
                     float(np.max(np.abs(engine_f / two_dof - 1))) if engine_f.size == 2 else np.nan, 1e-6,
                     "the 2-DOF model with m_eq = 1 / phi^2", kind="consistency"))
    return out


@case("design.seed003", AREA, "seed 003: Klingel's bogie frequency at 350 km/h and the lateral absorber")
def seed003() -> list[Check]:
    """Eq. 1 with the paper's parameters (conicity 0.55, a_b = 1.25 m, r_0 = 0.46 m, d = 0.7465 m,
    350 km/h) gives 10.04 Hz against the quoted 10.2 Hz: a known gap (docs/design.md). The
    tolerance is the quoted value's rounding, 0.05 Hz; the inputs are nominal values (920 mm
    wheels, a 2.5 m wheelbase, the conicity the paper chose). 10.2 Hz needs a conicity of 0.568,
    356 km/h or a_b = 1.22 m; only every printed input rounded the worst way at once (conicity
    0.555, r_0 0.455 m, a_b 1.245 m: +1.3 %) would reach 10.17 Hz. The speed where eq. 1 meets the
    8.7 Hz diamond mode, 303 km/h, against the simulated onset of carbody shaking at 295 km/h
    (§3.2; 5 %, its conicity falling with amplitude). Eq. 13 with Table 4's shape normalised by
    eq. 4 (M_c = 34.9 t without the transformer, L = 25 m; the normalisation itself is a
    consistency check), the 6.5 t transformer at mid-length and f_d = 8.7 Hz, against the optimum of
    the simulated sweep, 7.5 Hz in 0.5 Hz steps (Fig. 17; 0.25 Hz)."""
    from raildyn.design import bogie_frequency, bogie_wavelength, lateral_absorber, mode_shape_function, resonance_speed

    f = bogie_frequency(seeds.SEED003_SPEED, seeds.SEED003_CONICITY, seeds.SEED003_RADIUS, seeds.SEED003_HALF_CONTACT,
                        seeds.SEED003_HALF_WHEELBASE)
    wavelength = bogie_wavelength(seeds.SEED003_CONICITY, seeds.SEED003_RADIUS, seeds.SEED003_HALF_CONTACT,
                                  seeds.SEED003_HALF_WHEELBASE)
    shape = mode_shape_function(seeds.SEED003_CARBODY_MASS)
    t = lateral_absorber(shape, seeds.SEED003_TRANSFORMER, 0.0, seeds.SEED003_DIAMOND)
    return [
        Check("design.seed003.klingel", AREA, "rigid-bogie Klingel frequency at 350 km/h (eq. 1)",
              seeds.SEED003_QUOTED_HUNTING, f, 0.05, "seed 003 §2.2 (10.2 Hz; tolerance: its rounding)", unit="Hz",
              kind="independent", known_gap="eq. 1 with the paper's printed inputs gives 10.04 Hz, 1.6 % below the "
              "quoted 10.2 Hz; 10.2 Hz needs a conicity of 0.568, 356 km/h or a half wheelbase of 1.22 m, which the "
              "paper does not state (docs/design.md)"),
        Check("design.seed003.resonance_speed", AREA, "speed where eq. 1 meets the 8.7 Hz diamond mode", 295.0,
              resonance_speed(seeds.SEED003_DIAMOND, wavelength) * 3.6, 5e-2, "seed 003 §3.2 (simulation)",
              unit="km/h", relative=True, kind="independent"),
        Check("design.seed003.normalisation", AREA, "eq. 4: 2 int (M_c / L) H^2 dx", 1.0, shape.norm(), 1e-12,
              "seed 003 eq. 4 (the normalisation raildyn applies)", kind="consistency"),
        Check("design.seed003.lateral_frequency", AREA, f"f_ey = f_d / sqrt(1 + M_e H^2) (mu = {t.mu:.3f})",
              seeds.SEED003_LATERAL_OPTIMUM, t.frequency, 0.25, "seed 003 Fig. 17 (simulated sweep)", unit="Hz",
              kind="independent"),
    ]
