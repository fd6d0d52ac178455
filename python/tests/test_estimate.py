"""estimate on arrays and on a file against `lpvfe estimate`, and the streaming Estimator against both."""
import json

import numpy as np

import lpvfe
from conftest import cli_json, numpy_columns, same_bits


def test_round_trip_design_gains_estimate_equals_the_cli_bit_for_bit(cli, gains, gains_path, log_csv, scratch):
    # The CLI on the log file, with the gains file the Python design wrote.
    cli_out = scratch / "cli-estimate.csv"
    summary = cli_json(cli.run(["estimate", "--gains", gains_path, "--data", log_csv, "-o", cli_out, "--json"], scratch))
    expected = numpy_columns(cli_out)
    # Python on the log's arrays as numpy parsed them (not lpvfe's reader), with the Gains object.
    run = lpvfe.estimate(gains, numpy_columns(log_csv))
    assert same_bits(run["alpha_hat_lpv"], expected["alpha_hat_lpv"])
    for column in ("alarm_lpv", "rho_lpv", "updating_lpv", "verdict_lpv"):
        assert same_bits(run[column], expected[column]), column
    # The same figures as the CLI's --json (the metrics: the log has the true alpha).
    assert run.summary["estimators"] == summary["estimators"]
    assert run.summary["samples"] == summary["samples"]


def test_keyword_columns_equal_a_mapping(gains, log_csv):
    columns = numpy_columns(log_csv)
    by_keywords = lpvfe.estimate(gains, t=columns["t"], z_def=columns["z_def"], zs_ddot=columns["zs_ddot"],
                                 d_c=columns["d_c"], alpha=columns["alpha"])
    by_mapping = lpvfe.estimate(gains, {k: columns[k] for k in ("t", "z_def", "zs_ddot", "d_c", "alpha")})
    assert same_bits(by_keywords["alpha_hat_lpv"], by_mapping["alpha_hat_lpv"])


def test_a_shifted_column_equals_the_clis_shift(cli, gains, gains_path, log_csv, scratch):
    cli_out = scratch / "cli-shifted.csv"
    cli_json(cli.run(["estimate", "--gains", gains_path, "--data", log_csv, "-o", cli_out, "--shift", "zs_ddot=-0.0025",
                      "--json"], scratch))
    run = lpvfe.estimate(gains, numpy_columns(log_csv), shifts=["zs_ddot=-0.0025"])
    assert same_bits(run["alpha_hat_lpv"], numpy_columns(cli_out)["alpha_hat_lpv"])
    assert not same_bits(run["alpha_hat_lpv"], lpvfe.estimate(gains, numpy_columns(log_csv))["alpha_hat_lpv"])


def test_dropped_samples_are_filled_as_the_clis_fill_gaps(cli, gains, gains_path, log_csv, scratch):
    columns = numpy_columns(log_csv)
    dropped = {name: np.delete(values, [700, 701]) for name, values in columns.items()}
    try:
        lpvfe.estimate(gains, dropped)
        raise AssertionError("a gap of two samples was accepted")
    except ValueError as error:
        assert "--fill-gaps" in str(error)
    dropped_csv = scratch / "dropped.csv"
    with open(dropped_csv, "w") as f:
        f.write(",".join(dropped) + "\n")
        for row in zip(*dropped.values()):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    cli_out = scratch / "cli-filled.csv"
    summary = cli_json(cli.run(["estimate", "--gains", gains_path, "--data", dropped_csv, "-o", cli_out, "--fill-gaps", "2",
                                "--json"], scratch))
    run = lpvfe.estimate(gains, dropped, fill_gaps=2)
    assert run.summary["filled_gaps"] == summary["filled_gaps"]
    assert run.summary["filled_gaps"]["samples"] == 2
    assert len(run["t"]) == len(columns["t"])
    assert same_bits(run["alpha_hat_lpv"], numpy_columns(cli_out)["alpha_hat_lpv"])


def test_estimate_file_writes_what_the_cli_writes(cli, gains_path, log_csv, scratch):
    cli_out = scratch / "cli-file.csv"
    cli_json(cli.run(["estimate", "--gains", gains_path, "--data", log_csv, "-o", cli_out, "--json"], scratch))
    py_out = scratch / "py-file.csv"
    run = lpvfe.estimate_file(str(gains_path), log_csv, py_out)
    assert py_out.read_bytes() == cli_out.read_bytes()
    assert run.summary["output"] == str(py_out)
    assert "alpha_hat_lpv" in run


def test_estimator_step_equals_the_array_estimate(gains, log_csv):
    columns = numpy_columns(log_csv)
    run = lpvfe.estimate(gains, columns)
    estimator = lpvfe.Estimator(gains)
    z, a, d = columns["z_def"], columns["zs_ddot"], columns["d_c"]
    stepped = np.array([estimator.step(z[k], a[k], d[k]) for k in range(len(z))])
    assert same_bits(stepped, run["alpha_hat_lpv"])
    assert estimator.alarm == bool(run["alarm_lpv"][-1])
    assert estimator.verdict == ["not_excited", "healthy", "degraded", "model_mismatch"][int(run["verdict_lpv"][-1])]
    # step_many after reset(): the same run again, every output column.
    estimator.reset()
    assert estimator.alpha_hat == 1.0 and not estimator.alarm
    many = estimator.step_many(z, a, d)
    for name in ("alpha_hat", "alarm", "rho", "updating", "verdict"):
        assert same_bits(many[name], run[name + "_lpv"]), name


def test_the_fault_is_detected_by_the_streaming_estimator(gains, simulated):
    estimator = lpvfe.Estimator(gains)
    many = estimator.step_many(simulated["z_def"], simulated["zs_ddot"], simulated["d_c"])
    t = simulated["t"]
    assert not many["alarm"][t < 3.9].any()  # healthy: no alarm before the fault
    assert many["alarm"][-1] == 1.0
    assert estimator.verdict == "degraded"


def test_warnings_and_held_samples_are_reported_like_the_cli(cli, gains, gains_path, log_csv, scratch):
    columns = numpy_columns(log_csv)
    columns["z_def"][500] = np.nan
    damaged = scratch / "damaged.csv"
    names = list(columns)
    np.savetxt(damaged, np.column_stack([columns[n] for n in names]), delimiter=",", header=",".join(names),
               comments="", fmt="%.17g")
    summary = cli_json(cli.run(["estimate", "--gains", gains_path, "--data", damaged, "-o", scratch / "d.csv", "--json"],
                               scratch))
    run = lpvfe.estimate(gains, numpy_columns(damaged), source=str(damaged))
    assert run.summary["held_samples"] == summary["held_samples"]
    assert run.summary["held_samples"]["z_def"]["non_finite"] == 1
    assert run.summary["warnings"] == summary["warnings"]
    assert json.dumps(run.summary["estimators"]) == json.dumps(summary["estimators"])
