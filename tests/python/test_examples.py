"""Every script in examples/ runs to its end, status 0, saying what it computed."""
import os
import subprocess
import sys

import pytest

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def run(script, *args, cwd):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def test_walk_and_plot(tmp_path):
    r = run("walk_and_plot.py", str(tmp_path), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "stability margin" in r.stdout and "peak knee torque" in r.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in r.stdout
    else:
        assert (tmp_path / "knee_torque.png").stat().st_size > 10_000


def test_dynamics_loop(tmp_path):
    r = run("dynamics_loop.py", cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "H(q) of 100000 states" in r.stdout and "forward after inverse" in r.stdout
