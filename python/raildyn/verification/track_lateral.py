"""Verification of the rail in 3D (area ``track``): lateral bending against the beam on elastic
foundation and the lateral pinned-pinned resonance, torsion against the free-free shaft, a slow
moving lateral load against the static deflection, and vertical bending unchanged by the lateral
coordinates (docs/track.md, "Rail: lateral bending and torsion")."""

from __future__ import annotations

import dataclasses

import numpy as np

import raildyn as rd
from raildyn import analysis, references, sensors, track
from raildyn.verification import Check, case
from raildyn.verification.track import point_receptance_peak

AREA = "track"
UIC60 = "UIC60"
LATERAL_LOAD = 5.0e4  # N, a large wheel's lateral force
VERTICAL_LOAD = 1.0e5  # N
SPACING = 0.65  # m
LATERAL_FASTENER = 30e6  # N/m, reference README: typical fastener lateral stiffness


def _loaded_rail_3d(section, spacing, elements_per_span, fastener, load, node_offset=0, spans=None, length=24.0):
    """A rail in 3D on fasteners with a static wrench `load` (fx, fy, fz) at a node near its centre
    (`node_offset` nodes after the middle support): the equilibrium state, the rail and the node."""
    b = rd.ModelBuilder(gravity=0.0)
    spans = int(round(length / spacing)) if spans is None else spans
    rail = track.add_rail(b, "rail", section, spans=spans, spacing=spacing, elements_per_span=elements_per_span,
                          lateral=True)
    track.add_fasteners(b, rail, fastener)
    node = rail.support_nodes[len(rail.support_nodes) // 2] + node_offset
    b.add_structure_node_marker("load_point", "rail", rail.node(node))
    b.add_constant_force("load", "load_point", load)
    return rd.equilibrium(b.finalize()), rail, node


@case("track.lateral.boef", AREA, "rail in 3D on lateral fasteners under a static lateral point load")
def lateral_beam_on_elastic_foundation() -> list[Check]:
    """Euler-Bernoulli limit (shear made rigid) of UIC60 in lateral bending, fasteners of 30 MN/m
    every 0.65 m smeared to k = 30 MN/m / 0.65 m and placed every 0.65 / 8 m: Hetenyi's closed form
    with E I_z (beta = 1.81 /m)."""
    uic60 = track.rail_section(UIC60)
    modulus = LATERAL_FASTENER / SPACING  # N/m^2
    # Hetenyi's beam in the lateral plane: the closed form with E I_z in place of E I_y
    lateral_plane = dataclasses.replace(uic60, second_moment_y=uic60.second_moment_z)
    v_ref, m_ref = references.beam_on_elastic_foundation(lateral_plane, modulus, LATERAL_LOAD, np.array([0.0]))
    eb = dataclasses.replace(uic60, shear_coefficient=1e6)
    dense = SPACING / 8
    fastener = track.FastenerParameters(stiffness=60e6 / 8, damping=0.0, lateral_stiffness=modulus * dense,
                                        lateral_damping=0.0)
    state, _, node = _loaded_rail_3d(eb, dense, 1, fastener, (0.0, LATERAL_LOAD, 0.0))
    v = state[f"rail.v[{node}]"]
    q_left = [state[f"rail.v[{node - 1}]"], state[f"rail.theta[{node - 1}]"], v, state[f"rail.theta[{node}]"]]
    moment = track.element_end_moment(dataclasses.replace(eb, second_moment_y=eb.second_moment_z), dense, q_left)
    source = "Hetenyi (1946) beam on elastic foundation with E I_z, k = 30 MN/m / 0.65 m"
    return [
        Check("track.lateral.boef.deflection_euler_bernoulli", AREA, "lateral deflection under 50 kN, shear-rigid "
              "UIC60, dense lateral supports", float(v_ref[0]), v, 1e-3, source, unit="m", relative=True,
              kind="independent"),
        Check("track.lateral.boef.moment_euler_bernoulli", AREA, "lateral bending moment under 50 kN, same model",
              float(m_ref[0]), moment, 5e-3, source + "; M = P / (4 beta)", unit="N m", relative=True,
              kind="independent"),
        Check("track.lateral.boef.no_vertical", AREA, "max |w| / v(0) under the lateral load (planes uncoupled)",
              0.0, max(abs(state[f"rail.w[{i}]"]) for i in range(node - 8, node + 9)) / abs(v), 1e-12,
              "uncoupled bending planes about principal axes (shear-centre offset neglected): an identity of the "
              "implementation", kind="consistency"),
    ]


@case("track.lateral.pinned_pinned", AREA, "lateral pinned-pinned resonance of the rail")
def lateral_pinned_pinned() -> list[Check]:
    """Mid-span lateral receptance of UIC60 on fasteners (lateral 30 MN/m, 50 kN s/m): its peak at
    the lateral pinned-pinned frequency, the Timoshenko dispersion with I_z at k = pi / a."""
    section = track.rail_section(UIC60)
    out = []
    for spacing in (0.60, 0.625, 0.65):
        b = rd.ModelBuilder(gravity=0.0)
        rail = track.add_rail(b, "rail", section, spans=30, spacing=spacing, lateral=True)
        track.add_fasteners(b, rail, track.FastenerParameters())
        model = b.finalize()
        node = rail.support_nodes[15] + rail.elements_per_span // 2  # mid-span at the centre
        lin = analysis.linearize(model)
        theory = references.pinned_pinned_frequency(section, spacing, second_moment=section.second_moment_z)
        fine = point_receptance_peak(lin, model.coordinate_index(f"rail.v[{node}]"), theory)
        out.append(Check(f"track.lateral.pinned_pinned.span={spacing:g}", AREA,
                         f"mid-span lateral receptance peak, UIC60 on fasteners every {spacing:g} m", theory, fine,
                         1e-2, "Timoshenko beam with I_z, wavenumber pi / span", unit="Hz", relative=True,
                         kind="independent"))
    return out


def free_torsion_frequency(section, length: float, order: int = 1) -> float:
    """Natural frequency of a free-free (or clamped-clamped) rail in uniform torsion,
    f_n = n / (2 L) sqrt(G J / (rho I_p)) [Hz] (raildyn.references.rod_frequency)."""
    return references.rod_frequency(length, section.torsional_stiffness, section.density * section.polar_moment, order)


@case("track.torsion", AREA, "torsional vibration of a free rail")
def torsion() -> list[Check]:
    """A free-free UIC60 rail of 6.5 m (80 elements, no supports): its first two torsional modes
    (the modes whose kinetic energy is in phi) against the uniform shaft, f_n = n / (2 L)
    sqrt(G J / (rho I_p)), 59.8 Hz and 119.6 Hz. The lumped linear elements lower them by
    (pi n / (2 N))^2 / 6 = 6e-5 n^2."""
    from scipy.linalg import eigh

    section = track.rail_section(UIC60)
    b = rd.ModelBuilder(gravity=0.0)
    rail = track.add_rail(b, "rail", section, spans=10, spacing=SPACING, lateral=True)
    model = b.finalize()
    lin = analysis.linearize(model)
    values, vectors = eigh(lin.K, lin.M)
    phi = np.array([name.startswith("rail.phi[") for name in model.coordinate_names])
    kinetic = vectors**2 * np.diag(lin.M)[:, None]
    share = kinetic[phi].sum(axis=0) / kinetic.sum(axis=0)
    frequencies = np.sqrt(np.clip(values, 0.0, None)) / (2 * np.pi)
    torsional = frequencies[(share > 0.999) & (frequencies > 1.0)]
    length = float(rail.x[-1] - rail.x[0])
    out = []
    for n in (1, 2):
        out.append(Check(f"track.torsion.free_free.mode{n}", AREA, f"torsional mode {n} of a free-free UIC60 rail "
                         f"of {length:g} m", free_torsion_frequency(section, length, n), float(torsional[n - 1]),
                         5e-3, "uniform shaft in torsion, n / (2 L) sqrt(G J / (rho I_p)), I_p = I_y + I_z",
                         unit="Hz", relative=True, kind="independent"))
    out.append(Check("track.torsion.free_free.rigid_modes", AREA, "modes below 1 Hz of the free rail in 3D", 5.0,
                     float(np.sum(frequencies < 1.0)), 0.0, "a free beam without axial motion: heave, pitch, "
                     "sway, yaw and roll are rigid", kind="independent"))
    return out


def _moving_lateral_run(speed, x0, duration, spacing=0.6, elements_per_span=4):
    """A 50 kN lateral load moving at `speed` over a UIC60 rail in 3D on fasteners (Zhai, h = 1e-5 s)."""
    section = track.rail_section(UIC60)
    b = rd.ModelBuilder(gravity=0.0)
    rail = track.add_rail(b, "rail", section, spans=40, spacing=spacing, elements_per_span=elements_per_span,
                          lateral=True)
    track.add_fasteners(b, rail, track.FastenerParameters())
    b.add_moving_marker("load_point", "rail", x0=x0, speed=speed)
    b.add_constant_force("load", "load_point", (0, LATERAL_LOAD, 0))
    r = rd.simulate(b.finalize(), duration, [sensors.displacement("load_point", "y")],
                    integrator={"method": "zhai", "step": 1e-5}, output_rate=1e4)
    return r.dataset["time"].values, r.dataset["load_point.dis_y"].values


@case("track.lateral.moving_load", AREA, "a lateral load moving along the rail in 3D")
def lateral_moving_load() -> list[Check]:
    """Quasi-static: a 50 kN lateral load at 5 m/s (a span in 0.12 s, far below the lateral
    rail-on-pad resonance near 145 Hz): the lateral deflection under it, over a support and at
    mid-span, equals the static deflection of the same rail with the load on that node."""
    speed, x0 = 5.0, -1.5
    t, v = _moving_lateral_run(speed, x0, 0.38)
    section = track.rail_section(UIC60)
    out = []
    for label, x, offset in (("over_support", 0.0, 0), ("mid_span", 0.3, 2)):  # both are nodes of the rail
        static, _, node = _loaded_rail_3d(section, 0.6, 4, track.FastenerParameters(), (0.0, LATERAL_LOAD, 0.0),
                                          node_offset=offset, spans=40)
        out.append(Check(f"track.lateral.moving_load.quasi_static.{label}", AREA,
                         f"lateral deflection under a 50 kN lateral load moving at 5 m/s, {label.replace('_', ' ')} "
                         f"(x = {x:g} m)", static[f"rail.v[{node}]"], float(np.interp((x - x0) / speed, t, v)), 2e-3,
                         "static deflection of the same rail (equilibrium, load on the node)", unit="m",
                         relative=True, kind="consistency"))
    return out


@case("track.lateral.vertical_unchanged", AREA, "vertical bending of a rail in 3D equals the vertical rail")
def vertical_unchanged() -> list[Check]:
    """The lateral coordinates do not touch vertical bending: the static deflection line under a
    100 kN vertical load, and the deflection under a 100 kN load moving at 20 m/s (Zhai, 0.05 s),
    agree between a vertical rail and the same rail in 3D."""
    section = track.rail_section(UIC60)

    def build(lateral, moving):
        b = rd.ModelBuilder(gravity=0.0)
        rail = track.add_rail(b, "rail", section, spans=20, spacing=0.6, elements_per_span=4, lateral=lateral)
        track.add_fasteners(b, rail, track.FastenerParameters())
        if moving:
            b.add_moving_marker("load_point", "rail", x0=-1.0, speed=20.0)
        else:
            b.add_structure_node_marker("load_point", "rail", rail.node(rail.support_nodes[10] + 1))
        b.add_constant_force("load", "load_point", (0, 0, VERTICAL_LOAD))
        return b.finalize(), rail

    lines = []
    for lateral in (False, True):
        model, rail = build(lateral, moving=False)
        state = rd.equilibrium(model)
        lines.append(np.array([state[f"rail.w[{i}]"] for i in range(rail.x.size)]))
    runs = []
    for lateral in (False, True):
        model, _ = build(lateral, moving=True)
        r = rd.simulate(model, 0.05, [sensors.displacement("load_point", "z")], integrator={"method": "zhai",
                        "step": 1e-5}, output_rate=1e4)
        runs.append(r.dataset["load_point.dis_z"].values)
    return [
        Check("track.lateral.vertical_unchanged.static", AREA, "max |w_3D - w_vertical| / max |w|, static deflection "
              "line under 100 kN", 0.0, float(np.max(np.abs(lines[1] - lines[0])) / np.max(np.abs(lines[0]))), 1e-9,
              "the vertical rail (same section, fasteners, load)", kind="consistency"),
        Check("track.lateral.vertical_unchanged.moving", AREA, "max |w_3D - w_vertical| / max |w| under a 100 kN load "
              "moving at 20 m/s", 0.0, float(np.max(np.abs(runs[1] - runs[0])) / np.max(np.abs(runs[0]))), 1e-9,
              "the vertical rail (same section, fasteners, load, integrator)", kind="consistency"),
    ]
