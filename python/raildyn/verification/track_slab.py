"""Verification of the slab track and the support layers (area ``track``): the plate elements
against Navier's closed form, the free slab's modes, the static fastener and CA mortar forces
against seed 004, the layers' resonances against the periodic chain of the supports, and the
travelling window with a sprung wheel on ballasted and slab track (docs/track.md)."""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.linalg

import raildyn as rd
from raildyn import analysis, references, samples, sensors, track
from raildyn.track import plate
from raildyn.verification import Check, case
from raildyn.verification.harness import expected_shifts, window_against_long_track
from raildyn.verification.track import bracket

AREA = "track"
UIC60 = "UIC60"
G = 9.81


def _undamped_frequencies(model, count: int) -> np.ndarray:
    """Lowest `count` undamped natural frequencies [Hz] of the linearised model."""
    lin = analysis.linearize(model)
    values = scipy.linalg.eigh(lin.K, lin.M, eigvals_only=True, subset_by_index=[0, count - 1])
    return np.sqrt(np.clip(values, 0.0, None)) / (2 * np.pi)


@case("track.slab.plate", AREA, "Kirchhoff plate elements of the slab")
def plate_elements() -> list[Check]:
    """The slab's mesh (40 x 16 ACM elements) with simply supported edges against Navier's
    closed form, f_mn = (pi / 2) ((m / L)^2 + (n / W)^2) sqrt(D / (rho h)); the free slab has three
    rigid-body modes and its first bending mode lies between the free-free beam (E) and plate
    strip (E / (1 - nu^2)) values, 22.373 / (2 pi L^2) sqrt(E h^2 / (12 rho (1 - nu^2)^s)), s = 0, 1."""
    slab = track.SlabParameters()
    mesh = plate.PlateMesh(slab.length, slab.width, *slab.mesh)
    k, m = plate.assemble(mesh, slab.rigidity, slab.poisson_ratio, slab.density * slab.thickness)
    fixed = []
    for j in range(mesh.ny + 1):
        for i in range(mesh.nx + 1):
            node = mesh.node(i, j)
            if i in (0, mesh.nx):  # w = 0 and the slope along the edge dw/dy = 0
                fixed += [3 * node, 3 * node + 2]
            if j in (0, mesh.ny):
                fixed += [3 * node, 3 * node + 1]
    freqs, _ = plate.plate_modes(k, m, 300.0, fixed=np.unique(fixed))
    navier = sorted(references.navier_plate_frequency(slab.length, slab.width, slab.rigidity,
                                                      slab.density * slab.thickness, p, q)
                    for p in range(1, 10) for q in range(1, 5))
    out = [Check(f"track.slab.plate.simply_supported_{i + 1}", AREA, f"simply supported slab, mode {i + 1}",
                 navier[i], float(freqs[i]), 5e-3, "Navier closed form (Kirchhoff plate)", unit="Hz", relative=True,
                 kind="independent")
           for i in range(4)]
    modes = track.slab_modes(slab)
    out.append(Check("track.slab.plate.rigid_modes", AREA, "rigid-body modes of the free slab (below 1 Hz)", 3.0,
                     float(modes.rigid_modes), 0.0, "a free plate: heave, roll, pitch", kind="independent"))
    # per unit width: E I / (rho A) = E h^2 / (12 rho) for the beam, E / (1 - nu^2) for the strip
    beam = references.free_free_bending_frequency(slab.length, slab.youngs_modulus * slab.thickness**2 / 12,
                                                  slab.density)
    strip = beam / np.sqrt(1 - slab.poisson_ratio**2)
    out += bracket("track.slab.plate.first_bending", "position of the free slab's first bending mode between the "
                   "beam (0) and plate-strip (1) values", float((modes.frequencies[0] - beam) / (strip - beam)),
                   f"free-free Euler-Bernoulli beam {beam:.2f} Hz and plate strip {strip:.2f} Hz (Blevins 1979)")
    return out


def _slab_track(slabs, gravity, mortar=track.MortarParameters(), section=UIC60, **kwargs):
    b = rd.ModelBuilder(gravity=gravity)
    st = track.add_slab_track(b, "track", track.rail_section(section) if isinstance(section, str) else section,
                              slabs=slabs, mortar=mortar, **kwargs)
    return b, st


