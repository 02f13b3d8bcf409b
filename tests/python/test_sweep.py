"""raildyn.sweep (docs/sweeps.md): definitions, per-point seeds, the local pool and Dask
executors, results and summary, reruns, failures, killed workers and Ctrl-C.

Every run uses tiny cases (the flagship on rigid track over a few metres, 4 carbody modes, a
coarse contact table) so the file passes on a 2-core machine; the points that must still be
running when a worker is killed or Ctrl-C arrives run 100 m at 10 m/s (a few seconds).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import re

import pytest
import yaml

import raildyn as rd
from raildyn.case import Case, flagship_case
from raildyn.errors import ModelError
from raildyn.sweep import Store, Sweep, point_seed, reduce_results, run_sweep
from raildyn.sweep.paths import parse_path, set_field
from raildyn.sweep.reduce import post_evaluator

TINY = {"track": {"kind": "rigid"}, "run": {"distance": 2.0, "speed": 80.0}, "irregularity": None,
        "profiles": {"table_step": 5e-4}, "vehicle": {"overrides": {"carbody": {"num_modes": 4}}},
        "outputs": {"rate": 500.0}}
LONG = {"run": {"distance": 100.0, "speed": 10.0}}  # about 3 s of integration


def _tiny(**changes) -> Case:
    case = flagship_case().override(TINY)
    return case.override(changes) if changes else case


def _partials(folder: Path) -> list[Path]:
    return sorted((folder / "points").glob("*.partial-*.nc"))


def _kill_first_running_worker(folder: Path, wait_for_records: int = 0, timeout: float = 120.0) -> dict:
    """Waits until `wait_for_records` points are recorded and a worker writes a temporary results
    file, then kills that worker process (SIGKILL; its pid is in the file's name). Returns what
    was killed and the records that existed then."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        records = {p.name: json.loads(p.read_text()) for p in (folder / "points").glob("*.json")}
        running = [p for p in _partials(folder) if p.name[:16] + ".json" not in records]
        if len(records) >= wait_for_records and running:
            pid = int(running[0].name.split(".partial-")[1].split("-")[0])
            os.kill(pid, signal.SIGKILL)
            return {"pid": pid, "key16": running[0].name[:16], "records": records}
        time.sleep(0.05)
    raise AssertionError("no worker was seen running a point")


# -- definitions ------------------------------------------------------------------------------

def test_field_paths_name_keys_and_list_items():
    assert parse_path("vehicle.overrides.equipment[0].mounts[2].stiffness[1]") == (
        "vehicle", "overrides", "equipment", 0, "mounts", 2, "stiffness", 1)
    data = _tiny().model_dump(mode="json")
    out = set_field(data, "vehicle.overrides.equipment[0].mounts[2].stiffness[1]", 2.0e6)
    # (the flagship file's "3.6e6" is a string to YAML 1.1; the vehicle's validation reads it as a number)
    assert [float(v) for v in out["vehicle"]["overrides"]["equipment"][0]["mounts"][2]["stiffness"]] == [
        3.6e6, 2.0e6, 3.6e6]
    assert float(data["vehicle"]["overrides"]["equipment"][0]["mounts"][2]["stiffness"][1]) == 1.2e6  # a copy
    out = set_field(data, "vehicle.overrides.secondary.lateral_damper.damping", 1.0)  # new override keys
    assert out["vehicle"]["overrides"]["secondary"] == {"lateral_damper": {"damping": 1.0}}
    with pytest.raises(ModelError, match=r"equipment.*has 1 items: expected an index below 1"):
        set_field(data, "vehicle.overrides.equipment[3].mass", 1.0)
    with pytest.raises(ModelError, match=r"run.speed = 80.0 is not a mapping"):
        set_field(data, "run.speed.value", 1.0)
    for bad in ("run..speed", "[0].run", "run.speed]", ""):
        with pytest.raises(ModelError, match="field path"):
            parse_path(bad)


def test_grid_points_are_the_base_case_overridden_and_validated():
    sweep = Sweep.grid(_tiny(), {"run.speed": [60.0, 70.0, 80.0],
                                 "vehicle.overrides.equipment[0].mounts[0].stiffness[2]": [3e6, 4e6]})
    points = sweep.points()
    assert [d.name for d in sweep.dimensions()] == ["run.speed",
                                                    "vehicle.overrides.equipment[0].mounts[0].stiffness[2]"]
    assert len(points) == 6 and points[3].position == (1, 1) and points[3].index == 3
    p = points[3]
    assert p.case.run.speed == 70.0
    mounts = p.case.vehicle_parameters().equipment[0].mounts
    assert tuple(mounts[0].stiffness) == (3.6e6, 1.2e6, 4e6) and tuple(mounts[1].stiffness) == (3.6e6, 1.2e6, 3.6e6)
    assert p.case.run.distance == 2.0 and p.case.track.kind == "rigid"  # the rest is the base's
    assert len({q.key for q in points}) == 6
    assert points[0].key == Sweep.grid(_tiny(), {"run.speed": [60.0, 70.0, 80.0],
                                                 "vehicle.overrides.equipment[0].mounts[0].stiffness[2]":
                                                     [3e6, 4e6]}).points()[0].key  # reproducible


def test_zip_and_latin_hypercube_designs():
    z = Sweep.zip(_tiny(), {"run.speed": [60.0, 70.0], "vehicle.overrides.carbody.num_modes": [2, 6]})
    assert [(p.case.run.speed, p.case.vehicle.overrides["carbody"]["num_modes"]) for p in z.points()] == [
        (60.0, 2), (70.0, 6)]
    with pytest.raises(ModelError, match=r"expected lists of one length for design 'zip'"):
        Sweep.zip(_tiny(), {"run.speed": [60.0, 70.0], "run.distance": [1.0]}).points()
    n = 20
    lhs = Sweep.lhs(_tiny(), {"run.speed": (50.0, 100.0), "vehicle.overrides.carbody.num_modes":
                              {"low": 2, "high": 11, "integer": True}}, samples=n, seed=7)
    points = lhs.points()
    speeds = np.array([p.case.run.speed for p in points])
    # a Latin hypercube puts exactly one point in each of the n equal strata of every range
    assert sorted(np.floor((speeds - 50.0) / 50.0 * n).astype(int)) == list(range(n))
    modes = [p.case.vehicle.overrides["carbody"]["num_modes"] for p in points]
    assert all(isinstance(m, int) and 2 <= m <= 11 for m in modes) and sorted(set(modes)) == list(range(2, 12))
    again = Sweep.lhs(_tiny(), {"run.speed": (50.0, 100.0), "vehicle.overrides.carbody.num_modes":
                                {"low": 2, "high": 11, "integer": True}}, samples=n, seed=7).points()
    assert [p.key for p in again] == [p.key for p in points]
    other = Sweep.lhs(_tiny(), {"run.speed": (50.0, 100.0)}, samples=n, seed=8).points()
    assert [p.case.run.speed for p in other] != list(speeds)


def test_seeds_per_point_per_realisation_and_base():
    rough = _tiny(irregularity={"spectrum": "tbt3352", "seed": 1})
    sweep = Sweep.grid(rough, {"run.speed": [60.0, 80.0]}, realisations=3, seed=42, seeds="per_point")
    points = sweep.points()
    assert [d.name for d in sweep.dimensions()] == ["run.speed", "realisation"]
    children = np.random.SeedSequence(42).spawn(6)
    assert [p.seed for p in points] == [int(c.generate_state(1)[0]) for c in children]
    assert [p.case.irregularity.seed for p in points] == [point_seed(42, i) for i in range(6)]
    assert len({p.seed for p in points}) == 6
    # the seed is in the point's case: the case alone reruns the point
    assert Case.from_dict(yaml.safe_load(points[4].text)).irregularity.seed == point_seed(42, 4)
    same_track = Sweep.grid(rough, {"run.speed": [60.0, 80.0]}, seeds="base").points()
    assert {p.case.irregularity.seed for p in same_track} == {1}
    # the default: every speed of realisation r on the same track, seed 1 + r
    shared = Sweep.grid(rough, {"run.speed": [60.0, 80.0]}, realisations=3).points()
    assert [(p.case.run.speed, p.case.irregularity.seed) for p in shared] == [
        (60.0, 1), (60.0, 2), (60.0, 3), (80.0, 1), (80.0, 2), (80.0, 3)]
    assert {p.case.irregularity.seed for p in Sweep.grid(rough, {"run.speed": [60.0, 80.0]}).points()} == {1}
    explicit = Sweep.zip(rough, {"irregularity.seed": [5, 6]}).points()
    assert [p.seed for p in explicit] == [5, 6]
    assert all(p.seed is None for p in Sweep.grid(_tiny(), {"run.speed": [60.0]}).points())  # no irregularity


def test_sweep_file_is_validated_with_field_paths(tmp_path):
    base = _tiny().to_file(tmp_path / "tiny.yaml")
    good = {"name": "speeds", "base": base.name, "design": "grid",
            "parameters": [{"path": "run.speed", "name": "speed", "values": [60.0, 80.0]}]}
    (tmp_path / "good.yaml").write_text(yaml.safe_dump(good))
    sweep = Sweep.from_file(tmp_path / "good.yaml")
    assert sweep.name == "speeds" and [p.case.run.speed for p in sweep.points()] == [60.0, 80.0]
    assert sweep.base.run.distance == 2.0  # the base case file, found next to the sweep file

    def refused(data, pattern, name="bad.yaml"):
        (tmp_path / name).write_text(yaml.safe_dump(data) if isinstance(data, dict) else data)
        with pytest.raises(ModelError, match=pattern):
            Sweep.from_file(tmp_path / name).points()

    refused({**good, "design": "cube"}, r"field 'design' = 'cube': Input should be 'grid', 'zip' or 'lhs'")
    refused({**good, "parameters": [{"path": "run.speed", "values": "fast"}]}, r"field 'parameters\[0\].values'")
    refused({**good, "parameters": [{"path": "run.speed", "valeus": [1.0]}]}, r"parameters\[0\].valeus")
    refused({**good, "base": "missing.yaml"}, r"field 'base' = 'missing.yaml': no such case file")
    refused({**good, "design": "lhs", "parameters": [{"path": "run.speed", "low": 1.0, "high": 2.0}]},
            r"design 'lhs' needs 'samples'")
    refused({**good, "parameters": [{"path": "run.speed", "values": [60.0, -1.0]}]},
            r"point 1 \(run.speed = -1.0\): invalid case override: field 'run.speed' = -1.0: Input should be greater")
    refused({**good, "parameters": [{"path": "vehicle.overrides.carbody.num_modes", "values": [4, "many"]}]},
            r"point 1 .*num_modes")
    refused("- just\n- a list\n", r"top level is list")
    # a name that is a folder step would put the default output folder results/<name> elsewhere
    for dots in (".", ".."):
        refused({**good, "name": dots}, rf"field 'name' = '{re.escape(dots)}': .*folder step")
    assert Sweep.from_dict({**good, "name": "v1.2-final", "base": str(base)}).name == "v1.2-final"
    (tmp_path / "huge.yaml").write_text("name: x\n" + "#" * 1_000_001)
    with pytest.raises(ModelError, match=r"expected at most 1000000"):
        Sweep.from_file(tmp_path / "huge.yaml")
    with pytest.raises(ModelError, match=r"not valid YAML.*python/object"):
        (tmp_path / "tag.yaml").write_text("name: !!python/object/apply:os.system ['true']\n")
        Sweep.from_file(tmp_path / "tag.yaml")


def test_the_sweep_as_written_reads_back_as_the_same_sweep(tmp_path):
    # OUT/sweep.yaml (Sweep.to_text: the spec and the base case in full, overrides applied, under
    # base_case) is a sweep file: the same points, by their case texts' keys, without the base
    # case's own file
    base = _tiny().to_file(tmp_path / "tiny.yaml")
    sweep = Sweep.from_dict({"name": "speeds", "base": base.name, "overrides": {"run": {"distance": 3.0}},
                             "parameters": [{"path": "run.speed", "values": [60.0, 80.0]}]}, folder=tmp_path)
    written = tmp_path / "out" / "sweep.yaml"
    written.parent.mkdir()
    written.write_text(sweep.to_text())
    base.unlink()
    again = Sweep.from_file(written)
    assert [p.key for p in again.points()] == [p.key for p in sweep.points()]
    assert again.base.run.distance == 3.0 and [p.case.run.speed for p in again.points()] == [60.0, 80.0]
    written.write_text(sweep.to_text().replace("base_case:", "base_case: 3\nignored:", 1))
    with pytest.raises(ModelError, match=r"field 'base_case' = 3: expected the base case's fields"):
        Sweep.from_file(written)


def test_reduction_of_a_results_file_and_the_post_hook(tmp_path):
    """The scalars against the channels computed here from the same file; an evaluator's values
    reach the record; raildyn.post's evaluate is used exactly when raildyn has it."""
    path = tmp_path / "p.nc"
    rd.case.run_case(_tiny(), path).dataset.close()
    r = reduce_results(path, ("carbody_floor_centre.acc_*",), evaluate=_evaluator)
    with rd.open_results(path) as ds:
        z = ds["carbody_floor_centre.acc_z"].values
        q, y = ds["contact_2_left.Q"].values, ds["contact_2_left.Y"].values
        f = ds["mount_traction_converter_3.fz"].values
    assert set(r["channel_rms"]) == {"carbody_floor_centre.acc_y", "carbody_floor_centre.acc_z"}
    assert r["channel_rms"]["carbody_floor_centre.acc_z"] == pytest.approx(np.std(z), rel=1e-12)
    assert r["channel_max"]["carbody_floor_centre.acc_z"] == pytest.approx(np.max(np.abs(z)), rel=1e-12)
    assert r["units"]["carbody_floor_centre.acc_z"] == "m/s^2"
    assert len(r["y_over_q_max"]) == 8
    assert r["y_over_q_max"]["contact_2_left"] == pytest.approx(np.max(np.abs(y) / q), rel=1e-12)
    assert r["dq_over_q_max"]["contact_2_left"] == pytest.approx(np.max(1 - q / np.mean(q)), rel=1e-12)
    assert r["mount_force_amplitude"]["mount_traction_converter_3"]["fz"] == pytest.approx(
        np.max(np.abs(f - np.mean(f))), rel=1e-12)
    assert r["post"] == {"samples_seen": {"value": float(len(z)), "units": "", "long_name": ""}}
    try:
        from raildyn.post import evaluate
    except ImportError:
        evaluate = None
    assert post_evaluator() is evaluate


def _evaluator(path):
    with rd.open_results(path) as ds:
        return {"samples_seen": ds.sizes["time"]}


# -- running ------------------------------------------------------------------------------------

def test_local_pool_runs_summarises_and_a_rerun_skips(tmp_path):
    sweep = Sweep.grid(_tiny(), {"run.speed": [60.0, 80.0], "vehicle.overrides.carbody.num_modes": [2, 4]},
                       name="grid")
    seen = []
    result = run_sweep(sweep, tmp_path, workers=2, progress=lambda done, total, rec: seen.append((done, total)))
    assert result.completed and result.ran == 4 and result.skipped == 0 and seen[-1] == (4, 4)
    s = xr_open(result.summary_path)
    assert s["status"].dims == ("run.speed", "vehicle.overrides.carbody.num_modes")
    assert list(s["run.speed"].values) == [60.0, 80.0]
    assert list(s["vehicle.overrides.carbody.num_modes"].values) == [2, 4]
    assert (s["status"].values == "completed").all() and (s["wall_seconds"].values > 0).all()
    assert set(s["wheel"].values) == {f"contact_{w}_{side}" for w in range(1, 5) for side in ("right", "left")}
    assert s["mount_force_amplitude"].sizes["mount"] == 8
    # each point's file holds its case and its own results; the summary's values are that file's
    point = sweep.points()[2]  # 80 m/s, 2 modes
    with rd.open_results(tmp_path / "points" / s["file"].values[1, 0]) as ds:
        assert Case.from_dict(yaml.safe_load(ds.attrs["case"])) == point.case
        z = ds["carbody_floor_centre.acc_z"].values
    rms = s["channel_rms"].sel({"run.speed": 80.0, "vehicle.overrides.carbody.num_modes": 2,
                                "channel": "carbody_floor_centre.acc_z"})
    assert float(rms) == pytest.approx(np.std(z), rel=1e-12)
    assert s["key"].values[1, 0] == point.key
    # the point reruns alone from its case: the same channels
    alone = rd.case.run_case(point.case, tmp_path / "alone.nc").dataset
    assert np.allclose(alone["carbody_floor_centre.acc_z"].values, z, rtol=0, atol=1e-12)
    alone.close()
    before = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "points").iterdir()}
    again = run_sweep(sweep, tmp_path, workers=2, progress=False)
    assert again.ran == 0 and again.skipped == 4 and again.completed
    assert {p.name: p.stat().st_mtime_ns for p in (tmp_path / "points").iterdir()} == before
    # a sweep that adds a speed runs only the new points
    wider = Sweep.grid(_tiny(), {"run.speed": [60.0, 80.0, 90.0], "vehicle.overrides.carbody.num_modes": [2, 4]},
                       name="grid")
    assert run_sweep(wider, tmp_path, workers=2, progress=False).ran == 2
    s.close()


