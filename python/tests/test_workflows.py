"""analyze and identify give the CLI's --json figures."""
import lpvfe
from conftest import cli_json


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


def test_identify_equals_the_cli(cli, log_csv, scratch):
    expected = cli_json(cli.run(["identify", "--data", log_csv, "-o", scratch / "damper-cli.toml", "--json"], scratch))
    summary = lpvfe.identify(log_csv, scratch / "damper-py.toml")
    assert summary["estimates"] == expected["estimates"]
    assert summary["fit_percent"] == expected["fit_percent"]
    assert (scratch / "damper-py.toml").exists()