@case("track.slab.static", AREA, "static fastener and CA mortar forces of the slab track")
def slab_static() -> list[Check]:
    """Self-weight of rails (60 kg/m) and slabs with seed 004's 20 mortar points per slab (10 x 2):
    seed 004 reports 382 N per fastener and 4412 N per mortar point on a long track. The seed's g
    and slab mass are not stated: 2500 kg/m^3 and g = 9.81 give 4419 N (tolerance 0.5 %); the
    exact balance of the middle slab, (slab + rail weight over one period) / 20, to 1e-4."""
    section = dataclasses.replace(track.rail_section(UIC60), density=60.0 / track.rail_section(UIC60).area)
    b, st = _slab_track(5, G, track.MortarParameters(grid=(10, 2)), section=section)
    model = b.finalize()
    middle = st.mortar[2]
    fasteners = st.fasteners["left_rail"][20:30]
    r = rd.sample(model, [sensors.force(n, "fz") for n in middle + tuple(fasteners)],
                    initial_state=rd.equilibrium(model))
    mortar = float(np.mean([r.dataset[f"{n}.fz"].values[0] for n in middle]))
    fastener = float(np.mean([r.dataset[f"{n}.fz"].values[0] for n in fasteners]))
    slab = st.slab
    balance = (slab.mass + 2 * 60.0 * slab.period) * G / 20
    return [
        Check("track.slab.static.fastener", AREA, "mean static force of the middle slab's fasteners, 60 kg/m rail",
              382.0, fastener, 1.0 / 382.0 + 1e-3, "seed 004: 382 N for 60 kg/m at 0.65 m", unit="N", relative=True,
              kind="independent"),
        Check("track.slab.static.mortar_seed", AREA, "mean static force per CA mortar point, middle slab, 20 points",
              4412.0, mortar, 5e-3, "seed 004: 4412 N per mortar node", unit="N", relative=True, kind="independent"),
        Check("track.slab.static.mortar_balance", AREA, "mean static force per CA mortar point, middle slab",
              balance, mortar, 1e-4, "(slab + two rails over one 6.5 m period) g / 20", unit="N", relative=True,
              kind="independent"),
    ]


@case("track.layers", AREA, "resonances of the support layers")
def layer_resonances() -> list[Check]:
    """The lowest natural frequency of a long track is that of all supports moving in phase
    (wavenumber -> 0): the chain of one period's masses on its layers. Ballasted (Zhai): rail span,
    half sleeper and ballast on pad, ballast and subgrade, 52.23 Hz (tolerance 0.2 %). A free slab on
    CA mortar: its roll, sqrt(K (1 - 1 / ny^2) / m) (0.2 %). Slab track: two rails over one slab period on 20 pads,
    the slab on the mortar, 175.9 Hz for a rigid slab; the slab's bending between the fastener
    loads and the mortar lowers it by about 1.5 % (tolerance 3 %)."""
    section = track.rail_section(UIC60)
    support = track.BallastedSupport()
    b = rd.ModelBuilder(gravity=0.0)
    rail = track.add_rail(b, "rail", section, spans=60, spacing=0.6, elements_per_span=4)
    track.add_ballasted_supports(b, rail, support)
    ballasted = references.chain_frequencies(
        [section.mass_per_length * 0.6, support.sleeper_mass, support.ballast_mass],
        [support.pad_stiffness, support.ballast_stiffness, support.subgrade_stiffness])
    out = [Check("track.layers.ballasted", AREA, "lowest natural frequency, 36 m of ballasted track",
                 float(ballasted[0]), float(_undamped_frequencies(b.finalize(), 1)[0]), 2e-3,
                 "chain of one support period (Zhai's parameters), k = 0", unit="Hz", relative=True,
                 kind="independent")]
    slab, mortar = track.SlabParameters(), track.MortarParameters()
    k_mortar = mortar.stiffness * slab.length * slab.width
    b = rd.ModelBuilder(gravity=0.0)
    fine = track.MortarParameters(grid=(40, 8))  # the grid's coupling of roll and twist falls as 1 / n^2
    track.add_slab(b, "slab", 0.0, slab, fine)
    # grid points at the centres of nx x ny equal cells: sum y^2 = n W^2 (1 - 1 / ny^2) / 12, so
    # the roll frequency is the heave frequency sqrt(K / m) times sqrt(1 - 1 / ny^2)
    roll = float(np.sqrt(k_mortar / slab.mass * (1 - 1 / fine.grid[1] ** 2)) / (2 * np.pi))
    out.append(Check("track.layers.slab_on_mortar", AREA, "lowest natural frequency of one slab on a 40 x 8 "
                     "mortar grid (roll)", roll, float(_undamped_frequencies(b.finalize(), 1)[0]), 2e-3,
                     "rigid slab on the mortar grid: sqrt(K (1 - 1 / ny^2) / m), K = mortar stiffness x slab area",
                     unit="Hz", relative=True, kind="independent"))
    b, st = _slab_track(4, 0.0, elements_per_span=4)
    rigid = references.chain_frequencies([2 * section.mass_per_length * slab.period, slab.mass],
                                         [2 * slab.fasteners * track.FastenerParameters().stiffness, k_mortar])
    out.append(Check("track.layers.slab_track", AREA, "lowest natural frequency, 26 m of slab track",
                     float(rigid[0]), float(_undamped_frequencies(b.finalize(), 1)[0]), 3e-2,
                     "chain of one slab period with a rigid slab, k = 0", unit="Hz", relative=True,
                     kind="independent"))
    return out