def xr_open(path):
    import xarray as xr

    return xr.open_dataset(path, engine="netcdf4")


def test_a_failing_point_is_recorded_and_the_sweep_goes_on(tmp_path):
    missing = str(tmp_path / "no_such_wheel.csv")
    sweep = Sweep.zip(_tiny(), {"profiles.wheel": ["S1002", missing, "S1002"], "run.speed": [60.0, 70.0, 80.0]})
    result = run_sweep(sweep, tmp_path / "out", workers=2, progress=False)
    s = result.summary
    assert list(s["status"].values) == ["completed", "failed", "completed"]
    assert "no_such_wheel.csv" in s["error"].values[1] and s["error"].values[0] == ""
    assert list(s["profiles.wheel"].values) == ["S1002", missing, "S1002"] and s["run.speed"].dims == ("point",)
    assert np.isnan(s["channel_rms"].values[1]).all() and np.isfinite(s["channel_rms"].values[0]).all()
    assert result.counts["failed"] == 1 and not result.completed
    assert run_sweep(sweep, tmp_path / "out", workers=1, progress=False).ran == 0  # failures are final ...
    again = run_sweep(sweep, tmp_path / "out", workers=1, progress=False, retry_failed=True)  # ... unless asked
    assert again.ran == 1 and again.counts["failed"] == 1


