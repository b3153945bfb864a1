"""Every script in examples/ runs to its end, status 0, saying what it computed (the sweep's
only where dask.distributed is installed: pip install .[sweep])."""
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


def test_optimize_hip(tmp_path):
    import biped7
    r = run("optimize_hip.py", str(tmp_path), cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "peak knee torque" in r.stdout and "x_ed:" in r.stdout
    optimized = biped7.load_config(tmp_path / "optimized.yaml")  # the YAML reads back, validated
    assert optimized != biped7.load_config()


def test_sweep_hip_height(tmp_path):
    pytest.importorskip("dask.distributed", reason="dask.distributed not installed (pip install .[sweep])")
    r = run("sweep_hip_height.py", str(tmp_path), "2", cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr
    for surface in ("level", "up +10 deg", "down -8 deg"):
        assert f"{surface}: " in r.stdout and "hip heights walk" in r.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "matplotlib is not installed" in r.stdout
    else:
        assert (tmp_path / "knee_torque_vs_hip_height.png").stat().st_size > 10_000


def test_the_readmes_python_example_runs(tmp_path):
    pytest.importorskip("dask.distributed", reason="dask.distributed not installed (pip install .[sweep])")
    with open(os.path.join(EXAMPLES, "..", "README.md")) as f:
        readme = f.read()
    snippet = readme.split("```python\n", 1)[1].split("```", 1)[0]
    script = tmp_path / "readme_example.py"
    # Its q is any state; Dask's worker processes import the script, hence the guard.
    script.write_text("import numpy as np\nq = np.array([0, 0.8, 0, 0, 0.3, 0, 0, 0.3, 0.0])\n"
                      "if __name__ == '__main__':\n" + "".join(f"    {line}\n" for line in snippet.splitlines()) +
                      "    print(best.after.knee_peak, run.steps[2].rms_error, list(table['feasible']))\n")
    r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.strip().endswith("[True, True]")
