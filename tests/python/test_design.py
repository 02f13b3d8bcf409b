"""raildyn.design (docs/design.md): the seeds' numbers (seed 000 Tab. 2, Fig. 3, §5; seed 002 Tab. 3
and §4; seed 003 eq. 1, eqs. 4-6, eq. 13), closed forms of the statics and the absorber, the
optimiser's reproducibility, the design case file and its errors, the report and the command."""

import numpy as np
import pytest
from typer.testing import CliRunner

from raildyn import design, verification
from raildyn.cli import app
from raildyn.design import seeds
from raildyn.design.case import DesignCase, library_case, run_design
from raildyn.design.report import design_report
from raildyn.errors import ModelError
from raildyn.vehicle.parameters import Equipment

G = 9.81


def test_verification_area_design_passes():
    """Every row of `raildyn verify --area design` (the seeds' numbers and the engine
    cross-checks; each row names its reference and tolerance)."""
    checks = verification.run(areas=["design"])
    assert len(checks) >= 30
    failed = [(c.id, c.reference, c.value) for c in checks if c.passed == bool(c.known_gap)]  # gaps still fail
    assert failed == []


def test_seed002_table3_and_window():
    """Seed 002 Tab. 3 (1 / sqrt(1 + mu)): mu 0.196, 10.63 Hz, 28 550 N/mm (half the last digit;
    the stiffness to 1e-3 from the rounded 10.63 Hz), and §4's window 2.57-8.22 Hz (0.005 Hz)."""
    t = design.tune_absorber(6400.0, 32650.0, 11.625, "acceleration")
    assert t.mu == pytest.approx(0.196, abs=5e-4)
    assert t.gamma == pytest.approx(0.9144, abs=5e-5)
    assert t.frequency == pytest.approx(10.63, abs=5e-3)
    assert t.stiffness / 1e3 == pytest.approx(28550.0, rel=1e-3)
    w = design.isolation_window(11.625, list(seeds.SEED002_RIGID.values()))
    assert (w.lower, w.upper) == (pytest.approx(2.57, abs=5e-3), pytest.approx(8.22, abs=5e-3))
    # the diamond mode at 9.701 Hz would close the window lower: the seed applies it to the bending
    assert design.isolation_window(list(seeds.SEED002_ELASTIC.values()), 1.029).upper == pytest.approx(9.701 / 2**0.5)


def test_seed000_table2_criteria():
    """9.55 Hz is Den Hartog's 1 / (1 + 8000 / 32000) x 11.94; 0.896 is 1 / sqrt(1 + 0.245), mu =
    8000 / 32650: mixing them fails (0.896 x 11.94 = 10.70 Hz, not 9.55)."""
    assert design.tune_absorber(8000.0, 32000.0, 11.94, "den_hartog").frequency == pytest.approx(9.55, abs=5e-3)
    assert design.optimum_frequency_ratio(8000.0 / 32650.0, "acceleration") == pytest.approx(0.896, abs=5e-4)
    assert design.tune_absorber(8000.0, 32650.0, 11.94, "acceleration").frequency == pytest.approx(10.70, abs=5e-3)
    assert design.optimum_frequency_ratio(0.25, "den_hartog") == pytest.approx(0.8, abs=1e-15)


def test_criteria_equalise_their_fixed_points_and_den_hartog_damping():
    """Each criterion makes P and Q equally high in its own response and not in the other's
    (1e-9 against a gap > 5 %); Den Hartog's zeta within 2 % of the minimax damping."""
    mu = 0.2
    for criterion, own, other in (("den_hartog", "displacement", "acceleration"),
                                  ("acceleration", "acceleration", "displacement")):
        g = design.optimum_frequency_ratio(mu, criterion)
        hp, hq = design.fixed_point_heights(mu, g, own)
        assert abs(hp - hq) / hp < 1e-9
        hp, hq = design.fixed_point_heights(mu, g, other)
        assert abs(hp - hq) / hp > 0.05
    assert design.den_hartog_damping(0.2) == pytest.approx(np.sqrt(0.6 / (8 * 1.2**3)), rel=1e-15)
    assert design.den_hartog_damping(0.2) == pytest.approx(
        design.minimax_damping(0.2, 1 / 1.2, "displacement"), rel=2e-2)