def test_a_killed_local_worker_has_its_point_retried_and_nothing_finished_is_lost(tmp_path):
    quick = _tiny()
    long = _tiny(**LONG)
    sweep = Sweep.zip(quick, {"run": [quick.run.model_dump(), long.run.model_dump(),
                                      {**long.run.model_dump(), "speed": 11.0}]})
    killed = {}
    killer = threading.Thread(target=lambda: killed.update(_kill_first_running_worker(tmp_path, 1)))
    killer.start()
    result = run_sweep(sweep, tmp_path, workers=2, progress=False)
    killer.join()
    assert result.completed, result.summary["error"].values
    keys = {p.key[:16]: p for p in sweep.points()}
    victim = keys[killed["key16"]]
    s = result.summary
    assert s["attempt"].values[victim.index] == 2
    assert not s["file"].values[victim.index].startswith(killed["key16"] + ".partial")
    record = Store(tmp_path).read_record(victim.key)
    assert record["worker"].split(":")[1] != str(killed["pid"])
    for name, before in killed["records"].items():  # finished before the kill: kept as it was
        assert json.loads((tmp_path / "points" / name).read_text()) == before
    assert _partials(tmp_path) == []


# -- Dask ---------------------------------------------------------------------------------------

def test_dask_local_cluster_runs_the_points(tmp_path):
    from distributed import Client, LocalCluster

    sweep = Sweep.zip(_tiny(), {"run.speed": [60.0, 70.0, 80.0]})
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        result = run_sweep(sweep, tmp_path, client=client, progress=False)
        worker_pids = set(client.run(os.getpid).values())
    assert result.completed and result.ran == 3
    pids = {int(Store(tmp_path).read_record(p.key)["worker"].split(":")[1]) for p in sweep.points()}
    assert pids <= worker_pids and os.getpid() not in pids
    local = run_sweep(sweep, tmp_path / "local", workers=1, progress=False)  # the same results locally
    # (not to the last bit: two runs of one case differ by about 1e-8 relative, and these cars at rest
    # on smooth rigid track have channels at round-off level, 1e-7 m/s^2)
    for name in ("channel_rms", "channel_max", "mount_force_amplitude"):
        assert np.allclose(local.summary[name].values, result.summary[name].values, rtol=1e-4, atol=1e-9), name


