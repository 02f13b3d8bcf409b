"""Slab track and rigid track from Python (docs/track.md, "Slab track"): building, input
errors, sensor channels (mortar and fastener forces, slab accelerations), the receptance, the
window's shift of the slab bodies. The physics references are in the verification manual
(raildyn.verification.track_slab)."""

import numpy as np
import pytest

import raildyn as rd
from raildyn import samples, sensors, track


def _slab_track(slabs=3, gravity=0.0, **kwargs):
    b = rd.ModelBuilder(gravity=gravity)
    st = track.add_slab_track(b, "track", track.rail_section("UIC60"), slabs=slabs, elements_per_span=2, **kwargs)
    return b, st


def test_slab_track_layout_and_names():
    b, st = _slab_track()
    model = b.finalize()
    modes = st.modes.frequencies.size
    assert st.slabs == ("track_slab0", "track_slab1", "track_slab2")
    assert [r.name for r in st.rails] == ["left_rail", "right_rail"] and [r.y for r in st.rails] == [-0.75, 0.75]
    assert len(st.fasteners["left_rail"]) == 30 and len(st.mortar[1]) == 80
    assert model.num_coordinates == 2 * 2 * (30 * 2 - 1) + 3 * (3 + modes)
    # the fasteners sit every 0.65 m, half a span in from the period's ends
    assert np.allclose(st.rails[0].x[list(st.rails[0].support_nodes)], -9.75 + 0.325 + 0.65 * np.arange(30))
    assert st.slab_x(1) == pytest.approx(0.0)
    # the slab's modes reach the cut-off and no further
    assert st.modes.frequencies[-1] <= 1000.0 < track.slab_modes(track.SlabParameters(max_frequency=1200.0)).frequencies[-1]


@pytest.mark.parametrize("field, value, match", [
    ("thickness", 0.0, r"slab: field 'thickness' = 0.0 is invalid: expected a finite value > 0"),
    ("poisson_ratio", 0.6, r"field 'poisson_ratio' = 0.6"),
    ("mesh", (40, 0), r"field 'mesh' = \(40, 0\) is invalid: expected integers 1..400"),
    ("rail_offset", 1.4, r"field 'rail_offset' = 1.4 is invalid: expected less than half the width"),
])
def test_bad_slab_parameters_are_named(field, value, match):
    import dataclasses

    with pytest.raises(rd.ModelError, match=match):
        _slab_track(slab=dataclasses.replace(track.SlabParameters(), **{field: value}))


def test_bad_mortar_and_slab_count_are_named():
    with pytest.raises(rd.ModelError, match=r"mortar: field 'stiffness' = -1.0"):
        _slab_track(mortar=track.MortarParameters(stiffness=-1.0))
    with pytest.raises(rd.ModelError, match=r"field 'slabs' = 0 is invalid"):
        _slab_track(slabs=0)


def test_slab_channels_under_a_moving_wheel():
    """Mortar and fastener forces and the slab's acceleration are ordinary sensor channels; under
    a wheel the mortar below it carries more than the rest and the slab moves."""
    b, st = _slab_track(gravity=0.0)
    samples.sprung_wheel(b, st.rails[0], -2.0, 50.0, 1e5)
    model = b.finalize()
    mortar = st.mortar[1]
    channels = ([sensors.force(n, "fz") for n in mortar] + [sensors.force(st.fasteners["left_rail"][13], "fz"),
                sensors.acceleration("track_slab1_seat0_3", "z"), sensors.force("wheel_rail", "fz")])
    r = rd.simulate(model, 0.04, channels, integrator={"method": "zhai", "step": 1e-5}, output_rate=5000.0)
    ds = r.dataset
    total = sum(ds[f"{n}.fz"].values[-1] for n in mortar)
    assert 0.2e5 < total < 1.0e5  # the middle slab takes a share of the wheel load (the rest: neighbours, inertia)
    assert np.max(np.abs(ds["track_slab1_seat0_3.acc_z"].values)) > 0.1
    assert ds["track_slab1_seat0_3.acc_z"].attrs["units"] == "m/s^2"
    assert ds["left_rail_fastener13.fz"].values.max() > 1e4


def test_slab_receptance_has_the_layers_resonance():
    """The point receptance of the rail on slab track peaks near the lowest track mode (the
    rail-on-pad and slab-on-mortar chain, 176 Hz for a rigid slab) and exceeds the static
    compliance there (light pad damping, 5 kN s/m, so that the peak stands out)."""
    b, st = _slab_track(slabs=3, fastener=track.FastenerParameters(60e6, 5e3))
    model = b.finalize()
    freqs = np.linspace(20.0, 400.0, 191)
    h = np.abs(track.receptance(model, st.rails[0], 0.325, [0.325], freqs)[:, 0])
    peak = freqs[np.argmax(h)]
    assert 140.0 < peak < 200.0
    assert h.max() > 2 * h[0]


def test_window_shifts_slab_bodies_by_one_slab():
    b, st = _slab_track(slabs=4)
    track.add_rail_point(b, "p", st.rails[0], 0.0, 10.0)
    model = b.finalize()
    w = track.travelling_window(model, st.rails, "p", period_spans=st.period_spans, bodies=[("track_slab", 1)])
    names = model.coordinate_names
    source = {names[i]: names[j] for i, j in enumerate(w.from_index)}
    assert w.period == pytest.approx(6.5)
    assert source["track_slab0.mode3"] == "track_slab1.mode3" and source["track_slab3.z"] == "track_slab3.z"
    assert source["right_rail.w[0]"] == "right_rail.w[20]"  # 10 spans of 2 elements
    with pytest.raises(rd.ModelError, match="period_spans"):
        track.travelling_window(model, st.rails, "p", period_spans=0)