@case("track.window.wheel", AREA, "the travelling window under a sprung wheel, ballasted and slab track")
def window_wheel() -> list[Check]:
    """A sprung wheel (900 kg, 100 kN, contact spring 1.2e9 N/m) at 80 m/s for 0.3 s (24 m), once on a
    long fixed track and once on a short window travelling with it: the wheel-rail force and the
    rail deflection at the contact agree within 1 % (issue 3) of their peak. Ballasted: 24 m window
    vs 60 m; slab: 5 slabs (32.5 m) vs 13 slabs (84.5 m)."""
    speed, duration, load = 80.0, 0.3, 1.0e5
    section = track.rail_section(UIC60)
    channels = [sensors.force("wheel_rail", "fz"), sensors.displacement("wheel_contact", "z")]

    def ballasted(spans, x0):
        b = rd.ModelBuilder(gravity=0.0)
        rail = track.add_rail(b, "rail", section, spans=spans, spacing=0.6, elements_per_span=4)
        track.add_ballasted_supports(b, rail, track.BallastedSupport())
        samples.sprung_wheel(b, rail, x0, speed, load)
        model = b.finalize()
        return model, track.travelling_window(model, rail, "wheel_contact")

    def slab(slabs, x0):
        b, st = _slab_track(slabs, 0.0, elements_per_span=4)
        samples.sprung_wheel(b, st.rails[0], x0, speed, load)
        model = b.finalize()
        return model, track.travelling_window(model, st.rails, "wheel_contact", period_spans=st.period_spans,
                                              bodies=[("track_slab", 1)])

    out = []
    for label, make, (long, short), (x_long, x_short) in (
        ("ballasted", ballasted, (100, 40), (-24.1, -6.1)),  # x0 at the same place relative to the supports
        ("slab", slab, (13, 5), (-19.6, -0.1)),
    ):
        def build(windowed):
            model, window = make(short, x_short) if windowed else make(long, x_long)
            return model, window if windowed else None, None

        # from 0.05 s: after the load's sudden application has rung out
        runs = window_against_long_track(build, channels, duration, after=0.05)
        for channel, key, quantity in (("wheel_rail.fz", "force", "wheel-rail force"),
                                       ("wheel_contact.dis_z", "deflection", "rail deflection")):
            out.append(runs.check(f"track.window.wheel.{label}.{key}", AREA, f"{quantity}, {label}", channel))
        out.append(Check(f"track.window.wheel.{label}.shifts", AREA, f"window shifts over 24 m, {label}",
                         expected_shifts(x_short, speed * duration, runs.window), runs.shifts, 0.0,
                         "one shift per period passed beyond the trigger (hand count)", kind="independent"))
    return out


