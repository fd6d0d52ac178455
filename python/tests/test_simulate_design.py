"""simulate, the Gains object (design, arrays, TOML round trip), codegen and the docstrings."""
import pydoc

import numpy as np

import lpvfe
from conftest import ALPHA_END, FAULT_START, same_bits


def test_simulate_returns_the_columns_and_recovers_the_fault(simulated):
    for column in ("t", "z_def", "zs_ddot", "d_c", "alpha", "alpha_hat_lpv", "alarm_lpv"):
        assert column in simulated, column
        assert simulated[column].dtype == np.float64 and simulated[column].shape == simulated["t"].shape
    t, alpha, alpha_hat = simulated["t"], simulated["alpha"], simulated["alpha_hat_lpv"]
    assert np.allclose(np.diff(t), 0.001)
    # The plant's truth is the scenario's step, and the estimate follows it to within 0.05 at the end.
    assert np.all(alpha[t < FAULT_START - 0.01] == 1.0) and np.all(alpha[t > FAULT_START + 0.01] == ALPHA_END)
    assert abs(alpha_hat[t > t[-1] - 1.0].mean() - ALPHA_END) < 0.05
    # The summary's rmse is the rmse of these columns over the metrics window (computed here independently; the
    # metrics may align the estimate for its few samples of delay, hence 10 %).
    window = (t >= 1.0) & (t <= 10.0)
    rmse = np.sqrt(np.mean((alpha_hat[window] - alpha[window]) ** 2))
    assert abs(simulated.summary["estimators"]["lpv"]["rmse"] - rmse) < 0.1 * rmse
    assert simulated.summary["samples"] == len(t)


def test_the_gains_arrays_are_consistent_and_survive_a_toml_round_trip(gains, scratch):
    n = gains.states
    grid = gains.rho_grid
    assert gains.phi.shape == (len(grid), n, n)
    assert gains.gamma.shape == (len(grid), n, 3) and gains.gamma_ramp.shape == (len(grid), n, 3)
    assert gains.vertex_gain.shape == (len(gains.vertex_rho), n, 2)
    # Ascending over [-rho_max, rho_max]; a band edge appears twice (the two segments meeting there).
    assert np.all(np.diff(grid) >= 0) and grid[0] <= -gains.rho_max and grid[-1] >= gains.rho_max
    # A stable discrete observer outside the frozen band (spectral radius < 1); inside it alpha is held
    # (an eigenvalue at 1), the other modes still decay.
    radius = np.array([np.abs(np.linalg.eigvals(phi)).max() for phi in gains.phi])
    outside = np.abs(grid) > gains.rho_eps * (1 + 1e-9)
    assert outside.any() and np.all(radius[outside] < 1.0) and np.all(radius <= 1.0 + 1e-12)
    copy_path = scratch / "copy.toml"
    gains.to_toml(copy_path)
    copy = lpvfe.load_gains(copy_path)
    for name in ("phi", "gamma", "gamma_ramp", "vertex_gain", "rho_grid", "A0", "A1", "C0", "C1"):
        assert same_bits(getattr(copy, name), getattr(gains, name)), name
    assert copy.digest == gains.digest


def test_a_design_carries_its_verification_table(designed, gains):
    table = designed.verification["table"]
    # 101 points asked; the grid always holds 0, +-rho_eps and +-rho_max too (lpv/verification.h).
    assert len(table["rho"]) == designed.verification["points"] >= 101
    assert np.all(np.diff(table["rho"]) > 0)
    # The guarantee holds: every in-scope point passes, and the file's count says the same.
    assert table["ok"][table["in_scope"]].all()
    assert designed.verification["failures_in_scope"] == 0 == gains.verification["failures_in_scope"]
    assert designed.design_summary is not None and gains.design_summary is None
    # The design's Gains is what its file reads back as.
    for name in ("phi", "gamma", "rho_grid", "vertex_gain"):
        assert same_bits(getattr(designed, name), getattr(gains, name)), name


def test_codegen_writes_the_five_files(gains, scratch):
    out = scratch / "generated"
    summary = lpvfe.codegen(gains, out, float=True)
    assert summary["precision"] == "float"
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(["lpvfe_observer.h", "lpvfe_observer.c", "lpvfe_config.h", "lpvfe_kernel.h", "lpvfe_kernel.c"])


def test_help_names_the_parameters():
    text = pydoc.render_doc(lpvfe.estimate)
    for word in ("gains", "z_def", "zs_ddot", "d_c", "z_def_dot", "alarm_threshold",
                 "estimators", "m/s^2"):
        assert word in text, word
    step = pydoc.render_doc(lpvfe.Estimator)
    assert "step" in step and "z_def" in step and "reset" in step
