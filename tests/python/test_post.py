"""raildyn.post: comfort, safety and stability post-processing (docs/post.md).

The physics checks are the verification manual's cases (raildyn/verification/post.py, area
``post``), each with its reference and tolerance; here they run as tests, next to checks that
each reference can fail, the handling of numpy and xarray inputs, the errors, and evaluate()
on a results dataset with the standard channels."""

import json
import math

import numpy as np
import pytest
import xarray as xr

from raildyn import ModelError, post
from raildyn.post import sperling, weightings
from raildyn.verification import post as cases

# --- the physics: verification cases (reference and tolerance in each Check) -----------------

@pytest.mark.parametrize("run", [
    cases.sperling_sinusoids,  # hand formula 0.896 (A^3 F / f)^0.1, 16 frequencies in all bands, 1e-9
    cases.weighting_analytic,  # |H| of Wb and Wp written out in real arithmetic, 1e-12
    cases.weighting_iso8041,  # ISO 8041-1 Annex B Wk, Wd, Wc at 31 band centres, half a unit of 4 digits
    cases.weighting_iso2631,  # ISO 2631-1 Table 3 Wk, Wd, one unit of 3 digits (Wd 10 Hz: known gap)
    cases.weighting_digital,  # frequency-domain realisation vs analogue H up to 0.45 fs, 1e-6
    cases.psd_sinusoids,  # a^2 / 2 per line (1e-6), FFT amplitude on a bin (1e-9)
    cases.psd_white_noise,  # Parseval 5e-3, level 2 sigma^2 / fs 1e-2
    cases.octave_sinusoid,  # a / sqrt(2) in its band, 1e-6
    cases.frame_criterion,  # bursts of 5, 6, 12 half cycles counted exactly; hunting flagged, noise passed
    cases.sum_y_criterion,  # a / sqrt(2) within 1 %, verdicts against (10 + P0/3)/2
    cases.percentiles,  # normal quantiles 1e-3, uniform exact, sliding means exact
    cases.safety_limits,  # Nadal, Prud'homme, constant Y/Q and dQ/Q0
], ids=lambda f: f.__name__)
def test_post_against_references(run):
    checks = run()
    failed = [f"{c.id}: value {c.value!r}, reference {c.reference!r} ± {c.allowed!r} ({c.source})"
              for c in checks if c.passed == bool(c.known_gap)]  # a known gap must still fail
    assert checks and not failed, "\n".join(failed)


# --- each reference can fail -------------------------------------------------------------------

def test_sperling_check_fails_with_the_other_direction_or_off_the_bin():
    """The sinusoid check is sensitive: the lateral correction on a vertical 8 Hz signal moves W by
    (650/400)^0.1 - 1 = 5 %, and a frequency between bins (8.1 Hz) leaks and moves it by > 1 %, both far
    beyond the 1e-9 tolerance."""
    fs, t = 200.0, np.arange(3000) / 200.0
    ref = cases.hand_sperling(0.5, 8.0, "vertical")
    lateral = post.sperling_index(0.5 * np.sin(2 * np.pi * 8.0 * t), "lateral", fs).value
    assert abs(lateral / ref - 1) > 0.04
    off = post.sperling_index(0.5 * np.sin(2 * np.pi * 8.1 * t), "vertical", fs).value
    assert abs(off / cases.hand_sperling(0.5, 8.1, "vertical") - 1) > 0.01


def test_sperling_hand_value():
    """0.5 m/s^2 at 4 Hz, vertical: A = 50 cm/s^2, F = 0.325 * 16 = 5.2, W = 0.896 (125000 * 5.2 / 4)^0.1
    = 2.974 (by hand, 4 digits); equivalently 3.57 (0.5^3 * 5.2 / 4)^0.1 with A in m/s^2 (0.1 %)."""
    assert sperling.sinusoid_index(0.5, 4.0, "vertical") == pytest.approx(2.974, abs=5e-4)
    assert 3.57 * (0.5**3 * 5.2 / 4) ** 0.1 == pytest.approx(2.974, rel=1e-3)


