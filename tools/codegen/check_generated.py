#!/usr/bin/env python3
"""Regeneration check of include/biped7/dynamics/generated/ (run by ctest as dynamics_codegen_regeneration).

Runs derive_dynamics.py twice into two temporary directories and fails if the two runs differ
(the generator must be deterministic) or if either differs from the committed headers (they
must never be edited by hand, and must be regenerated when the derivation changes).
Exit status: 0 pass, 1 difference, 77 skipped (SymPy is not installed; ctest SKIP_RETURN_CODE).
"""

import filecmp
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
COMMITTED = os.path.normpath(os.path.join(HERE, "..", "..", "include", "biped7", "dynamics", "generated"))


def main():
    try:
        import sympy  # noqa: F401
    except ImportError:
        print("SymPy is not installed (pip install sympy==1.14.0): regeneration check skipped")
        return 77
    failures = []
    with tempfile.TemporaryDirectory() as a, tempfile.TemporaryDirectory() as b:
        for out in (a, b):
            subprocess.run([sys.executable, os.path.join(HERE, "derive_dynamics.py"),
                            "--output-dir", out], check=True, stdout=subprocess.DEVNULL)
        names = sorted(set(os.listdir(a)) | set(os.listdir(COMMITTED)))
        for name in names:
            pa, pb, pc = (os.path.join(d, name) for d in (a, b, COMMITTED))
            if not os.path.exists(pa):
                failures.append(f"{name}: committed but no longer generated")
            elif not os.path.exists(pc):
                failures.append(f"{name}: generated but not committed")
            elif not filecmp.cmp(pa, pb, shallow=False):
                failures.append(f"{name}: two runs of the generator differ")
            elif not filecmp.cmp(pa, pc, shallow=False):
                failures.append(f"{name}: differs from the committed file; rerun "
                                "python3 tools/codegen/derive_dynamics.py")
    for f in failures:
        print(f"check_generated: {f}")
    if not failures:
        print(f"check_generated: {len(names)} generated headers reproduced byte for byte, twice")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
