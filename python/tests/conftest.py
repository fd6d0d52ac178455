"""Shared fixtures of the Python suite (docs/python.md, "Tests"): one design per session, a short
simulated log, and the CLI (LPVFE_CLI, set by ctest) to compare with."""
import json
import os
import subprocess

import numpy as np
import pytest

import lpvfe

# A short sine-road drive with a step fault (alpha 1 -> 0.6 at 4 s): enough excitation for the observer
# to converge and to recover the fault, and short enough for the sanitizer build.
SCENARIO = """duration = 10.0
dt = 0.001
vehicle = "soben-car"
[plant]
model = "quarter-car-nonlinear"
[road]
kind = "sine"
amplitude = 0.005
frequency = 6.0
[pwm]
constant = 0.25
[fault]
kind = "step"
t_start = 4.0
alpha_end = 0.6
[sensors]
z_def_noise = 1e-4
zs_ddot_noise = 0.05
seed = 3
[estimators]
run = ["lpv"]
[metrics]
window = [1.0, 10.0]
"""
FAULT_START = 4.0
ALPHA_END = 0.6


class Cli:
    """The built `lpvfe` executable, run in a directory."""

    def __init__(self, path):
        self.path = path

    def run(self, args, cwd):
        return subprocess.run([self.path] + [str(a) for a in args], cwd=cwd, capture_output=True, text=True)

    def error_message(self, command, args, cwd):
        """The message `lpvfe COMMAND` prints for bad input (exit 2), without its 'lpvfe COMMAND: ' prefix."""
        result = self.run([command] + args, cwd)
        assert result.returncode == 2, result.stderr
        prefix = "lpvfe %s: " % command
        lines = [line for line in result.stderr.splitlines() if line.startswith(prefix)]
        assert lines, result.stderr
        return result.stderr[result.stderr.index(lines[-1]) + len(prefix):].rstrip("\n")


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("LPVFE_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("LPVFE_CLI does not name the built lpvfe executable (ctest sets it)")
    return Cli(path)


@pytest.fixture(scope="session")
def scratch(tmp_path_factory):
    return tmp_path_factory.mktemp("lpvfe")


@pytest.fixture(scope="session")
def designed(scratch):
    """The one design of the session, through the Python API, written as gains.toml: the built-in defaults
    but verified on 101 frozen rho values instead of 1001 (the sanitizer build is slow)."""
    config = scratch / "design.toml"
    config.write_text("[verification]\npoints = 101\n")
    return lpvfe.design(config=config, output=scratch / "gains.toml")


@pytest.fixture(scope="session")
def gains_path(designed, scratch):
    return scratch / "gains.toml"


@pytest.fixture(scope="session")
def gains(gains_path):
    return lpvfe.load_gains(gains_path)


@pytest.fixture(scope="session")
def scenario_path(scratch):
    path = scratch / "short.toml"
    path.write_text(SCENARIO)
    return path


@pytest.fixture(scope="session")
def simulated(scenario_path, gains, scratch):
    """The short scenario simulated with the session's gains, also written as log.csv."""
    return lpvfe.simulate(scenario_path, gains=gains, output=scratch / "log.csv")


@pytest.fixture(scope="session")
def log_csv(simulated, scratch):
    return scratch / "log.csv"


def numpy_columns(path):
    """A CSV log parsed by numpy alone (not by lpvfe's reader): name -> float64 array."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: table[:, i].copy() for i, name in enumerate(names)}


def same_bits(a, b):
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def cli_json(result):
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