def test_weighting_checks_are_sensitive_to_the_step_normalisation_and_phase():
    """H_s normalised to 1 at high frequency instead would scale Wb by (f5/f6)^2 = 0.39 at 8 Hz; a
    realisation with the conjugate phase (a sign slip in the FFT) would miss the complex reference by
    2 |sin(phase)|, > 0.1 at 4 Hz."""
    wb = post.weighting("Wb")
    assert abs(wb.magnitude(8.0) * (2.5 / 4.0) ** 2 / cases.hand_magnitude(wb, 8.0) - 1) > 0.5
    h = complex(wb.response(4.0))
    assert abs(h.conjugate() - h) / abs(h) > 0.1


def test_welch_parseval_is_sensitive_to_the_scaling():
    """A density left without the window's energy normalisation (Hann: mean(w^2) = 3/8) breaks Parseval
    by 62 %, far outside the 5e-3 of the white-noise check."""
    x = np.random.default_rng(1).normal(0, 1, 2**14)
    s = post.psd(x, 100.0, segment=10.24)
    assert s.band_power(0, 50) / np.var(x) == pytest.approx(1.0, abs=0.02)
    assert abs(s.band_power(0, 50) * 3 / 8 / np.var(x) - 1) > 0.5


# --- inputs, types, errors ---------------------------------------------------------------------

def _data_array(values, fs, name="carbody_floor_centre.acc_z"):
    t = np.arange(values.size) / fs
    return xr.DataArray(values, coords={"time": t}, dims="time", name=name, attrs={"units": "m/s^2"})


def test_data_array_gives_its_rate_and_keeps_its_form():
    fs = 200.0
    x = np.sin(2 * np.pi * 3.0 * np.arange(4000) / fs)
    da = _data_array(x, fs)
    assert post.sperling_index(da, "vertical").value == pytest.approx(post.sperling_index(x, "vertical", fs).value,
                                                                      rel=1e-12)
    filtered = post.band_pass(da, 0.5, 10.0)
    assert isinstance(filtered, xr.DataArray) and filtered.name == da.name
    assert filtered.attrs["units"] == "m/s^2" and "zero phase" in filtered.attrs["filter"]
    np.testing.assert_array_equal(filtered["time"].values, da["time"].values)
    weighted = post.apply_weighting(da, "Wb")
    assert isinstance(weighted, xr.DataArray) and "Wb" in weighted.attrs["weighting"]


def test_causal_and_zero_phase_filters_differ_in_delay():
    """A zero-phase band-pass keeps a sinusoid in phase; the causal one delays it."""
    fs, f = 500.0, 5.0
    t = np.arange(int(10 * fs)) / fs
    x = np.sin(2 * np.pi * f * t)
    mid = (t > 3) & (t < 7)
    zero = post.fit_sinusoid(t[mid], post.band_pass(x, 0.5, 10.0, fs)[mid], f)
    causal = post.fit_sinusoid(t[mid], post.band_pass(x, 0.5, 10.0, fs, zero_phase=False)[mid], f)
    assert abs(np.angle(zero)) < 1e-3 and abs(np.angle(causal)) > 0.3


def test_errors_name_the_field_the_value_and_what_was_expected():
    x = np.zeros(1000)
    with pytest.raises(ModelError, match="field 'fs' is missing: expected the sampling rate"):
        post.psd(x)
    with pytest.raises(ModelError, match=r"field 'direction' = 'up': expected one of \('vertical', 'lateral'\)"):
        post.sperling_index(x, "up", 100.0)
    with pytest.raises(ModelError, match=r"field 'window' = 5.0 s needs 500 samples, the signal has 100"):
        post.sperling_index(np.zeros(100), "vertical", 100.0)
    with pytest.raises(ModelError, match="field 'name' = 'Wz' is unknown: expected one of"):
        weightings.weighting("Wz")
    with pytest.raises(ModelError, match=r"field .high. = 60 Hz of the band-pass is outside \(0, 50\) Hz: expected"):
        post.band_pass(x, 0.5, 60.0, 100.0)
    with pytest.raises(ModelError, match="field 'speed' = None: expected a positive speed"):
        post.assess_derailment(x, x + 1, "left", 100.0)
    with pytest.raises(ModelError, match="non-finite value at sample 3"):
        post.psd(np.array([0, 1, 2, np.nan, 4.0]), 10.0)
    t = np.array([0.0, 0.1, 0.2, 0.35])
    with pytest.raises(ModelError, match="not uniformly sampled"):
        post.psd(xr.DataArray(np.zeros(4), coords={"time": t}, dims="time"))


