"""The command line: verify --json keys, demo output files, info."""

import json

from typer.testing import CliRunner

from raildyn.cli import app

runner = CliRunner()


def test_verify_json_rows_have_the_manual_keys():
    result = runner.invoke(app, ["verify", "--json", "--area", "engine"])
    assert result.exit_code == 0, result.output
    start = result.output.index("[")
    rows = json.loads(result.output[start:])
    assert len(rows) > 20
    for row in rows:
        assert {"id", "area", "quantity", "reference", "value", "tolerance", "source", "passed"} <= set(row)
        assert row["passed"] is True


def test_demo_writes_results_and_figure(tmp_path):
    result = runner.invoke(app, ["demo", "-o", str(tmp_path), "--duration", "0.5"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "demo.nc").stat().st_size > 1000
    png = (tmp_path / "demo.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20000


def test_info_names_versions():
    result = runner.invoke(app, ["info"])
    assert result.exit_code == 0
    assert "SUNDIALS 6" in result.output and "Eigen 3.4" in result.output