def _start_cluster(tmp_path, workers: int = 2):
    """A Dask scheduler and `workers` workers as separate processes on loopback (the dask command
    line through ``python -m distributed.cli``), sharing this process's environment."""
    scheduler_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                               "--port", "0", "--no-dashboard", "--scheduler-file", str(scheduler_file)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    deadline = time.time() + 60
    while not scheduler_file.exists() and time.time() < deadline:
        time.sleep(0.1)
    address = json.loads(scheduler_file.read_text())["address"]
    for k in range(workers):
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads",
                                       "1", "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1",
                                       "--name", f"w{k}"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return address, procs


def _wait_for_workers(address: str, n: int) -> None:
    from distributed import Client

    with Client(address, timeout=30) as client:
        client.wait_for_workers(n, timeout=60)


def test_dask_cluster_of_processes_retries_the_point_of_a_killed_worker(tmp_path):
    address, procs = _start_cluster(tmp_path)
    try:
        _wait_for_workers(address, 2)
        quick, long = _tiny(), _tiny(**LONG)
        sweep = Sweep.zip(quick, {"run": [quick.run.model_dump(), long.run.model_dump(),
                                          {**long.run.model_dump(), "speed": 11.0}]})
        out = tmp_path / "out"
        killed = {}
        killer = threading.Thread(target=lambda: killed.update(_kill_first_running_worker(out, 1)))
        killer.start()
        result = run_sweep(sweep, out, scheduler=address, progress=False)
        killer.join()
        assert result.completed, result.summary["error"].values
        victim = {p.key[:16]: p for p in sweep.points()}[killed["key16"]]
        record = Store(out).read_record(victim.key)
        assert record["status"] == "completed" and record["worker"].split(":")[1] != str(killed["pid"])
        for name, before in killed["records"].items():
            assert json.loads((out / "points" / name).read_text()) == before
        assert _partials(out) == []
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            p.wait(timeout=30)