def test_nmv_counts_a_missing_direction_as_zero_and_says_so():
    fs = 100.0
    t = np.arange(int(30 * fs)) / fs
    y, z = 0.1 * np.sin(2 * np.pi * 1.0 * t), 0.2 * np.sin(2 * np.pi * 6.0 * t)
    r = post.comfort_index(y=y, z=z, fs=fs)
    # steady sinusoids: each window's weighted r.m.s. is |W(f)| a / sqrt(2) (first window: the start transient)
    ay = post.weighting("Wd").magnitude(1.0) * 0.1 / math.sqrt(2)
    az = post.weighting("Wb").magnitude(6.0) * 0.2 / math.sqrt(2)
    assert r.value == pytest.approx(6 * math.hypot(ay, az), rel=2e-3)
    assert r.p95["x"] is None and r.windows == 6
    assert "x not given" in r.assessment("nmv").note


def test_continuous_comfort_of_a_sinusoid():
    fs = 100.0
    t = np.arange(int(30 * fs)) / fs
    cc = post.continuous_comfort(_data_array(0.3 * np.sin(2 * np.pi * 2.0 * t), fs), "y")
    assert np.isnan(cc.values[0]) and cc.attrs["units"] == "m/s^2"
    late = cc.values[t > 20]
    assert late == pytest.approx(post.weighting("Wd").magnitude(2.0) * 0.3 / math.sqrt(2), rel=1e-3)


def test_iso2631_uses_wk_vertically():
    fs = 100.0
    t = np.arange(int(60 * fs)) / fs
    x = np.sin(2 * np.pi * 5.0 * t)
    aw = post.iso2631_weighted_rms(x, "z", fs)
    assert aw == pytest.approx(post.weighting("Wk").magnitude(5.0) / math.sqrt(2), rel=5e-3)
    assert aw != pytest.approx(post.weighting("Wb").magnitude(5.0) / math.sqrt(2), rel=5e-3)


# --- evaluate() on a results dataset -----------------------------------------------------------

def _results(duration=12.0, fs=200.0, hunting=False):
    """A dataset with raildyn's standard channel names (docs/cases.md) and known content."""
    t = np.arange(int(duration * fs)) / fs
    data = {"carbody_floor_centre.acc_z": 0.3 * np.sin(2 * np.pi * 2.0 * t),
            "carbody_floor_centre.acc_y": 0.2 * np.sin(2 * np.pi * 1.0 * t),
            "carbody_floor_bogie_1.acc_z": 0.3 * np.sin(2 * np.pi * 2.0 * t),
            "bogie_1.y.acc": (9.0 if hunting else 1.0) * np.sin(2 * np.pi * 6.0 * t)}
    for w in (1, 2):
        for side, s in (("right", 1.0), ("left", -1.0)):
            data[f"contact_{w}_{side}.Q"] = 70e3 + 5e3 * np.sin(2 * np.pi * 3.0 * t)
            data[f"contact_{w}_{side}.Y"] = s * 7e3 + 1e3 * np.sin(2 * np.pi * 6.0 * t)
    ds = xr.Dataset({k: ("time", v, {"units": "N" if ".Q" in k or ".Y" in k else "m/s^2"}) for k, v in data.items()},
                    coords={"time": t}, attrs={"speed": 50.0, "case_name": "synthetic"})
    return ds


