"""The default walk (the chapter's Table 1 gait, balanced hips) from Python: its summary, and the
knee torques against time as knee_torque.png (with matplotlib; without it, the summary alone).

    python examples/walk_and_plot.py [OUTPUT_DIR]
"""
import os
import sys

import biped7


def main(output_dir="."):
    model = biped7.load_model()
    gait = biped7.walk(model)
    s = gait.summary
    print(f"{model.name}: {s.steps} steps, {s.duration:.2f} s, {s.samples} samples; "
          f"stability margin {s.min_margin * 1000:.1f} mm; peak knee torque {s.peak_knee_torque:.1f} N m")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure")
        return 0
    fig, ax = plt.subplots(figsize=(8, 4))
    for side in ("left", "right"):
        ax.plot(gait["t"], gait[f"tau_{side}_knee"], label=f"{side} knee")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("torque [N m]")
    ax.legend()
    path = os.path.join(output_dir, "knee_torque.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