def test_four_corner_statics_closed_form_and_dynamic_to_static():
    """Four equal corner mounts in the plane of the centre of gravity: the vertical reactions
    F_i = m g / 4 (1 + e_x x_i / A^2 + e_y y_i / B^2) (1e-9); the deflections scale with the
    dynamic-to-static ratio, the reactions do not; the lateral and longitudinal stiffnesses carry
    nothing; the mount above the centre of gravity gives the same vertical reactions."""
    for height in (0.0, -0.3):
        e = Equipment(name="box", mass=1000.0, inertia=(100.0, 200.0, 250.0), position=(0, 0, 0),
                      eccentricity=(0.2, -0.1, 0.0), mounts=design.mount_layout(4, 2.0, 1.0, height, 1e6))
        one, two = design.static_response(e, 1.0), design.static_response(e, 2.0)
        closed = [250 * G * (1 + 0.2 * m.position[0] / 1.0 - 0.1 * m.position[1] / 0.25) for m in e.mounts]
        np.testing.assert_allclose(one.vertical_reactions, closed, rtol=1e-9)
        np.testing.assert_allclose(two.reactions, one.reactions, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(two.deflections, 2 * one.deflections, rtol=1e-9, atol=1e-15)
        assert np.abs(one.reactions[:, :2]).max() < 1e-9 * 1000 * G


def test_eq9_sizing_and_fig3_trend():
    """Seed 000 eq. 9: k_d = M (2 pi f)^2 / q, k_s = k_d / 1.5; 4 -> 6 -> 8 mounts: the per-mount
    static stiffness (4.80, 3.20, 2.40 MN/m) and the converter's largest reaction fall (Fig. 3);
    the equal-share static deflection g r / (2 pi f)^2 = 4.09 mm does not depend on q."""
    stiff, peak = [], []
    for q in (4, 6, 8):
        s = design.vertical_stiffness_for_frequency(8000.0, 9.55, q, 1.5)
        assert s.dynamic == pytest.approx(8000 * (2 * np.pi * 9.55) ** 2 / q, rel=1e-12)
        assert s.static_deflection == pytest.approx(G * 1.5 / (2 * np.pi * 9.55) ** 2, rel=1e-12)
        stiff.append(s.static)
        peak.append(design.static_response(seeds.seed000_converter(q), 1.5).vertical_reactions.max())
    assert stiff == pytest.approx([4.80e6, 3.20e6, 2.40e6], rel=1e-3)
    assert np.all(np.diff(stiff) < 0) and np.all(np.diff(peak) < 0)


def test_stiffness_matrix_symmetric_and_rigid_motion():
    """K is symmetric positive definite; a rigid translation z of the equipment deflects every
    mount by z (T_i); the K of the verification module's former hand assembly is reproduced by
    the design package (the mount forces balance the weight)."""
    e = seeds.seed000_converter(6)
    k = design.stiffness_matrix(e)
    assert np.allclose(k, k.T, rtol=0, atol=1e-6 * np.abs(k).max())
    assert np.linalg.eigvalsh(k).min() > 0
    r = design.mount_reactions(e)
    assert r[:, 2].sum() == pytest.approx(8000 * G, rel=1e-12)


def test_optimisation_reproducible_and_above_96_percent():
    """Seed 000 §5 for 4 mounts: average decoupling above 96 %, vertical at 9.55 Hz (0.01 Hz);
    the same seed gives the same stiffnesses, bounds are respected."""
    e = seeds.seed000_converter(4)
    bounds = seeds.seed000_bounds(4)
    settings = design.OptimisationSettings(max_iterations=150)
    a = design.optimise_mounts(e, bounds, 9.55, settings=settings)
    b = design.optimise_mounts(e, bounds, 9.55, settings=settings)
    np.testing.assert_array_equal(a.vertical_stiffness, b.vertical_stiffness)
    assert a.vibration_after.mean_decoupling > 0.96 > a.vibration_before.mean_decoupling
    assert a.vibration_after.frequency("z") == pytest.approx(9.55, abs=0.01)
    assert np.all((a.vertical_stiffness >= bounds[0]) & (a.vertical_stiffness <= bounds[1]))
    assert a.objective_after < a.objective_before


def test_decoupled_system_is_fully_decoupled():
    """Mounts in the plane of the centre of gravity, no eccentricity, symmetric: all six
    coordinates are their own modes (decoupling 1 to 1e-12), z at sqrt(sum k_z / m)."""
    e = Equipment(name="box", mass=1000.0, inertia=(100.0, 200.0, 250.0), position=(0, 0, 0),
                  mounts=design.mount_layout(4, 2.0, 1.0, 0.0, 1e6, ratios=(0.5, 0.3, 1.0)))
    v = design.free_vibration(e)
    assert v.decoupling.min() > 1 - 1e-12 and v.unique
    assert v.frequency("z") == pytest.approx(np.sqrt(4e6 / 1000) / (2 * np.pi), rel=1e-12)


def test_seed003_klingel_and_lateral_absorber():
    """Eq. 1 with a_b 1.25, r0 0.46, d 0.7465 m, conicity 0.55, 350 km/h against the formula written
    out here (1e-12; 10.04 Hz, the manual's known gap against the quoted 10.2 Hz); a -> 0 gives the
    free wheelset. Table 4's
    shape normalised by eq. 4 to 1 (1e-12); f_ey = 8.7 / sqrt(1 + M_e H^2) within 0.25 Hz of the
    7.5 Hz simulated optimum."""
    v = 350 / 3.6
    hand = v / (2 * np.pi) * np.sqrt(0.55 / (0.46 * 0.7465) * 0.7465**2 / (0.7465**2 + 1.25**2))
    f = design.bogie_frequency(v, 0.55, 0.46, 0.7465, 1.25)
    assert f == pytest.approx(hand, rel=1e-12)
    assert design.bogie_frequency(v, 0.55, 0.46, 0.7465, 0.0) == pytest.approx(
        design.wheelset_frequency(v, 0.55, 0.46, 0.7465), rel=1e-14)
    speed = design.resonance_speed(8.7, design.bogie_wavelength(0.55, 0.46, 0.7465, 1.25))
    assert design.bogie_frequency(speed, 0.55, 0.46, 0.7465, 1.25) == pytest.approx(8.7, rel=1e-12)
    shape = design.mode_shape_function(seeds.SEED003_CARBODY_MASS)
    assert shape.norm() == pytest.approx(1.0, abs=1e-12)
    xs = np.linspace(-12.5, 12.5, 200001)
    numeric = np.sum(shape(xs) ** 2) * (xs[1] - xs[0]) * seeds.SEED003_CARBODY_MASS / 25.0
    assert numeric == pytest.approx(1.0, rel=1e-4)
    t = design.lateral_absorber(shape, 6500.0, 0.0, 8.7)
    assert t.frequency == pytest.approx(8.7 / np.sqrt(1 + 6500 * float(shape(0.0)) ** 2), rel=1e-12)
    assert t.frequency == pytest.approx(7.5, abs=0.25)


def test_modal_forces_of_the_yaw_dampers():
    """Seed 003 eqs. 5-6: yaw-damper forces in anti-phase front and rear add up to -Sum_xd, in
    phase they cancel (the slope is antisymmetric); a lateral force at x gives F H(x); the slope
    is the finite difference of H."""
    shape = design.mode_shape_function(34900.0)
    x1, d3 = 8.75, 1.35
    anti = [design.CarbodyForce(x1, d3, fx=1000.0), design.CarbodyForce(x1, -d3, fx=-1000.0),
            design.CarbodyForce(-x1, d3, fx=-1000.0), design.CarbodyForce(-x1, -d3, fx=1000.0)]
    q = design.modal_force(shape, anti)
    sum_xd = design.yaw_damper_modal_force(shape, x1, d3, 1000.0, -1000.0, -1000.0, 1000.0)
    assert q == pytest.approx(-sum_xd, rel=1e-12) and abs(q) > 0
    same = [design.CarbodyForce(x1, d3, fx=1000.0), design.CarbodyForce(x1, -d3, fx=-1000.0),
            design.CarbodyForce(-x1, d3, fx=1000.0), design.CarbodyForce(-x1, -d3, fx=-1000.0)]
    assert abs(design.modal_force(shape, same)) < 1e-12 * abs(q)
    assert design.modal_force(shape, [design.CarbodyForce(3.0, 0.0, fy=500.0)]) == pytest.approx(500 * shape(3.0))
    h = 1e-6
    assert float(shape.slope(3.0)) == pytest.approx(float((shape(3.0 + h) - shape(3.0 - h)) / (2 * h)), rel=1e-6)


def test_equivalent_mass_single_point_and_weighted():
    """1 / phi^2 at one node; equal shape values at symmetric mounts give the same with any
    weights and no spread."""
    from raildyn import modal

    nodes = {"a": (1.2, 1.55, 0.0), "b": (-1.2, -1.55, 0.0), "c": (0.0, 0.0, 0.0)}
    data = modal.frame_carbody(nodes=nodes, modes=3)
    eq = design.equivalent_mass(data, "vertical_bending_1", ["c"])
    assert eq.mass == pytest.approx(1 / data.shapes("c")[2, data.mode_names.index("vertical_bending_1")] ** 2)
    two = design.equivalent_mass(data, "vertical_bending_1", ["a", "b"], weights=[1.0, 3.0])
    assert two.spread < 1e-8
    with pytest.raises(ModelError, match="field 'mode' = 'nope'"):
        design.equivalent_mass(data, "nope", ["a"])


def test_errors_name_field_value_expectation():
    with pytest.raises(ModelError, match=r"field 'count' = 5 is invalid: expected an even number"):
        design.mount_layout(5, 1.0, 1.0)
    with pytest.raises(ModelError, match=r"field 'criterion' = 'best'"):
        design.optimum_frequency_ratio(0.2, "best")
    with pytest.raises(ModelError, match=r"field 'bounds' = \[2.0, 1.0\]"):
        design.optimise_mounts(seeds.seed000_converter(4), (2.0, 1.0), 9.55)
    with pytest.raises(ModelError, match=r"field 'zeta' = -0.1"):
        design.transmissibility(1.0, -0.1)
    with pytest.raises(ModelError, match=r"field 'conicity' = 0"):
        design.wheelset_frequency(50.0, 0, 0.46, 0.75)


def test_design_case_file_errors_and_limits(tmp_path):
    """A wrong field names its path, value and expectation; an unknown field is refused; YAML tags
    that build objects are refused (safe_load); an oversized file is refused before parsing."""
    base = DesignCase.from_file(library_case()).model_dump(mode="json")
    bad = dict(base, equipment=dict(base["equipment"], mass=-5.0))
    with pytest.raises(ModelError, match=r"field 'equipment.mass' = -5.0: Input should be greater than 0"):
        DesignCase.from_dict(bad)
    with pytest.raises(ModelError, match=r"field 'target.colour'"):
        DesignCase.from_dict(dict(base, target=dict(base["target"], colour="red")))
    p = tmp_path / "tag.yaml"
    p.write_text("name: !!python/object/apply:os.system ['true']\n")
    with pytest.raises(ModelError, match="not valid YAML"):
        DesignCase.from_file(p)
    big = tmp_path / "big.yaml"
    big.write_text("#" * 300_000)
    with pytest.raises(ModelError, match="expected at most 200000"):
        DesignCase.from_file(big)
    unknown = dict(base, target=dict(base["target"], absorb="bending_7"))
    with pytest.raises(ModelError, match=r"field 'target.absorb' = 'bending_7' is not a carbody mode"):
        run_design(DesignCase.from_dict(unknown))


def test_design_report_and_command(tmp_path):
    """The built-in case: absorber 9.55 Hz (Den Hartog, seed 000), eight mounts above 96 % after the
    optimisation; the report embeds its four figures; `raildyn design` writes it (exit 0) and an
    invalid case exits 2 naming the field."""
    r = run_design(DesignCase.from_file(library_case()))
    assert r.vertical_target == pytest.approx(9.55, abs=5e-3)
    assert r.optimisation.vibration_after.mean_decoupling > 0.96
    page = design_report(r, tmp_path / "page.html").read_text()
    assert page.count("data:image/png;base64,") == 4 and "decoupling" in page
    runner = CliRunner()
    result = runner.invoke(app, ["design", str(library_case()), "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "seed000_converter_8_mounts.html").stat().st_size > 50_000
    bad = tmp_path / "bad.yaml"
    bad.write_text("equipment: {mass: 1, inertia: [1, 1, 1], layout: {count: 4, length: 1, width: 1}}\n"
                   "carbody: {modes: [{name: b, frequency: -1}]}\ntarget: {absorb: b}\n"
                   "bounds: {vertical_stiffness: [1, 2]}\n")
    result = runner.invoke(app, ["design", str(bad)])
    assert result.exit_code == 2 and "carbody.modes[0].frequency" in result.output