def test_evaluate_gives_derived_variables_with_method_and_standard():
    out = post.evaluate(_results())
    w = out["sperling_vertical.carbody_floor_centre"]
    assert float(w) == pytest.approx(sperling.sinusoid_index(0.3, 2.0, "vertical"), rel=1e-9)
    assert "GB/T 5599" in w.attrs["standard"] and "5 s windows" in w.attrs["method"] and w.attrs["limit"] == 3.0
    yq = out["derailment_quotient.contact_1_left"]
    assert "2 m" in yq.attrs["method"] and "EN 14363" in yq.attrs["standard"] and yq.attrs["passed"] == 1
    assert 0.08 < float(yq) < 0.13  # 7 kN outwards on 65-75 kN, filtered and averaged over 2 m
    assert float(out["lateral_force.wheelset_1"]) < 2.1e3  # the outward forces cancel: 2 kN of the 6 Hz part
    assert out["frame_stability.bogie_1"].attrs["passed"] == 1
    assert "nmv.carbody_floor_centre" in out and "iso2631_av.carbody_floor_centre" in out
    assert out["wheel_unloading.contact_2_right"].attrs["limit"] == 0.6
    assert out["sum_y_rms.wheelset_1"].attrs["passed"] == 1  # 600 m: six 100 m windows
    assert json.loads(out.attrs["not_evaluated"]) == []


def test_evaluate_flags_hunting_and_lists_what_a_short_run_cannot_give():
    out = post.evaluate(_results(hunting=True))
    assert out["frame_stability.bogie_1"].attrs["passed"] == 0
    short = post.evaluate(_results(duration=1.0))
    assert "sperling_vertical.carbody_floor_centre" not in short
    assert any("Sperling vertical" in s and "5.0 s" in s for s in json.loads(short.attrs["not_evaluated"]))


def test_evaluate_gb_method_and_file(tmp_path):
    path = tmp_path / "synthetic.nc"
    _results().to_netcdf(path)
    out = post.evaluate(path, safety_method="GB/T 5599")
    assert "GB/T 5599" in out["derailment_quotient.contact_1_left"].attrs["standard"]
    assert "low-pass 20 Hz" in out["derailment_quotient.contact_1_left"].attrs["method"]
    assert out["lateral_force.wheelset_1"].attrs["limit"] == pytest.approx(0.85 * (10e3 + 140e3 / 3), rel=1e-6)


def test_report_shows_the_assessments(tmp_path):
    from raildyn.report import report

    path = tmp_path / "synthetic.nc"
    _results().to_netcdf(path)
    page = report(path).read_text()
    assert "ride comfort, running safety and stability" in page and "derailment quotient" in page
    assert "EN 14363" in page and "GB/T 5599" in page


def test_octave_bands_are_iec_nominal_and_stop_below_nyquist():
    x = np.random.default_rng(0).normal(size=20000)
    bands = post.third_octave_bands(x, 100.0, fmin=1.0, fmax=500.0)
    assert list(bands.nominal[:10]) == [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0]
    assert bands.nominal[-1] == 40.0 and bands.upper[-1] < 50.0
    with pytest.raises(ModelError, match=r"lasts 10 s: expected at least 34.58 s for the 0.5 Hz band"):
        post.third_octave_bands(x[:1000], 100.0, fmin=0.5)


def test_evaluate_follows_a_speed_profile_and_needs_a_speed():
    """With run.profile in the case attribute the distance is the travel profile's s(t): a run
    braking from 50 to 30 m/s covers less than 50 m/s * t."""
    import yaml

    ds = _results()
    t = ds["time"].values
    ds.attrs["case"] = yaml.safe_dump({"run": {"profile": {"distance": [0.0, 600.0], "speed": [50.0, 30.0]}}})
    d = post.travelled(ds, t)
    assert d[0] == 0 and 400 < d[-1] < 0.99 * 50 * t[-1]
    assert np.all(np.diff(d) > 0)
    del ds.attrs["speed"], ds.attrs["case"]
    skipped = json.loads(post.evaluate(ds).attrs["not_evaluated"])
    assert any("field 'speed' = None" in s for s in skipped)
    assert "lateral_force.wheelset_1" in post.evaluate(ds, speed=50.0)