def test_rigid_track_point_is_fixed():
    """On rigid track the wheel-rail force is the axle load in equilibrium and the rail point
    does not move; the track adds no coordinates."""
    b = rd.ModelBuilder(gravity=0.0)
    left, _ = track.rigid_rails()
    samples.sprung_wheel(b, left, 0.0, 80.0, 1e5)
    model = b.finalize()
    assert model.num_coordinates == 1
    state = rd.equilibrium(model)
    assert state["wheel.z"] == pytest.approx(1e5 / 1.2e9, rel=1e-9)
    r = rd.sample(model, [sensors.force("wheel_rail", "fz"), sensors.displacement("wheel_contact", "z")],
                    initial_state=state)
    assert r.dataset["wheel_rail.fz"].values[0] == pytest.approx(1e5, rel=1e-9)
    assert r.dataset["wheel_contact.dis_z"].values[0] == 0.0
    with pytest.raises(rd.ModelError, match="expected a Rail or a RigidRail"):
        track.add_rail_point(b, "q", "rail", 0.0, 1.0)


@pytest.mark.parametrize("kind", ["ballasted", "slab"])
def test_rail_in_3d_on_ballasted_and_slab_track(kind):
    """A rail in 3D on ballasted or slab track is held laterally and in roll: a static lateral load
    has an equilibrium, the lateral restraints add up to it (global balance, 1e-8), and a vertical
    load deflects the 3D track as the vertical one: exactly on ballasted track (planes uncoupled,
    1e-9); on slab track to 1e-5, since the slab rolls under a load on one rail and twists the
    rail through the pad's roll stiffness (6e-7 measured)."""
    def build(lateral, load):
        b = rd.ModelBuilder(gravity=0.0)
        section = track.rail_section("UIC60")
        if kind == "slab":
            st = track.add_slab_track(b, "track", section, slabs=3, elements_per_span=2, lateral=lateral)
            rail, restraints = st.rails[0], st.fasteners["left_rail"]
        else:
            rail = track.add_rail(b, "rail", section, spans=30, spacing=0.6, elements_per_span=2, lateral=lateral)
            restraints = track.add_ballasted_supports(b, rail, track.BallastedSupport())["lateral"]
        node = rail.support_nodes[len(rail.support_nodes) // 2]
        b.add_structure_node_marker("p", rail.name, rail.node(node))
        b.add_constant_force("load", "p", load)
        model = b.finalize()
        state = rd.equilibrium(model)
        r = rd.sample(model, [sensors.force(n, "fy") for n in restraints], initial_state=state) \
            if lateral else None
        return state, r, rail, node, restraints

    state, r, rail, node, restraints = build(True, (0.0, 5e4, 0.0))
    assert state[f"{rail.name}.v[{node}]"] > 1e-5
    total = sum(float(r.dataset[f"{n}.fy"].values[0]) for n in restraints)
    assert abs(total) == pytest.approx(5e4, rel=1e-8)
    vertical, *_ = build(False, (0.0, 0.0, 1e5))
    three_d, *_ = build(True, (0.0, 0.0, 1e5))
    assert three_d[f"{rail.name}.w[{node}]"] == pytest.approx(vertical[f"{rail.name}.w[{node}]"],
                                                              rel=1e-5 if kind == "slab" else 1e-9)


def test_imex_blocks_in_sequence_on_slab_track():
    """imex_newmark's settings `sequential_blocks` and `implicit_stiff_couplings` reach the core
    (docs/engine.md, "Blocks in sequence", "Stiff groups"), and the statistics name the couplings
    (absent when split at the predictor). A sprung wheel (100 kN) at 350 km/h over three slabs at
    h = 1e-3 s with the pads solved in sequence follows Zhai's method at 1e-5 s on the same model
    within 10 % of the force's peak over 60 ms (measured 6.0 %: the trapezoidal rule's phase error
    on the wheel-on-rail mode excited by the load's sudden start). Consistency check."""
    b, st = _slab_track(gravity=0.0)
    samples.sprung_wheel(b, st.rails[0], -2.0, 97.2, 1e5)
    model = b.finalize()
    channels = [sensors.force("wheel_rail", "fz")]
    reference = rd.simulate(model, 0.06, channels, output_rate=1000.0, integrator={"method": "zhai", "step": 1e-5})
    runs = {}
    for sequential in (True, False):
        runs[sequential] = rd.simulate(model, 0.06, channels, output_rate=1000.0,
                                       integrator={"method": "imex_newmark", "step": 1e-3, "gamma": 0.51,
                                                   "beta": 1.01 ** 2 / 4, "sequential_blocks": sequential})
    on, off = runs[True].statistics, runs[False].statistics
    assert on["sequential_blocks"] == 1.0 and on["implicit_block_couplings"] > 0
    assert off["sequential_blocks"] == 0.0 and off["implicit_block_couplings"] == 0
    assert on["implicit_stiff_couplings"] == 1.0
    z = reference.dataset["wheel_rail.fz"].values
    f = runs[True].dataset["wheel_rail.fz"].values
    assert np.max(np.abs(f - z)) < 0.1 * np.max(np.abs(z))
