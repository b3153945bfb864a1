"""The Python module's tests: run by ctest (python_module) against the module of a CMake build
with BIPED7_BUILD_PYTHON=ON, or by `pytest tests/python` after `pip install .`. The checks against
biped7-cli need it: its path in BIPED7_CLI (ctest sets it), biped7-cli on PATH, or the README's
quick-start build, build/release/biped7-cli; without it they are skipped, saying so."""
import os
import shutil
import subprocess

import pytest


@pytest.fixture(scope="session")
def cli():
    quick_start = os.path.join(os.path.dirname(__file__), "..", "..", "build", "release", "biped7-cli")
    path = os.environ.get("BIPED7_CLI") or shutil.which("biped7-cli") or \
        (os.path.abspath(quick_start) if os.access(quick_start, os.X_OK) else None)
    if not path:
        pytest.skip("biped7-cli not found (set BIPED7_CLI, or build it: README quick start): the comparisons "
                    "with the CLI need it")
    return path


@pytest.fixture()
def run_cli(cli, tmp_path):
    """Runs biped7-cli in a scratch directory; returns (status, stdout, stderr)."""
    def run(*args):
        r = subprocess.run([cli, *args], cwd=tmp_path, capture_output=True, text=True)
        return r.returncode, r.stdout, r.stderr
    return run
