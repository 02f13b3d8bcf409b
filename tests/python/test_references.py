"""raildyn.references: the closed forms agree with each other where their sources meet (limits,
special cases, a second derivation), and refuse what they do not cover. The comparisons of raildyn
against them are the verification manual's."""

import dataclasses

import numpy as np
import pytest

from raildyn import ModelError, references, track

UIC60 = track.rail_section("UIC60")


def test_the_receptance_at_zero_frequency_is_hetenyis_static_deflection():
    k = 60e6 / 0.6
    w, _ = references.beam_on_elastic_foundation(UIC60, k, 1.0, [0.0])
    static = references.foundation_receptance(UIC60.bending_stiffness, k, UIC60.mass_per_length, 0.0)
    assert static == pytest.approx(w[0], rel=1e-12)
    # the Timoshenko integral tends to Hetenyi's closed form as the shear stiffness grows
    rigid = dataclasses.replace(UIC60, shear_coefficient=1e9)
    assert references.timoshenko_foundation_deflection(rigid, k, 1.0) == pytest.approx(w[0], rel=1e-6)
    with pytest.raises(ModelError, match="cut-on"):
        references.foundation_receptance(UIC60.bending_stiffness, k, UIC60.mass_per_length,
                                         1.01 * references.winkler_cut_on_frequency(k, UIC60.mass_per_length))


def test_chains_two_ways_and_the_absorber():
    """The fixed-free chain's closed form against the eigenvalues of its matrices; the 2-DOF
    absorber's fixed points lie on every damping's curve."""
    masses, springs = [3.0] * 5, [2e4] * 5  # mass i joined to i + 1, the last to the ground
    assert references.chain_frequencies(masses, springs) == pytest.approx(
        references.fixed_free_chain_frequencies(5, 3.0, 2e4), rel=1e-12)
    mu, gamma = 0.196, 0.9144
    for lam in references.absorber_fixed_points(mu, gamma):
        heights = [float(references.absorber_response(lam, mu, gamma, xi)) for xi in (0.01, 0.2, 5.0)]
        assert heights == pytest.approx([references.fixed_point_height(mu, lam)] * 3, rel=1e-9)


def test_single_degree_of_freedom():
    ratio, lag = references.sdof_base_excitation([0.0, np.sqrt(2.0)], 0.3)
    assert ratio == pytest.approx([1.0, 1.0], rel=1e-12) and lag[0] == 0.0 and 0 < lag[1] < np.pi
    x = references.sdof_free_response([0.0, 1e-9], 2e-3, 30.0, 0.05)
    assert x[0] == 2e-3 and x[1] == pytest.approx(2e-3, rel=1e-12)  # released at rest


def test_beams_rods_and_plates():
    assert [round(references.free_free_beta_l(n), 4) for n in (1, 2, 3)] == [4.7300, 7.8532, 10.9956]
    with pytest.raises(ModelError, match="field 'n'"):
        references.free_free_beta_l(0)
    # a plate strip much longer than wide: its (1, 1) mode tends to the width's pinned beam, (pi / W)^2
    f = references.navier_plate_frequency(1e3, 1.0, 2.0, 3.0, 1, 1)
    assert f == pytest.approx(np.pi / 2 * np.sqrt(2.0 / 3.0), rel=1e-5)
    assert references.rod_frequency(2.0, 4.0, 1.0, 3) == pytest.approx(3 / 4 * 2.0)
    # rigid in shear, the Timoshenko pinned-pinned frequency is the Rayleigh beam's,
    # k^2 sqrt(EI / (rho A + rho I k^2)) / 2 pi at k = pi / a
    rigid = dataclasses.replace(UIC60, shear_coefficient=1e9)
    k = np.pi / 2.0
    rayleigh = k**2 * np.sqrt(rigid.bending_stiffness / (rigid.mass_per_length + rigid.density * rigid.second_moment_y
                                                         * k**2)) / (2 * np.pi)
    assert references.pinned_pinned_frequency(rigid, 2.0) == pytest.approx(rayleigh, rel=1e-5)  # np.roots, ill-scaled


def test_klingel_forms_reduce_to_each_other():
    lam, r, e = 0.05, 0.46, 0.75
    assert references.klingel_bogie_wavelength(lam, r, e, 0.0) == pytest.approx(
        references.klingel_wheelset_wavelength(lam, r, e), rel=1e-14)
    assert references.klingel_bogie_wavelength(lam, r, e, 0.0, roll_rate=True) == pytest.approx(
        references.klingel_wheelset_wavelength(lam, r, e, roll_rate=True), rel=1e-14)
    assert references.klingel_wheelset_wavelength(lam, r, e) == pytest.approx(2 * np.pi * np.sqrt(r * e / lam))


def test_four_corner_reactions_balance_the_weight_and_its_moments():
    corners = [(2.5, 1.4), (2.5, -1.4), (-2.5, 1.4), (-2.5, -1.4)]
    f = references.four_corner_reactions(8e4, (0.6, 0.3), 2.5, 1.4, corners)
    xy = np.array(corners)
    assert f.sum() == pytest.approx(8e4) and f @ xy[:, 0] == pytest.approx(8e4 * 0.6)
    assert f @ xy[:, 1] == pytest.approx(8e4 * 0.3)
