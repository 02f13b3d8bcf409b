"""A run that blows up ends as a DivergenceError (issue 14 item 5): with the time, the component,
the offending values and a hint, the file keeps what was written (status ``diverged``), and the
command line exits 3. A ModelError stays for invalid input found before the run."""

import json
import pickle
import re

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

import raildyn as rd
from raildyn import contact, samples, sensors, track
from raildyn.cli import app


def test_too_large_a_step_names_the_stable_step_and_keeps_the_samples(tmp_path):
    """m = 1 kg, k = 100 N/m (omega = 10 rad/s): Zhai's method is stable for omega h < 2, so for h
    below 0.2 s (Zhai 1996); h = 0.5 s grows by about (omega h)^2 = 25 per step. The run stops as a
    runaway of mass.z (or its velocity) beyond the default limit 1e4, with the hint giving the stable step 0.2 s
    (a single mode: the estimate is exact to the hint's three digits), and the file keeps every
    sample before it."""
    model = samples.single_mass(1.0, 100.0)
    s = model.state()
    s["mass.z"] = 1.0
    path = tmp_path / "diverged.nc"
    with pytest.raises(rd.DivergenceError) as err:
        rd.simulate(model, 5000.0, [sensors.coordinate("mass.z")], integrator={"method": "zhai", "step": 0.5},
                    output_rate=2.0, initial_state=s, path=path, chunk_size=8)
    e = err.value
    assert e.component == "mass" and e.time > 0
    assert "runaway state" in str(e) and "mass.z" in str(e)
    values = [e.state["mass.z"], e.state["mass.z.velocity"]]
    assert max(abs(v) for v in values) >= 1e4 and np.isfinite(values).all()
    assert "above the stable step of the zhai method, about 0.2 s" in e.hint, e.hint
    assert "hint: h = 0.5 s" in str(e)
    again = pickle.loads(pickle.dumps(e))  # as a sweep's worker hands it over
    assert (again.time, again.component, again.state, again.hint, str(again)) == (e.time, e.component, e.state,
                                                                                  e.hint, str(e))
    ds = rd.open_results(path)
    assert ds.attrs["status"] == "diverged"
    assert ds.attrs["failure_component"] == "mass"
    assert ds.attrs["failure_time"] == pytest.approx(e.time)
    assert ds.attrs["failure_hint"] == e.hint
    assert json.loads(ds.attrs["failure_state"])["mass.z"] == pytest.approx(e.state["mass.z"])
    assert ds.attrs["samples"] == ds.sizes["time"] and ds.attrs["t_reached"] == pytest.approx(e.time - 0.5)
    assert np.isfinite(ds["mass.z"].values).all()
    ds.close()


def test_the_divergence_limit_is_a_setting():
    """With divergence_limit = inf only a non-finite state stops the run (later, at overflow)."""
    model = samples.single_mass(1.0, 100.0)
    s = model.state()
    s["mass.z"] = 1.0
    times = {}
    for limit in (1e4, float("inf")):
        with pytest.raises(rd.DivergenceError) as err:
            rd.simulate(model, 5000.0, [sensors.coordinate("mass.z")], output_rate=2.0, initial_state=s,
                        integrator={"method": "zhai", "step": 0.5, "divergence_limit": limit})
        times[limit] = err.value.time
        assert ("runaway" if limit == 1e4 else "non-finite") in str(err.value)
    assert times[float("inf")] > times[1e4]
    with pytest.raises(rd.ModelError, match="divergence_limit"):
        rd.simulate(model, 1.0, [sensors.coordinate("mass.z")], integrator={"method": "zhai", "divergence_limit": 0})


def _cones():
    from raildyn.contact import geometry

    setup = geometry.WheelsetOnTrack(contact.conical_wheel(0.05), contact.inclined(contact.rail_60e1(), 1 / 40))
    return setup, contact.contact_table(setup, np.linspace(-0.006, 0.006, 61))


def _seated(model):
    """The wheelset pressed onto its rails by its weight (a start in contact)."""
    start = model.state()
    start["ws.z"] = contact.seated_drop(*_cones(), 1813.0 * 9.81 / 2)
    return start