@case("track.window.wheel_long_run", AREA, "a sprung wheel over 400 m of ballasted track in the window")
def window_long_run() -> list[Check]:
    """The sprung wheel at 350 km/h for 4 s (389 m, 650 window shifts) on ballasted track: the
    fluctuation of the wheel-rail force (fastener passing) is steady, its r.m.s. over the last
    0.5 s equals that over 0.5-1.0 s within 2 %. Without the rail's material damping (beta = 1e-7 s)
    it grows without bound: the ratio is 1459 at 4 s (docs/track.md)."""
    speed = 97.22
    b = rd.ModelBuilder(gravity=0.0)
    rail = track.add_rail(b, "rail", track.rail_section(UIC60), spans=40, spacing=0.6, elements_per_span=4)
    track.add_ballasted_supports(b, rail, track.BallastedSupport())
    samples.sprung_wheel(b, rail, -0.1, speed, 1.0e5)
    model = b.finalize()
    r = rd.simulate(model, 4.0, [sensors.force("wheel_rail", "fz")], integrator={"method": "zhai", "step": 1e-5},
                    output_rate=5000.0, window=track.travelling_window(model, rail, "wheel_contact"))
    t, f = r.dataset["time"].values, r.dataset["wheel_rail.fz"].values
    early, late = f[(t >= 0.5) & (t < 1.0)].std(), f[t >= 3.5].std()
    return [Check("track.window.wheel_long_run.steady", AREA, "r.m.s. fluctuation of the wheel-rail force, "
                  "3.5-4 s over 0.5-1 s", 1.0, float(late / early), 2e-2,
                  "a steady response: fastener passing at constant speed does not grow", relative=True,
                  kind="consistency")]


@case("track.imex.wheel", AREA, "implicit-explicit Newmark (the linear track implicit) against Zhai's method under a "
      "sprung wheel")
def imex_wheel() -> list[Check]:
    """The sprung wheel (900 kg, 100 kN, 1.2e9 N/m) at 350 km/h for 0.3 s on the travelling window
    of slab track (5 slabs) and ballasted track (24 m): `imex_newmark` (the linear track implicit,
    the contact spring's rail side through its tangent; docs/engine.md, "The implicit linear track")
    at h = 5e-5, 1e-4 and 2.5e-4 s against Zhai's method at h = 1e-5 s on the same model. After
    0.05 s: the largest difference of the wheel-rail force over its peak within 1 % (5e-5 s), 2 %
    (1e-4 s) and 8 % (2.5e-4 s: the trapezoidal rule lowers the wheel-on-rail resonance by
    (omega h)^2 / 12, a phase drift), the r.m.s. of its fluctuation (fastener passing) within 2 %,
    3 % and 6 %."""
    speed, duration, load = 97.2, 0.3, 1.0e5
    channels = [sensors.force("wheel_rail", "fz")]

    def slab():
        b, st = _slab_track(5, 0.0, elements_per_span=4)
        samples.sprung_wheel(b, st.rails[0], -0.1, speed, load)
        model = b.finalize()
        return model, track.travelling_window(model, st.rails, "wheel_contact", period_spans=st.period_spans,
                                              bodies=[("track_slab", 1)])

    def ballasted():
        b = rd.ModelBuilder(gravity=0.0)
        rail = track.add_rail(b, "rail", track.rail_section(UIC60), spans=40, spacing=0.6, elements_per_span=4)
        track.add_ballasted_supports(b, rail, track.BallastedSupport())
        samples.sprung_wheel(b, rail, -6.1, speed, load)
        model = b.finalize()
        return model, track.travelling_window(model, rail, "wheel_contact")

    out = []
    for label, build in (("slab", slab), ("ballasted", ballasted)):
        model, window = build()
        ref = rd.simulate(model, duration, channels, integrator={"method": "zhai", "step": 1e-5}, output_rate=2000.0,
                          window=window)
        keep = ref.dataset["time"].values >= 0.05
        a = ref.dataset["wheel_rail.fz"].values[keep]
        # 2.5e-4 s: the contact's rail side implicit (issue 16; diverged before); the trapezoidal
        # rule lowers the wheel-on-rail resonance by (omega h)^2 / 12, a phase drift
        for step, peak_tol, rms_tol in ((5e-5, 1e-2, 2e-2), (1e-4, 2e-2, 3e-2), (2.5e-4, 8e-2, 6e-2)):
            r = rd.simulate(model, duration, channels, integrator={"method": "imex_newmark", "step": step},
                            output_rate=2000.0, window=window)
            f = r.dataset["wheel_rail.fz"].values[keep]
            tag = f"track.imex.wheel.{label}.h{step:.0e}".replace("-0", "-")
            source = "Zhai's method at h = 1e-5 s on the same model (track.window.wheel)"
            out.append(Check(f"{tag}.force", AREA, f"max |imex - zhai| / max |zhai|, wheel-rail force, {label}, "
                             f"h = {step:g} s", 0.0, float(np.max(np.abs(f - a)) / np.max(np.abs(a))), peak_tol, source,
                             kind="consistency"))
            out.append(Check(f"{tag}.fluctuation", AREA, f"r.m.s. of the wheel-rail force fluctuation, imex over zhai, "
                             f"{label}, h = {step:g} s", 1.0, float(f.std() / a.std()), rms_tol, source, relative=True,
                             kind="consistency"))
    return out


