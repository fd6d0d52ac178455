"""analyze, identify, calibrate and a campaign give the CLI's figures and tables."""
import os

import pytest
import pathlib

import lpvfe
from conftest import SCENARIO, cli_json


def without_paths(summary, *keys):
    return {k: v for k, v in summary.items() if k not in keys + ("log",)}


def test_analyze_equals_the_cli(cli, gains_path, scratch):
    expected = cli_json(cli.run(["analyze", gains_path, "--out", scratch / "an-cli", "--points", "51", "--json"],
                                scratch))
    analysis = lpvfe.analyze(gains_path, out=scratch / "an-py", points=51)
    assert without_paths(analysis["summary"], "out") == without_paths(expected, "out")
    assert analysis["guarantee_holds"]
    assert len(analysis["verification"]["rho"]) == expected["verification"]["points"]
    curve = next(c for c in analysis["road_error"] if c["status"] == "ok")
    assert len(curve["sigma"]) == len(analysis["omega_road_error"]) and max(curve["sigma"]) == curve["peak"]
    # The rate-bounded bound: the damper's own rate by default, a user's with rate_bound (as --rate-bound).
    default = analysis["summary"]["rate_bounded_hinf"]
    assert default["worst_frozen"] <= default["bound"] <= 3.0 * default["worst_frozen"]
    faster = lpvfe.analyze(gains_path, out=scratch / "an-py-rate", points=3, rate_bound=10 * default["rate_bound"])
    assert faster["summary"]["rate_bounded_hinf"]["rate_bound"] == 10 * default["rate_bound"]
    assert faster["summary"]["rate_bounded_hinf"]["bound"] >= default["bound"] * (1 - 1e-3)
    with pytest.raises(ValueError, match="--rate-bound"):
        lpvfe.analyze(gains_path, out=scratch / "an-py-bad", points=3, rate_bound=-1.0)


def test_analyze_pareto_equals_the_cli(cli, gains_path, scratch):
    expected = cli_json(cli.run(["analyze", gains_path, "--out", scratch / "pa-cli", "--points", "3", "--pareto", "2",
                                 "--json"], scratch))
    analysis = lpvfe.analyze(gains_path, out=scratch / "pa-py", points=3, pareto=2)
    assert analysis["summary"]["pareto"] == expected["pareto"]
    assert [p["theta"] for p in expected["pareto"]] == [0.25, 0.75]
    assert (scratch / "pa-py" / "pareto.csv").exists()
    with pytest.raises(ValueError, match="--pareto"):
        lpvfe.analyze(gains_path, out=scratch / "pa-py-bad", points=3, pareto=1)


def test_identify_equals_the_cli(cli, log_csv, scratch):
    expected = cli_json(cli.run(["identify", "--data", log_csv, "-o", scratch / "damper-cli.toml", "--json"], scratch))
    summary = lpvfe.identify(log_csv, scratch / "damper-py.toml")
    assert summary["estimates"] == expected["estimates"]
    assert summary["fit_percent"] == expected["fit_percent"]
    assert (scratch / "damper-py.toml").exists()


def test_calibrate_equals_the_cli(cli, gains, scratch):
    # A healthy drive of the session's car (calibration needs a known-healthy damper).
    scenario = scratch / "healthy.toml"
    scenario.write_text(SCENARIO.replace('kind = "step"\nt_start = 4.0\nalpha_end = 0.6', 'kind = "none"'))
    assert 'kind = "none"' in scenario.read_text()
    healthy = scratch / "healthy.csv"
    lpvfe.simulate(scenario, gains=gains, output=healthy)
    expected = cli_json(cli.run(["calibrate", "--vehicle", "soben-car", "--data", healthy, "-o", scratch / "car-cli.toml",
                                 "--json"], scratch))
    summary = lpvfe.calibrate("soben-car", healthy, scratch / "car-py.toml")
    assert summary["estimates"] == expected["estimates"]
    assert summary["fit_percent"] == expected["fit_percent"] and summary["fit_percent"] > 50.0
    # the vehicle files differ only in the line that names where they were written, if any
    cli_lines = (scratch / "car-cli.toml").read_text().splitlines()
    py_lines = (scratch / "car-py.toml").read_text().splitlines()
    assert [l for l in cli_lines if "car-cli" not in l] == [l for l in py_lines if "car-py" not in l]
    # the same drive logged in g is refused; scales= converts it back, as the CLI's --scale does
    header, *rows = healthy.read_text().splitlines()
    column = header.split(",").index("zs_ddot")
    in_g_rows = []
    for row in rows:
        cells = row.split(",")
        cells[column] = repr(float(cells[column]) / 9.80665)
        in_g_rows.append(",".join(cells))
    in_g = scratch / "healthy-in-g.csv"
    in_g.write_text("\n".join([header] + in_g_rows) + "\n")
    with pytest.raises(Exception, match="9.80665"):
        lpvfe.calibrate("soben-car", in_g, scratch / "car-g.toml")
    scaled = lpvfe.calibrate("soben-car", in_g, scratch / "car-g.toml", scales=["zs_ddot=9.80665"])
    for name, value in expected["estimates"].items():
        if isinstance(value, float):
            assert abs(scaled["estimates"][name] - value) <= 1e-6 * abs(value) + 1e-12, name


def test_a_campaign_writes_the_cli_tables(cli, scratch):
    campaign = pathlib.Path(os.environ.get("LPVFE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])) / "campaigns" / "quick.toml"
    subprocess_result = cli.run(["campaign", campaign, "--out", scratch / "camp-cli", "--jobs", "1", "--only", "0",
                                 "--no-page", "--quiet"], scratch)
    assert subprocess_result.returncode == 0, subprocess_result.stderr
    summary = lpvfe.run_campaign(campaign, scratch / "camp-py", jobs=1, only=[0])
    assert summary["completed"] == 1 and summary["failed"] == 0
    for table in ("cases.csv", "roc.csv"):
        assert (scratch / "camp-py" / table).read_bytes() == (scratch / "camp-cli" / table).read_bytes(), table
