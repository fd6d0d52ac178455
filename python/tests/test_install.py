"""The installed package imports from anywhere (cmake --install --component python)."""
import os
import subprocess
import sys

import pytest


def test_the_installed_package_imports(tmp_path):
    build = os.environ.get("LPVFE_BUILD_DIR")
    if not build:
        pytest.skip("LPVFE_BUILD_DIR is not set (ctest sets it)")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--component", "python", "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / "python3" / "dist-packages"
    env = dict(os.environ, PYTHONPATH=str(site))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    result = subprocess.run([sys.executable, "-c", "import lpvfe; print(lpvfe.__file__); print(lpvfe.__version__)"],
                            cwd=elsewhere, env=env, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines()[0].startswith(str(site))
    # Only the build tree knows the source tree: the installed package has no _build_tree.
    assert not (site / "lpvfe" / "_build_tree.py").exists()