# -- the command line -------------------------------------------------------------------------

def test_ctrl_c_stops_scheduling_lets_the_running_point_finish_and_the_summary_is_consistent(tmp_path):
    """`raildyn sweep` with one worker, SIGINT to its process group (as Ctrl-C in a terminal) while
    the second point runs: exit 130, that point finishes, the rest are not run, the summary on disk
    says so; a rerun runs only the rest."""
    base = _tiny(**LONG).to_file(tmp_path / "long.yaml")
    definition = {"name": "stop", "base": base.name, "design": "zip",
                  "parameters": [{"path": "run.speed", "values": [12.0, 10.0, 11.0, 13.0]}]}
    (tmp_path / "stop.yaml").write_text(yaml.safe_dump(definition))
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "raildyn", "sweep", str(tmp_path / "stop.yaml"), "-o", str(out),
                             "--workers", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    deadline = time.time() + 180
    while time.time() < deadline and not (len(list((out / "points").glob("*.json"))) == 1 and _partials(out)):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stdout + stderr
    assert "stopped" in stdout
    s = xr_open(out / "summary.nc")
    status = list(s["status"].values)
    assert status[:2] == ["completed", "completed"] and status[2:] == ["not_run", "not_run"], status
    assert all((out / "points" / f).exists() for f in s["file"].values[:2]) and list(s["file"].values[2:]) == ["", ""]
    assert s.attrs["points_not_run"] == 2
    s.close()
    assert _partials(out) == []
    rest = run_sweep(Sweep.from_file(tmp_path / "stop.yaml"), out, workers=2, progress=False)
    assert rest.ran == 2 and rest.skipped == 2 and rest.completed


def test_cli_refuses_an_invalid_sweep_file(tmp_path):
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump({"parameters": [{"path": "run.sped", "values": [1.0]}]}))
    proc = subprocess.run([sys.executable, "-m", "raildyn", "sweep", str(tmp_path / "bad.yaml"), "-o",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "run.sped" in proc.stdout and "point 0" in proc.stdout, proc.stdout