@case("track.imex.flagship_step", AREA, "the flagship (two-point S1002/60E1 contact, slab track) at 4e-4 s, and at "
      "1e-3 s with gamma = 0.51, against Zhai's method")
def imex_flagship_step() -> list[Check]:
    """The shipped flagship case (the CRH3-type car at 350 km/h on CRTS II slab track, TB/T 3352,
    S1002 on 60E1 with each wheel's second contact point) over 100 m with `imex_newmark` against
    Zhai's method at 1e-5 s on the same case, all sampled at 500 Hz:

    - at h = 4e-4 s (the default gamma = 1/2). With the contacts' Hertz tangent alone this step
      diverged at 0.275 s (a lightly loaded second point whose penetration changes within a step by
      as much as it is); with the Hertz law solved within the step (docs/engine.md, "Hertz contacts
      solved to their law within the step") it runs;
    - at h = 1e-3 s with gamma = 0.51, beta = (gamma + 1/2)^2 / 4, the real-time configuration of
      docs/track.md ("Performance"). Before the wheelsets and axle boxes were solved as stiff groups
      and the blocks in sequence (docs/engine.md) it diverged at once; with gamma = 1/2 it runs but
      its undamped high-frequency content loads the second contact points (11 % of the time over
      1 km against 1.2 % at 1e-4 s).

    Over the run's second half the r.m.s. of the 16 Q channels' fluctuation is within 1 % of Zhai's
    at 4e-4 s and 3 % at 1e-3 s (the accuracy docs/track.md states for that step), the mean sum of
    Q over the weight within 1e-3 of it, the largest Q within 5 %."""
    from raildyn.case import flagship_case

    def answer(integrator: dict) -> tuple[float, float, float]:
        case = flagship_case().override({"run": {"distance": 100.0}, "solver": integrator, "outputs": {"rate": 500.0}})
        built = case.build()
        r = rd.simulate(built.model, 100.0 / case.run.speed, built.sensors, integrator=case.integrator(),
                        output_rate=case.outputs.rate, initial_state=built.start, window=built.window)
        q = np.array([r.dataset[n].values for n in r.dataset.data_vars if n.endswith(".Q")])
        late = q[:, q.shape[1] // 2:]
        p = case.vehicle_parameters()
        mass = p.carbody.mass + 2 * p.bogie.mass + 4 * p.wheelset.mass + sum(e.mass for e in p.equipment)
        mass += 8 * p.axle_box.mass if p.axle_box is not None else 0.0
        fluctuation = float(np.sqrt(np.mean((late - late.mean(axis=1, keepdims=True)) ** 2)))
        return float(late.sum(axis=0).mean() / (mass * 9.81)), fluctuation, float(q.max())

    z_sum, z_rms, z_max = answer({"method": "zhai", "step": 1e-5})
    source = "Zhai's method at h = 1e-5 s on the same case"
    out = []
    for tag, label, integrator, rms_tol in (
            ("", "imex 4e-4 s", {"method": "imex_newmark", "step": 4e-4}, 1e-2),
            (".h1e-3", "imex 1e-3 s, gamma 0.51",
             {"method": "imex_newmark", "step": 1e-3, "gamma": 0.51, "beta": 1.01 ** 2 / 4.0}, 3e-2)):
        i_sum, i_rms, i_max = answer(integrator)
        name = f"track.imex.flagship_step{tag}"
        out += [
            Check(f"{name}.sum_q", AREA, f"mean sum of Q over the weight, {label} less Zhai 1e-5 s",
                  0.0, i_sum - z_sum, 1e-3, source, kind="consistency"),
            Check(f"{name}.fluctuation", AREA, f"r.m.s. Q fluctuation, {label} over Zhai 1e-5 s",
                  1.0, i_rms / z_rms, rms_tol, source, relative=True, kind="consistency"),
            Check(f"{name}.max_q", AREA, f"largest Q, {label} over Zhai 1e-5 s", 1.0, i_max / z_max,
                  5e-2, source, relative=True, kind="consistency"),
        ]
    return out


@case("track.imex.stiff_pads", AREA, "imex_newmark on ROSE's stiff, damped pads far beyond the explicit limit")
def imex_stiff_pads() -> list[Check]:
    """ROSE's track (peer-cases.md 1.2: Euler-Bernoulli rail of 54.7 kg/m, consistent mass, 0.3 m
    elements; pads 750 MN/m and 750 kN s/m, sleepers 140 kg, soil 79.2 MN/m) under a 90.7 kN
    Hertz wheel (C_H = 1.152e9 N/m^1.5) at 140 km/h over 0.2 s: the pad on a rail node of 16.4 kg
    plus 2.5 kg of pad has omega = 6.3e3 rad/s and c / m = 4.0e4 1/s, so an explicit pad needs
    omega h < 2 and c h / m < 2, h < 5e-5 s. With the rail
    and its sleepers one implicit block, `imex_newmark` at ROSE's own 2.5e-4 s gives the wheel's
    contact force of the run at 5e-6 s (r.m.s. of its fluctuation within 1 %, mean within 1e-4);
    with the pads explicit (`implicit_track: false`) the same run diverges (a known property of
    the scheme before issue 16, checked here so that the gain is measured, not assumed)."""
    from raildyn import contact, irregularity

    b = rd.ModelBuilder(gravity=0.0)
    section = track.RailSection(name="ROSE", area=69.6e-4, second_moment_y=2.24e-5, second_moment_z=2.24e-5,
                                torsion_constant=1e-6, youngs_modulus=210e9, shear_modulus=81e9, density=7860.0,
                                shear_coefficient=0.4)
    support = track.PadSleeperSupport()
    rail = track.add_rail(b, "rail", section, spans=60, spacing=0.6, elements_per_span=2, x0=0.0,
                          beam="euler_bernoulli", mass="consistent", rotary_inertia=False,
                          support_mass=support.pad_mass / 2, material_damping=0.0)
    track.add_pad_sleeper_supports(b, rail, support)
    load, speed = 90742.5, 140 / 3.6
    b.add_rigid_body("wheel", mass=1500.0, dofs=["z"], position=(10.0, 0.0, -0.5))
    top = b.add_marker("wheel_cg", "wheel")
    b.add_constant_force("wheel_load", top, (0, 0, load))
    constant = contact.hertz_constant(9.1e-7)
    point = track.add_rail_point(b, "wheel_point", rail, 10.0, speed)
    profile = irregularity.cosine_sum_irregularity(irregularity.rose_irregularity(), 9.0, 10.0 + 0.2 * speed + 1.0,
                                                   name="rose")
    name = contact.add_hertz_contact(b, "wheel_rail", point, top, constant, irregularity=profile)
    model = b.finalize()
    start = model.state()
    start["wheel.z"] = contact.static_compression(load, constant)
    state = analysis.equilibrium(model, start)
    channels = [sensors.force(name, "N")]

    def force(step: float, implicit: bool = True):
        r = rd.simulate(model, 0.2, channels, initial_state=state, output_rate=4000.0,
                        integrator={"method": "imex_newmark", "step": step, "implicit_track": implicit})
        return r.dataset[f"{name}.N"].values

    ref, f = force(5e-6), force(2.5e-4)
    source = "imex_newmark at h = 5e-6 s on the same model (ROSE-DD140's track, bench/peers/rose_dd140.py)"
    out = [Check("track.imex.stiff_pads.fluctuation", AREA, "r.m.s. of the contact force's fluctuation at h = 2.5e-4 s "
                 "over that at 5e-6 s", 1.0, float(f.std() / ref.std()), 1e-2, source, relative=True, kind="consistency"),
           Check("track.imex.stiff_pads.mean", AREA, "mean contact force at h = 2.5e-4 s over that at 5e-6 s", 1.0,
                 float(f.mean() / ref.mean()), 1e-4, source, relative=True, kind="consistency")]
    try:
        force(2.5e-4, implicit=False)
        diverged = 0.0
    except rd.DivergenceError:
        diverged = 1.0
    out.append(Check("track.imex.stiff_pads.explicit_diverges", AREA, "the same run with the pads explicit "
                     "(implicit_track: false) diverges (1) at h = 2.5e-4 s", 1.0, diverged, 0.0,
                     "central difference's limits omega h < 2 and c h / m < 2: omega h = 1.6 and c h / m = 9.9 "
                     "for the pad on the rail node", kind="consistency"))
    return out
