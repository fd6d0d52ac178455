"""Bad input raises ValueError with the message the CLI prints (after "lpvfe <command>: ")."""
import numpy as np
import pytest

import lpvfe
from conftest import numpy_columns


def write_csv(path, columns):
    names = list(columns)
    np.savetxt(path, np.column_stack([columns[n] for n in names]), delimiter=",", header=",".join(names), comments="",
               fmt="%.17g")


def test_a_missing_column(cli, gains, gains_path, log_csv, scratch):
    columns = numpy_columns(log_csv)
    del columns["zs_ddot"]
    bad = scratch / "no-zs-ddot.csv"
    write_csv(bad, columns)
    expected = cli.error_message("estimate", ["--gains", gains_path, "--data", bad, "-o", scratch / "x.csv"], scratch)
    assert "zs_ddot" in expected
    with pytest.raises(ValueError) as file_error:
        lpvfe.estimate_file(gains_path, bad, scratch / "x.csv")
    assert str(file_error.value) == expected
    with pytest.raises(ValueError) as array_error:
        lpvfe.estimate(gains, columns, source=str(bad))
    assert str(array_error.value) == expected
    assert not (scratch / "x.csv").exists()


def test_a_nan_only_array(cli, gains, gains_path, log_csv, scratch):
    columns = numpy_columns(log_csv)
    columns["z_def"] = np.full_like(columns["z_def"], np.nan)
    bad = scratch / "nan-z-def.csv"
    write_csv(bad, columns)
    expected = cli.error_message("estimate", ["--gains", gains_path, "--data", bad, "-o", scratch / "y.csv"], scratch)
    with pytest.raises(ValueError) as error:
        lpvfe.estimate(gains, columns, source=str(bad))
    assert str(error.value) == expected


def test_a_bad_gains_path(cli, log_csv, scratch):
    missing = scratch / "no-such-gains.toml"
    expected = cli.error_message("estimate", ["--gains", missing, "--data", log_csv, "-o", scratch / "z.csv"], scratch)
    with pytest.raises(ValueError) as error:
        lpvfe.estimate(str(missing), numpy_columns(log_csv))
    assert str(error.value) == expected
    with pytest.raises(ValueError) as load_error:
        lpvfe.load_gains(missing)
    assert str(load_error.value) == expected


def test_a_bad_scenario_key(cli, scenario_path, scratch):
    bad = scratch / "bad-key.toml"
    bad.write_text(scenario_path.read_text().replace("amplitude = 0.005", "amplitude = 0.005\nwavelength = 3.0"))
    expected = cli.error_message("simulate", [bad, "-o", scratch / "bad.csv"], scratch)
    assert "wavelength" in expected
    with pytest.raises(ValueError) as error:
        lpvfe.simulate(bad)
    assert str(error.value) == expected


def test_a_bad_alarm_threshold(cli, gains, gains_path, log_csv, scratch):
    expected = cli.error_message(
        "estimate", ["--gains", gains_path, "--data", log_csv, "-o", scratch / "w.csv", "--alarm-threshold", "1.5"], scratch)
    with pytest.raises(ValueError) as error:
        lpvfe.estimate(gains, numpy_columns(log_csv), alarm_threshold=1.5)
    assert str(error.value) == expected
    with pytest.raises(ValueError) as streaming_error:
        lpvfe.Estimator(gains, alarm_threshold=1.5)
    assert str(streaming_error.value) == expected


def test_an_unknown_estimator_is_a_value_error(gains):
    with pytest.raises(ValueError, match="nosuch"):
        lpvfe.Estimator(gains, estimator="nosuch")


def test_a_shift_of_the_time_column(cli, gains, gains_path, log_csv, scratch):
    expected = cli.error_message(
        "estimate", ["--gains", gains_path, "--data", log_csv, "-o", scratch / "s.csv", "--shift", "t=0.001"], scratch)
    assert "time column" in expected
    with pytest.raises(ValueError) as error:
        lpvfe.estimate(gains, numpy_columns(log_csv), source=str(log_csv), shifts=["t=0.001"])
    assert str(error.value) == expected
