"""The example script designs (here: is given the session's gains), simulates, estimates and plots."""
import os
import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parent.parent / "examples" / "design_simulate_estimate.py"


def test_the_example_writes_its_figure(gains_path, scenario_path, tmp_path):
    figure = tmp_path / "alpha.png"
    result = subprocess.run([sys.executable, str(EXAMPLE), "-o", str(figure), "--gains", str(gains_path),
                             "--scenario", str(scenario_path)], cwd=tmp_path, env=dict(os.environ),
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "wrote" in result.stdout
