"""The chapter's question as a sweep: how the knee torque depends on the hip height, on level
ground, up a +10 degree slope and down a -8 degree one (Figs. 1.8-1.13: "it is essential to keep
the hip at a high position"). Each point is a walk of four steps with the hip between H_min and
H_min + 0.02 m; the sweep runs on a local Dask cluster (pip install .[sweep]) and draws the peak
and RMS knee torque against H_min, one line per surface, as knee_torque_vs_hip_height.png.

    python examples/sweep_hip_height.py [OUTPUT_DIR] [WORKERS]
"""
import os
import sys

import numpy as np

import biped7

SURFACES = {
    "level": [{"type": "level", "steps": 4}],
    "up +10 deg": [{"type": "slope", "angle_deg": 10, "steps": 4}],
    "down -8 deg": [{"type": "slope", "angle_deg": -8, "steps": 4}],
}
HEIGHTS = [(round(h, 3), round(h + 0.02, 3)) for h in np.arange(0.48, 0.605, 0.01)]


def main(output_dir=".", workers="2"):
    table = biped7.sweep({"terrain": SURFACES, ("hip_height_min", "hip_height_max"): HEIGHTS},
                         workers=int(workers))
    feasible = table[table["feasible"]]
    for surface in SURFACES:
        rows = feasible[feasible["terrain"] == surface]
        low, high = rows.iloc[0], rows.iloc[-1]
        print(f"{surface}: {len(rows)} of {len(HEIGHTS)} hip heights walk; peak knee torque "
              f"{low['peak_knee_torque']:.1f} N m at H_min {low['hip_height_min']:.2f} m, "
              f"{high['peak_knee_torque']:.1f} N m at {high['hip_height_min']:.2f} m; knee RMS "
              f"{low['knee_rms']:.1f} -> {high['knee_rms']:.1f} N m")
    for _, row in table[~table["feasible"]].iterrows():
        print(f"{row['terrain']}, H_min {row['hip_height_min']:.2f} m: {row['error']}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure")
        return 0
    fig, (peak, rms) = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    for surface in SURFACES:
        rows = feasible[feasible["terrain"] == surface]
        peak.plot(rows["hip_height_min"], rows["peak_knee_torque"], "o-", label=surface)
        rms.plot(rows["hip_height_min"], rows["knee_rms"], "o-", label=surface)
    peak.set_ylabel("peak |knee torque| [N m]")
    rms.set_ylabel("RMS knee torque (both knees) [N m]")
    for ax in (peak, rms):
        ax.set_xlabel("hip height H_min [m] (H_max = H_min + 0.02 m)")
        ax.grid(True, alpha=0.3)
    peak.legend()
    fig.tight_layout()
    path = os.path.join(output_dir, "knee_torque_vs_hip_height.png")
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":  # Dask's worker processes import this file: run only as a script
    sys.exit(main(*sys.argv[1:]))
