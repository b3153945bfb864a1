"""The hip optimization from Python: the default walk's hip (x_ed, x_sd, H_min, H_max) tuned for
the least peak knee torque while the stability margin stays at least 2 cm, as biped7-cli
optimize does; prints the knee torque and the variables before and after, and writes the
optimized configuration as optimized.yaml (readable by biped7-cli walk --config).

    python examples/optimize_hip.py [OUTPUT_DIR]
"""
import os
import sys

import biped7


def main(output_dir="."):
    model = biped7.load_model()
    # The bundled URDF's ankle range is an assumption the Table 1 walk itself exceeds: leave the
    # angle limits out (velocity and effort limits stay), as the README's optimize examples do.
    best = biped7.optimize(model, objective="knee-peak", min_margin=0.02, joint_limits=False)
    print(f"peak knee torque {best.before.knee_peak:.2f} -> {best.after.knee_peak:.2f} N m, "
          f"stability margin {best.before.min_margin * 1000:.1f} -> {best.after.min_margin * 1000:.1f} mm "
          f"({best.evaluations} walks)")
    for name, (before, after) in best.variables.items():
        print(f"  {name}: {before:.4f} -> {after:.4f} m")
    knee = best.gait["tau_left_knee"]
    print(f"the optimum's walk: {len(knee)} samples, left knee torque from {knee.min():.1f} to {knee.max():.1f} N m")
    path = os.path.join(output_dir, "optimized.yaml")
    with open(path, "w") as f:
        f.write(best.config.to_yaml())
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