def _cones_wheelset(dofs, stiff_spring=0.0):
    """The 1813 kg wheelset on conical wheels (0.05) on 60E1 1:40, rigid track, 30 m/s; optionally
    a vertical spring to the ground."""
    setup, table = _cones()
    b = rd.ModelBuilder(gravity=9.81)
    b.add_rigid_body("ws", mass=1813.0, inertia=(1120.0, 112.0, 1120.0), dofs=list(dofs))
    b.add_marker("axle", "ws")
    if stiff_spring:
        b.add_ground_marker("ground")
        b.add_spring_damper("stiff", "ground", "axle", stiffness=(0.0, 0.0, stiff_spring))
    left, right = track.rigid_rails()
    for side, rail in (("right", right), ("left", left)):
        track.add_rail_point(b, f"rail_{side}", rail, 0.0, 30.0)
        contact.add_wheel_rail_contact(b, f"contact_{side}", f"rail_{side}", "axle", setup, table, side, 30.0)
    return b.finalize()


def test_a_wheelset_driven_out_of_its_table_by_too_large_a_step_diverges():
    """The wheelset (y, z, roll) 2 mm off centre, Zhai at h = 5 ms: its vertical contact mode (about
    180 Hz, omega h about 5.6) blows up and throws it across the 6 mm table within 0.1 s. That is a
    DivergenceError naming the contact, with its shift and the stable step (below h) in the hint,
    not a ModelError; the same shift at the start stays a ModelError (invalid input)."""
    model = _cones_wheelset(("y", "z", "roll"))
    start = rd.equilibrium(model, _seated(model))
    start["ws.y"] = 0.002
    with pytest.raises(rd.DivergenceError) as err:
        rd.simulate(model, 2.0, [sensors.coordinate("ws.y")], integrator={"method": "zhai", "step": 5e-3},
                    output_rate=200.0, initial_state=start)
    e = err.value
    assert e.component in ("contact_right", "contact_left")
    assert "outside its contact table" in str(e)
    assert abs(e.state[f"{e.component}.y"]) > 0.006
    stable = float(re.search(r"above the stable step of the zhai method, about ([0-9.e+-]+) s", e.hint).group(1))
    assert stable < 5e-3
    outside = start.copy()
    outside["ws.y"] = 0.01
    with pytest.raises(rd.ModelError, match="lateral shift 10 mm is outside its contact table") as invalid:
        rd.simulate(model, 0.1, [sensors.coordinate("ws.y")], integrator={"method": "zhai", "step": 1e-4},
                    initial_state=outside)
    assert not isinstance(invalid.value, rd.DivergenceError)


def test_a_nan_reaching_the_creep_law_in_a_run_is_a_divergence():
    """A 1e10 N/m spring on the wheelset (z only; omega about 2800 rad/s with the contact), Zhai
    at h = 1 ms (omega h about 2.8 > 2): the state grows by orders of magnitude per step. By default
    the runaway limit stops it at the wheelset; without the limit it grows until the Hertz normal
    force overflows, and the contact reports the non-finite input (a/b = inf / inf would otherwise
    reach the creep law as "Kalker coefficients: field 'a_over_b' = -nan", a ModelError):
    both are DivergenceErrors with the step in the hint."""
    model = _cones_wheelset(("z",), stiff_spring=1e10)
    start = _seated(model)
    start["ws.z"] += 1e-4
    for limit, component in ((None, "ws"), (float("inf"), "contact_right")):
        settings = {"method": "zhai", "step": 1e-3} | ({} if limit is None else {"divergence_limit": limit})
        with pytest.raises(rd.DivergenceError) as err:
            rd.simulate(model, 1.0, [sensors.coordinate("ws.z")], initial_state=start, output_rate=1000.0,
                        integrator=settings)
        e = err.value
        assert e.component == component, str(e)
        assert "Kalker" not in str(e)
        assert "above the stable step" in e.hint
    assert np.isinf(e.state["contact_right.N"]) and "non-finite contact input" in str(e)


def test_cli_exits_3_for_a_diverged_run_and_keeps_the_file(tmp_path):
    """The flagship car on rigid track at Zhai h = 5 ms (far above its wheel-rail contact modes'
    stable step): raildyn run exits 3, prints the hint, and the file says diverged."""
    case = {"name": "too_large_a_step", "track": {"kind": "rigid"}, "irregularity": None,
            "run": {"distance": 10.0}, "solver": {"method": "zhai", "step": 5e-3}, "outputs": {"rate": 200.0}}
    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(case))
    result = CliRunner().invoke(app, ["run", str(path), "-o", str(tmp_path)])
    assert result.exit_code == 3, result.output
    assert "run diverged" in result.output and "stable step" in result.output
    ds = rd.open_results(tmp_path / "too_large_a_step.nc")
    assert ds.attrs["status"] == "diverged" and ds.attrs["failure_component"]
    ds.close()
