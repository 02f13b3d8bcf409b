"""Examples run as tests (small versions), so they never rot."""

import importlib.util
from pathlib import Path

import pytest

from raildyn import samples

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_absorber_study(tmp_path):
    study = _load("absorber_study")
    out = study.main(tmp_path / "study.png", duration=2.0)
    assert (tmp_path / "study.png").stat().st_size > 20000
    # time-domain steady state against seed 002 eq. (5) at lambda = 1, xi = 0.2 (2e-3 relative)
    assert out["time_domain_at_lambda_1"] == pytest.approx(
        float(samples.absorber_response(samples.AbsorberParameters(xi=0.2), 1.0)), rel=2e-3)
