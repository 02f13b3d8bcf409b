"""One travel per model (issue 14 item 6): rail points and contacts read the model's speed, and a
speed given to one of them that disagrees is an error naming both; the constant-force element."""

import numpy as np
import pytest

import raildyn as rd
from raildyn import contact, sensors, track


def _setup():
    from raildyn.contact import geometry

    setup = geometry.WheelsetOnTrack(contact.conical_wheel(0.05), contact.inclined(contact.rail_60e1(), 1 / 40))
    return setup, contact.contact_table(setup, np.linspace(-0.006, 0.006, 61))


def _wheelset(b):
    b.add_rigid_body("ws", mass=1813.0, inertia=(1120.0, 112.0, 1120.0), dofs=["y", "z", "roll"])
    b.add_marker("axle", "ws")


def test_contacts_at_different_speeds_are_refused_naming_both():
    """Before, each contact kept its own speed and the creepages of one of them were silently
    wrong; now finalize names both contacts and both speeds."""
    setup, table = _setup()
    b = rd.ModelBuilder()
    _wheelset(b)
    left, right = track.rigid_rails()
    track.add_rail_point(b, "rail_right", right, 0.0, 30.0)
    track.add_rail_point(b, "rail_left", left, 0.0, 31.0)  # ground markers on rigid track: no speed of their own
    contact.add_wheel_rail_contact(b, "contact_right", "rail_right", "axle", setup, table, "right", 30.0)
    contact.add_wheel_rail_contact(b, "contact_left", "rail_left", "axle", setup, table, "left", 31.0)
    with pytest.raises(rd.ModelError) as err:
        b.finalize()
    message = str(err.value)
    assert "'contact_left'" in message and "31 m/s" in message
    assert "'contact_right'" in message and "30 m/s" in message


def test_a_rail_point_and_a_contact_must_agree():
    """A moving rail point on a flexible rail at 10 m/s and its contact at 20 m/s."""
    setup, table = _setup()
    b = rd.ModelBuilder()
    rail = track.add_rail(b, "rail", track.rail_section("UIC60"), spans=10, spacing=0.6, elements_per_span=2)
    _wheelset(b)
    track.add_rail_point(b, "rail_right", rail, 1.0, 10.0)
    contact.add_wheel_rail_contact(b, "contact_right", "rail_right", "axle", setup, table, "right", 20.0)
    with pytest.raises(rd.ModelError, match=r"contact_right.*20 m/s.*moving marker 'rail_right', 10 m/s"):
        b.finalize()


def test_set_speed_is_the_travel_of_every_element_given_none():
    """set_speed(V) once: the moving rail point sits at x0 + V t (the contact.s rail point) and the
    contact's distance output is distance0 + V t (exact, 1e-12 m); a speed given to an element must
    equal V; set_speed twice is refused."""
    setup, table = _setup()
    v = 25.0
    b = rd.ModelBuilder()
    rail = track.add_rail(b, "rail", track.rail_section("UIC60"), spans=10, spacing=0.6, elements_per_span=2)
    _wheelset(b)
    b.set_speed(v)
    track.add_rail_point(b, "rail_right", rail, 1.0)
    contact.add_wheel_rail_contact(b, "contact_right", "rail_right", "axle", setup, table, "right")
    model = b.finalize()
    assert model.travel.constant and model.travel.initial_speed == v
    start = model.state()
    start["ws.z"] = 1e-3  # lifted from the rail: no contact force, the distance output still moves
    r = rd.simulate(model, 0.02, [sensors.force("contact_right", "distance")], initial_state=start,
                    integrator={"method": "zhai", "step": 1e-5}, output_rate=1000.0)
    t = r.dataset["time"].values
    assert np.allclose(r.dataset["contact_right.distance"].values, v * t, atol=1e-12, rtol=0)
    with pytest.raises(rd.ModelError, match="one travel per model"):
        b2 = rd.ModelBuilder()
        b2.set_speed(v)
        b2.set_speed(v + 1)
    b3 = rd.ModelBuilder()
    _wheelset(b3)
    b3.set_speed(v)
    left, right = track.rigid_rails()
    track.add_rail_point(b3, "rail_right", right, 0.0)
    contact.add_wheel_rail_contact(b3, "contact_right", "rail_right", "axle", setup, table, "right", v + 5)
    with pytest.raises(rd.ModelError, match=r"30 m/s disagrees with the model's travel \(ModelBuilder::SetSpeed, 25 m/s\)"):
        b3.finalize()


def test_a_contact_needs_a_travel():
    setup, table = _setup()
    b = rd.ModelBuilder()
    _wheelset(b)
    left, right = track.rigid_rails()
    track.add_rail_point(b, "rail_right", right, 0.0)
    contact.add_wheel_rail_contact(b, "contact_right", "rail_right", "axle", setup, table, "right")
    with pytest.raises(rd.ModelError, match=r"contact_right.*needs the model's travel at a speed > 0"):
        b.finalize()


def test_constant_force_deflects_a_spring_by_f_over_k_and_is_conservative():
    """A 10 kg mass on k = 1e5 N/m under a constant 2500 N (and 300 N m about x on a roll dof, on
    k_roll = 1e4 N m/rad): the static state is F / k and M / k_roll (1e-9); the force output is
    the wrench; the potential energy sensor includes -F z, so T + V is conserved in an undamped
    free vibration about the static state (trapezoidal Newmark, 1e-9 of the energy) and the
    non-conservative power is 0."""
    k, f, kr, m = 1e5, 2500.0, 1e4, 300.0
    b = rd.ModelBuilder(gravity=0.0)
    b.add_rigid_body("mass", mass=10.0, inertia=(2.0, 2.0, 2.0), dofs=["z", "roll"])
    b.add_marker("cg", "mass")
    b.add_ground_marker("ground")
    b.add_spring_damper("spring", "ground", "cg", stiffness=(0.0, 0.0, k), rotational_stiffness=(kr, 0.0, 0.0))
    b.add_constant_force("load", "cg", (0.0, 0.0, f, m, 0.0, 0.0))
    model = b.finalize()
    assert {e.name: e.kind for e in model.force_elements}["load"] == "constant force"
    eq = rd.equilibrium(model)
    assert eq["mass.z"] == pytest.approx(f / k, rel=1e-9) and eq["mass.roll"] == pytest.approx(m / kr, rel=1e-9)
    start = eq.copy()
    start["mass.z"] += 1e-3
    channels = [sensors.force("load", "fz"), sensors.force("load", "mx"), sensors.energy("kinetic"),
                sensors.energy("potential"), sensors.energy("nonconservative_power")]
    r = rd.simulate(model, 0.5, channels, initial_state=start, integrator={"method": "newmark", "step": 1e-4},
                    output_rate=1000.0)
    ds = r.dataset
    assert np.all(ds["load.fz"].values == f) and np.all(ds["load.mx"].values == m)
    energy = ds["energy.kinetic"].values + ds["energy.potential"].values
    assert np.ptp(energy) < 1e-9 * 0.5 * k * 1e-3**2  # 1e-9 of the vibration energy
    assert np.all(ds["energy.nonconservative_power"].values == 0.0)
    with pytest.raises(rd.ModelError, match=r"constant force 'bad': field 'wrench.fy'"):
        b2 = rd.ModelBuilder()
        b2.add_rigid_body("mass", mass=1.0, dofs=["z"])
        b2.add_marker("cg", "mass")
        b2.add_constant_force("bad", "cg", (0.0, float("nan"), 1.0))
