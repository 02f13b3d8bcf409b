"""Case files, the main job's runs, the report and the command line (docs/cases.md)."""

import subprocess
import sys
import numpy as np
import pytest
import yaml

import raildyn as rd
from raildyn.case import Case, flagship_case, run_case

from conftest import communicate_or_kill


def _flagship() -> Case:
    return flagship_case()


def _short(case: Case, kind: str = "rigid", distance: float = 5.0, rough: bool = False) -> Case:
    """The case on `kind` track over `distance`, on perfect rails unless `rough`."""
    return case.override({"track": {"kind": kind}, "run": {"distance": distance},
                          **({} if rough else {"irregularity": None})})


def test_flagship_case_is_what_the_issue_asks_for():
    case = _flagship()
    p = case.vehicle_parameters()
    assert p.name == "CRH3-type car" and p.carbody.modes == "frame" and p.carbody.num_modes >= 5
    assert len(p.equipment) == 1 and len(p.equipment[0].mounts) == 8
    kz = p.equipment[0].mounts[0].stiffness[2]
    assert p.equipment[0].mass * (2 * np.pi * 9.55) ** 2 / 8 == pytest.approx(kz, rel=1e-2)  # seed 000: 9.55 Hz
    assert case.track.kind == "slab" and case.run.distance == 2000.0
    assert case.run.speed * 3.6 == pytest.approx(350.0, rel=1e-5)
    assert case.profiles.wheel == "S1002" and case.profiles.inclination == 0.025
    assert case.irregularity.spectrum == "tbt3352"


def test_case_round_trips_through_yaml_and_toml(tmp_path):
    case = _flagship()
    assert Case.from_file(case.to_file(tmp_path / "c.yaml")) == case
    toml = tmp_path / "c.toml"
    toml.write_text('name = "t"\n[track]\nkind = "rigid"\n[run]\nspeed = 50.0\ndistance = 10.0\n')
    t = Case.from_file(toml)
    assert t.track.kind == "rigid" and t.run.speed == 50.0


@pytest.mark.parametrize("text, message", [
    ("track: {kind: floating}\n", r"field 'track.kind' = 'floating': Input should be 'rigid', 'fastened', 'ballasted' "
                                  r"or 'slab'"),
    ("run: {speed: -1}\n", r"field 'run.speed' = -1: Input should be greater than 0"),
    ("outputs: {channels: [{kind: acceleration}]}\n", r"field 'outputs.channels\[0\].target' = .*Field required"),
    ("colour: red\n", r"field 'colour' = 'red': Extra inputs are not permitted"),
    ("run: {distance: 1.0e9}\n", r"expected at most 1e\+06 m per run"),
    ("track: {kind: slab, fastener_stiffness: 3.0e7}\n", r"'fastener_stiffness' is no longer read: give "
                                                        r"track.fastener.stiffness"),
    ("track: {kind: fastened, slab: {thickness: 0.3}}\n", r"field 'slab' is given for fastened track, which does "
                                                          r"not use it: expected only fastener there"),
    ("track: {kind: slab, support_spacing: 0.6}\n", r"'support_spacing' is given for slab track"),
    ("track: {kind: slab, slab: {mesh: [400, 400]}}\n", r"field 'track.slab.mesh\[0\]' = 400: Input should be less "
                                                        r"than or equal to 80"),
    ("track: {kind: slab, mortar: {stiffness: -1}}\n", r"field 'track.mortar.stiffness' = -1: Input should be "
                                                       r"greater than 0"),
])
def test_case_errors_name_the_field_path(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(rd.ModelError, match=message):
        Case.from_file(path)


def test_one_realisation_for_every_run_of_a_comparison():
    """A case's synthesised irregularity is one realisation over track distance: runs of 100 m
    and 3 km, at 200 and 350 km/h, on rigid and on slab track see the same rails at the same
    place (identical samples); a run beyond the realisation's length is refused with the length
    it needs."""
    from raildyn.case import _irregularity

    base = _short(_flagship(), distance=100.0, rough=True)
    p = base.vehicle_parameters()
    x = np.linspace(-20.0, 95.0, 2000)
    reference = np.asarray(_irregularity(base, p, 0.0).at(x, "right"))
    for change in ({"run": {"distance": 3000.0}}, {"run": {"speed": 55.5556}}):
        other = _irregularity(base.override(change), p, 0.0)
        assert np.array_equal(np.asarray(other.at(x, "right")), reference)
    slab = _irregularity(base.override({"track": {"kind": "slab"}}), p, 3.25)  # another start, the same track
    assert np.array_equal(np.asarray(slab.at(x, "right")), reference)
    with pytest.raises(rd.ModelError, match=r"field 'irregularity.length' = 10000 m is too short: .* expected a "
                                            r"length of at least 20205 m"):
        _irregularity(base.override({"run": {"distance": 20000.0}}), p, 0.0)


def test_irregularity_lead_in_and_lead_out_are_smooth():
    """irregularity.lead_in / lead_out / taper (seed 004's irregularity-free ends): over a 100 m
    run the rails are smooth from behind the trailing wheel to 20 m past the leading wheel's start
    and over the last 15 m of its run, whole from 25 m to 20 m before the end, and the
    contacts read zero irregularity while the leading wheel is in the lead-in; a lead-in and a
    lead-out longer than the run are refused."""
    from raildyn.case import _irregularity

    case = _short(_flagship(), distance=100.0, rough=True)
    tapered = case.override({"irregularity": {"lead_in": 20.0, "lead_out": 15.0, "taper": 5.0}})
    p = case.vehicle_parameters()
    whole, faded = _irregularity(case, p, 0.0), _irregularity(tapered, p, 0.0)
    x = whole.distance
    for side in ("left", "right"):
        z, y = (np.asarray(v) for v in faded.at(x, side))
        z0, y0 = (np.asarray(v) for v in whole.at(x, side))
        smooth, full = (x <= 20.0) | (x >= 85.0), (x >= 25.0) & (x <= 80.0)
        assert np.all(z[smooth] == 0.0) and np.all(y[smooth] == 0.0)
        assert np.array_equal(z[full], z0[full]) and np.array_equal(y[full], y0[full])
    built = tapered.build()
    r = rd.simulate(built.model, 0.15, [rd.sensors.force(c, "irregularity_z") for c in built.vehicle.contacts[:2]],
                    initial_state=built.start, integrator=tapered.integrator(), output_rate=200.0)
    assert all(np.all(r.dataset[k].values == 0.0) for k in r.dataset.data_vars)
    with pytest.raises(rd.ModelError, match=r"'irregularity.lead_in' = 60 m, 'lead_out' = 40 m and 'taper' = 10 m "
                                            r"leave no irregular track"):
        case.override({"irregularity": {"lead_in": 60.0, "lead_out": 40.0}}).build()


def test_case_channels_reach_any_marker_and_coordinate():
    """outputs.channels: the equipment's centre-of-gravity marker's vertical acceleration equals
    its body's coordinate acceleration (the marker sits at the body's reference point: identity,
    1e-9 relative), a coordinate's rate and an internal state are channels too, and a
    component on a coordinate channel is refused."""
    case = _short(_flagship(), distance=10.0, rough=True)
    equipment = case.vehicle_parameters().equipment[0].name
    channels = [{"kind": "acceleration", "target": f"{equipment}_cg", "component": "z"},
                {"kind": "coordinate_acceleration", "target": f"{equipment}.z"},
                {"kind": "coordinate_rate", "target": f"{equipment}.y"}]
    built = case.override({"outputs": {"standard": False, "channels": channels}}).build()
    states = built.model.internal_state_names
    assert states
    built = case.override({"outputs": {"standard": False, "channels": channels + [
        {"kind": "internal_state", "target": states[0]}]}}).build()
    r = rd.simulate(built.model, 0.05, built.sensors, initial_state=built.start, integrator=case.integrator(),
                    output_rate=1000.0)
    a_marker = r.dataset[f"{equipment}_cg.acc_z"].values
    a_body = r.dataset[[k for k in r.dataset.data_vars if k.startswith(f"{equipment}.z")][0]].values
    assert np.max(np.abs(a_marker)) > 1e-3
    np.testing.assert_allclose(a_marker, a_body, rtol=1e-9, atol=1e-9 * np.max(np.abs(a_body)))
    assert len(r.dataset.data_vars) == 4
    with pytest.raises(rd.ModelError, match="a coordinate channel has no component"):
        case.override({"outputs": {"channels": [{"kind": "coordinate", "target": "carbody.x", "component": "z"}]}}
                      ).build()


def test_slab_track_parameters_reach_the_model():
    """track.fastener, track.slab and track.mortar reach the slab track: at the settled start each
    fastener's force over its compression (rail node less slab seat) is the case's pad stiffness
    (1e-6; it was ignored on slab track before), the slab's period sets the fastener spacing,
    and the mortar carries the weight of car and track (global balance, 1e-6)."""
    from raildyn.verification.statics import total_weight

    case = _short(_flagship(), "slab", distance=10.0).override({"track": {
        "window": 7, "fastener": {"stiffness": 35e6, "damping": 40e3}, "slab": {"length": 5.6, "fasteners": 9},
        "mortar": {"stiffness": 6e8}}})
    built = case.build()
    track_ = built.track
    assert track_.slab.period == pytest.approx(5.65) and track_.rails[0].spacing == pytest.approx(5.65 / 9)
    assert track_.mortar_parameters.stiffness == 6e8
    rail = track_.rails[1]
    seat = {j: f"{track_.slabs[j // 9]}_seat1_{j % 9}" for j in range(len(rail.support_nodes))}
    lead = int(np.argmin(np.abs(np.asarray(rail.x)[np.asarray(rail.support_nodes)] - built.vehicle.wheelset_x[0])))
    names = [f"{rail.name}_fastener{lead}", f"{rail.name}_support{lead}", seat[lead]]
    channels = [rd.sensors.force(names[0], "fz"), rd.sensors.displacement(names[1], "z"),
                rd.sensors.displacement(names[2], "z")]
    mortar = [m for slab in track_.mortar for m in slab]
    r = rd.sample(built.model, channels + [rd.sensors.force(m, "fz") for m in mortar],
                    initial_state=built.start)
    v = {k: float(r.dataset[k].values[0]) for k in r.dataset.data_vars}
    compression = v[f"{names[1]}.dis_z"] - v[f"{names[2]}.dis_z"]
    assert v[f"{names[0]}.fz"] > 30e3  # under the leading wheel
    assert v[f"{names[0]}.fz"] / compression == pytest.approx(35e6, rel=1e-6)
    assert sum(v[f"{m}.fz"] for m in mortar) == pytest.approx(total_weight(built.model), rel=1e-6)


def test_ballasted_and_fastened_track_parameters_reach_the_model():
    """track.ballast (Zhai's layers) and track.support_spacing reach the model: the sleepers are
    the case's spacing apart, and with half sleepers of 150 kg instead of Zhai's 125.5 kg the
    model weighs 2 n (150 - 125.5) g more, n sleepers per rail (a hand count, 1e-9)."""
    from raildyn.verification.statics import total_weight

    base = _short(_flagship(), "ballasted", distance=5.0).override({"track": {"window": None,
                                                                              "support_spacing": 0.625}})
    heavy = base.override({"track": {"ballast": {"sleeper_mass": 150.0}}})
    built, reference = heavy.build(), base.build()
    n = len(built.track[0].support_nodes)
    assert built.track[0].spacing == pytest.approx(0.625)
    assert total_weight(built.model) - total_weight(reference.model) == pytest.approx(2 * n * 24.5 * 9.81, rel=1e-9)
    fastened = _short(_flagship(), "fastened", distance=5.0).override({"track": {"fastener": {"stiffness": 4e7}}})
    assert fastened.track.parameters("fastener", rd.track.FastenerParameters).stiffness == 4e7


def test_vehicle_overrides_are_validated_with_their_path(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump({"vehicle": {"base": "crh3_seed004", "overrides": {
        "secondary": {"yaw_damper": {"velocity": [0.0, 0.1, 0.2, 0.3], "force": [0.0, 1.0, 2.0, 1.5]}}}}}))
    case = Case.from_file(path)  # the case itself is well formed
    with pytest.raises(rd.ModelError, match=r"vehicle.secondary.yaw_damper = .*strictly increasing"):
        case.vehicle_parameters()
    path.write_text(yaml.safe_dump({"vehicle": {"overrides": {"equipment": [{"name": "box", "mass": 100.0,
                                                                             "inertia": [1, 1, 1],
                                                                             "position": [0, 0, 1],
                                                                             "mounts": []}]}}}))
    with pytest.raises(rd.ModelError, match=r"vehicle.equipment\[0\].mounts = \[\]: Tuple should have at least 3"):
        Case.from_file(path).vehicle_parameters()


def test_run_on_rigid_track_writes_the_case_and_starts_at_rest(tmp_path):
    """5 m of the flagship car on rigid track from its static state: the file holds the whole
    case (it reads back equal), the wheel loads stay at their static values (0.5 %: no start-up
    transient), and the standard channels are there."""
    case = _short(_flagship())
    r = run_case(case, tmp_path / "run.nc")
    ds = rd.open_results(tmp_path / "run.nc")
    assert Case.from_dict(yaml.safe_load(ds.attrs["case"])) == case
    assert ds.attrs["status"] == "completed" and ds.attrs["case_name"] == "flagship"
    q = sum(ds[n].values for n in ds.data_vars if n.endswith(".Q"))
    assert np.allclose(q, case.vehicle_parameters().mass * 9.81, rtol=5e-3)
    for name in ("carbody_floor_centre.acc_z", "carbody_side_beam_middle_left.acc_y", "bogie_2.z.acc",
                 "axle_box_1_right.z.acc", "contact_4_left.Y", "mount_traction_converter_8.fz"):
        assert any(n.startswith(name.split(".")[0]) for n in ds.data_vars), name
    assert r.real_time_factor > 0


def test_run_on_slab_track_starts_settled(tmp_path):
    """1 m on slab track: car and track start in their common static equilibrium, so at t = 0
    the wheel loads carry the weight (statics, 1e-6) and over the metre they stay within 15 % of
    the rigid-track static loads (the sleeper-passing response; without the settling the
    leading wheel unloaded to 5 % of its static load at once)."""
    case = _short(_flagship(), "slab", 1.0)
    ds = run_case(case).dataset
    total = sum(ds[n].values[0] for n in ds.data_vars if n.endswith(".Q"))
    assert total == pytest.approx(case.vehicle_parameters().mass * 9.81, rel=1e-6)
    rigid = _short(_flagship()).build()
    static = rd.sample(rigid.model, [s for s in rigid.sensors if s.name.endswith(".Q")
                                             and "_second" not in s.name],
                         initial_state=rigid.start).dataset
    for n in static.data_vars:
        q = float(static[n].values[0])
        assert np.all(np.abs(ds[n].values - q) < 0.15 * q), n
    assert float(ds["rail_point_1_right.dis_z"].values[0]) > 3e-4  # the rail starts deflected
    slab = [n for n in ds.data_vars if n.startswith("track_slab") and n.endswith(".z")]
    mortar = [n for n in ds.data_vars if "_mortar" in n]
    assert len(slab) == 1 and len(mortar) == 1
    assert float(ds[mortar[0]].values.mean()) > 0  # the mortar carries load (compression positive)


def test_stopped_run_keeps_a_valid_file(tmp_path):
    case = _short(_flagship(), distance=20.0)
    r = run_case(case, tmp_path / "stopped.nc", progress=lambda t, t_end, wall: t < 0.05)
    ds = rd.open_results(tmp_path / "stopped.nc")
    assert r.status == "stopped" and ds.attrs["status"] == "stopped"
    assert 0.0 < float(ds["time"].values[-1]) < 20.0 / case.run.speed


def test_report_is_an_html_page_with_figures(tmp_path):
    from raildyn.report import report

    case = _short(_flagship(), distance=3.0)
    run_case(case, tmp_path / "r.nc")
    page = report(tmp_path / "r.nc").read_text()
    assert page.count("data:image/png;base64,") >= 5
    assert "wheel load Q" in page and "carbody floor acceleration" in page and "mount_traction_converter_1.fz" in page


def test_command_line_validate_run_report(tmp_path):
    case = _short(_flagship(), distance=2.0)
    path = case.to_file(tmp_path / "c.yaml")
    cli = [sys.executable, "-m", "raildyn"]
    ok = subprocess.run(cli + ["validate", str(path)], capture_output=True, text=True)
    assert ok.returncode == 0 and "valid" in ok.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text("track: {kind: floating}\n")
    out = subprocess.run(cli + ["validate", str(bad)], capture_output=True, text=True)
    assert out.returncode == 2 and "track.kind" in out.stdout
    out = subprocess.run(cli + ["run", str(path), "-o", str(tmp_path / "out")], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert (tmp_path / "out" / "flagship.nc").exists()
    out = subprocess.run(cli + ["report", str(tmp_path / "out" / "flagship.nc")], capture_output=True, text=True)
    assert out.returncode == 0 and (tmp_path / "out" / "flagship.html").exists()
    out = subprocess.run(cli + ["info"], capture_output=True, text=True)
    assert out.returncode == 0 and "crh3_seed004" in out.stdout and "UIC60" in out.stdout


def test_ctrl_c_stops_cleanly_and_keeps_the_file(tmp_path):
    """`raildyn run` interrupted (SIGINT, as Ctrl-C) mid-run: exit code 130, and the results file
    is valid, marked interrupted, with the samples written so far."""
    import signal
    import time

    case = _short(_flagship(), distance=30000.0).override({"name": "long"})
    path = case.to_file(tmp_path / "long.yaml")
    proc = subprocess.Popen([sys.executable, "-m", "raildyn", "run", str(path), "-o", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    nc = tmp_path / "long.nc"
    deadline = time.time() + 120
    while not nc.exists() and time.time() < deadline:  # the run has started writing
        time.sleep(0.2)
    time.sleep(3.0)  # a few seconds into a run of about a minute
    proc.send_signal(signal.SIGINT)
    out, err = communicate_or_kill(proc, 60.0, "raildyn run after SIGINT")
    assert proc.returncode == 130, out + err
    with rd.open_results(nc) as ds:
        assert ds.attrs["status"] == "interrupted" and ds.sizes["time"] > 100
        assert float(ds["time"].values[-1]) < 30000.0 / case.run.speed


def test_irregularity_of_the_case_reaches_the_wheels(tmp_path):
    """The flagship's TB/T 3352 irregularity (seed 1) on rigid track over 60 m: the results file
    records spectrum and seed; the contacts see the synthesised rail profile (their irregularity
    output equals the realisation at the contact's distance, 1e-9 m); the wheel loads vary about
    their static value; the same seed reproduces the run (1e-9)."""
    from raildyn.case import _irregularity

    case = _short(_flagship(), distance=60.0, rough=True)
    ds = run_case(case, tmp_path / "a.nc").dataset
    assert ds.attrs["irregularity"] == "tbt3352" and ds.attrs["seed"] == 1
    built = case.build()
    rough = _irregularity(case, case.vehicle_parameters(), 0.0)
    r = rd.simulate(built.model, 0.2, [rd.sensors.force("contact_1_right", k) for k in ("distance", "irregularity_z")],
                    initial_state=built.start, integrator=case.integrator(), output_rate=200.0)
    x, z = r.dataset["contact_1_right.distance"].values, r.dataset["contact_1_right.irregularity_z"].values
    assert np.allclose(z, rough.at(x, "right")[0], atol=1e-9) and np.std(z) > 1e-5
    q = ds["contact_1_right.Q"].values
    assert 0.03 < np.std(q) / np.mean(q) < 0.5
    again = run_case(case).dataset
    assert np.allclose(again["contact_1_right.Q"].values, q, rtol=1e-9)


def test_speed_profile_brakes_the_car_through_its_wheels():
    """Braking from 350 to 216 km/h over 3 km (about 1.2 m/s^2), the first 150 m on rigid track:
    the run lasts t(150 m) of the profile (closed form for speed linear in distance,
    t = ln(V / V0) / g, 1e-9); the contacts travel s(t) (1e-9 m); the brake torques on the
    wheelsets make the creep forces carry the car's mass times the frame's deceleration over the
    last second (1 %, Newton's second law for the whole car); the car stays with its frame (drift
    under 5 cm)."""
    from raildyn import _core

    distance, speed = [0.0, 3000.0], [97.2222, 60.0]
    case = _short(_flagship(), distance=150.0).override({
        "run": {"profile": {"distance": distance, "speed": speed}},
        "outputs": {"channels": [{"kind": "force", "target": f"contact_{w}_{s}", "component": "fx"}
                                 for w in range(1, 5) for s in ("right", "left")]
                    + [{"kind": "force", "target": "contact_1_right", "component": "distance"},
                       {"kind": "coordinate", "target": "carbody.x"}]}})
    g = (speed[1] - speed[0]) / distance[1]
    assert case.run.duration() == pytest.approx(np.log((speed[0] + g * 150.0) / speed[0]) / g, rel=1e-9)
    ds = run_case(case).dataset
    t = ds["time"].values
    profile = _core.TravelProfile(distance, speed)
    s = speed[0] * (np.exp(g * t) - 1.0) / g
    assert np.allclose(ds["contact_1_right.distance"].values, s, atol=1e-9)
    assert profile.distance_at(float(t[-1])) == pytest.approx(s[-1], rel=1e-12)
    accel = g * speed[0] * np.exp(g * t)
    fx = sum(ds[f"contact_{w}_{side}.fx"].values for w in range(1, 5) for side in ("right", "left"))
    # Newton's second law for the whole car over the last second (the bodies' small motions relative
    # to the frame, e.g. the wheelsets' lateral wandering on the low-conicity tread, average out)
    late = t > t[-1] - 1.0
    assert np.mean(fx[late]) == pytest.approx(case.vehicle_parameters().mass * np.mean(accel[late]), rel=1e-2)
    assert np.max(np.abs(ds["carbody.x"].values)) < 0.05


def test_speed_profile_errors():
    with pytest.raises(rd.ModelError, match=r"distance must start at 0 m and increase strictly"):
        Case.from_dict({"run": {"profile": {"distance": [0.0, 0.0], "speed": [10.0, 20.0]}}})
    with pytest.raises(rd.ModelError, match=r"speed = 50.0 m/s differs from the profile's first speed 10.0"):
        Case.from_dict({"run": {"speed": 50.0, "profile": {"distance": [0.0, 10.0], "speed": [10.0, 20.0]}}})
    with pytest.raises(rd.ModelError, match=r"field 'speed\[1\]' = 0 is invalid: expected a speed > 0 m/s"):
        rd.ModelBuilder().set_travel([0.0, 1.0], [1.0, 0.0])


def test_every_shipped_case_file_validates_alone():
    # what `raildyn validate FILE` checks (Case.check), on each case file the package ships: the
    # studies' files too, which their studies vary (seed002_emu.yaml carries the 8 Hz isolated
    # equipment that its fan excitation names; the study replaces it with each mounting)
    from importlib import resources

    from raildyn.studies.seed002 import equipment

    library = resources.files("raildyn.library")
    files = sorted([*library.joinpath("cases").iterdir(), *library.joinpath("studies").iterdir()], key=str)
    files = [f for f in files if f.name.endswith(".yaml")]
    assert {f.name for f in files} >= {"flagship.yaml", "seed002_emu.yaml"}
    for f in files:
        with resources.as_file(f) as path:
            case = Case.from_file(path)
        case.check()  # raises ModelError naming the field
    with resources.as_file(library.joinpath("studies").joinpath("seed002_emu.yaml")) as path:
        shipped = Case.from_file(path).vehicle.overrides["equipment"][0]
    study = equipment(8.0)
    for mount, expected in zip(shipped["mounts"], study["mounts"]):
        np.testing.assert_allclose(mount["stiffness"], expected["stiffness"], rtol=1e-5)
        np.testing.assert_allclose(mount["damping"], expected["damping"], rtol=1e-5)
    np.testing.assert_allclose(shipped["inertia"], study["inertia"], rtol=1e-5)
