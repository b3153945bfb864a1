#!/usr/bin/env python3
"""plot's gait CSV reader (tools/plot/plot_gait.py, read_gait) under seeded mutations of a real
walk's CSV, as fuzz_gait_csv does for animate's C++ reader: bytes flipped, cut, repeated, and
cells replaced by the texts that break readers (nan, inf, 1e400, empty, quotes, NUL, a line end
in a cell). Every input must end either in columns of finite numbers (NaN only in an empty cop_
cell, strictly increasing t, known phase and support) or in InvalidInput with a one-line
message; any other exception, or a non-finite number let through, fails the test with the input.

    test_plot_reader.py --cli BIPED7_CLI --source SOURCE_DIR [--inputs N]

Exit 77 (ctest: skipped) when no Python 3 here has NumPy.
"""
import argparse
import os
import random
import subprocess
import sys
import tempfile

SKIP = 77
TOKENS = ["nan", "NaN", "inf", "-inf", "1e400", "-0", "", ",", '"', '""', "\x00", "\r", "\n",
          "0x10", "1_0", " 1", "single", "double", "left", "right", "t", "9" * 400]


def reexec_with_numpy():
    try:
        import numpy  # noqa: F401
        return
    except ImportError:
        pass
    python = "/usr/bin/python3"
    if os.path.exists(python) and os.path.realpath(python) != os.path.realpath(sys.executable):
        if subprocess.run([python, "-c", "import numpy"], capture_output=True).returncode == 0:
            os.execv(python, [python] + sys.argv)
    print("skipped: no Python 3 with NumPy (apt-get install python3-numpy)")
    sys.exit(SKIP)


def mutate(rng, text):
    kind = rng.randrange(5)
    if kind == 0:  # flip bytes
        b = bytearray(text.encode())
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b)
    if kind == 1:  # cut
        return text.encode()[: rng.randrange(len(text))]
    if kind == 2:  # repeat a stretch
        i, j = sorted(rng.sample(range(len(text)), 2))
        return (text[:j] + text[i:j] + text[j:]).encode()
    lines = text.split("\n")
    k = rng.randrange(len(lines) - 1)
    cells = lines[k].split(",")
    c = rng.randrange(len(cells))
    if kind == 3:  # a cell replaced by a hostile text
        cells[c] = rng.choice(TOKENS)
    else:  # a cell dropped or doubled
        cells[c:c + 1] = [] if rng.random() < 0.5 else [cells[c], cells[c]]
    lines[k] = ",".join(cells)
    return "\n".join(lines).encode()


def main():
    reexec_with_numpy()
    import numpy as np
    args = argparse.ArgumentParser()
    args.add_argument("--cli", required=True)
    args.add_argument("--source", required=True)
    args.add_argument("--inputs", type=int, default=3000)
    o = args.parse_args()
    sys.path.insert(0, os.path.join(o.source, "tools", "plot"))
    import plot_gait

    with tempfile.TemporaryDirectory(prefix="biped7_plot_reader_") as work:
        walk = os.path.join(work, "walk.csv")
        config = os.path.join(work, "short.yaml")
        with open(config, "w") as f:
            f.write("terrain: [{type: level, steps: 2}]\nsample_period: 0.1\n")
        subprocess.run([o.cli, "walk", "-q", "--config", config, "-o", walk], check=True)
        text = open(walk).read()
        assert isinstance(plot_gait.read_gait(walk, np), dict)
        rng = random.Random(20261217)
        path = os.path.join(work, "mutated.csv")
        accepted = refused = 0
        for n in range(o.inputs):
            data = mutate(rng, text)
            with open(path, "wb") as f:
                f.write(data)
            try:
                columns = plot_gait.read_gait(path, np)
            except plot_gait.InvalidInput as e:
                message = str(e)
                if "\n" in message or not message.startswith("GAIT.csv = "):
                    print(f"input {n}: a message that is not one line about GAIT.csv: {message!r}\n{data!r}")
                    return 1
                refused += 1
                continue
            except Exception as e:  # noqa: BLE001 - anything but InvalidInput is the bug sought
                print(f"input {n}: {type(e).__name__}: {e}\n{data!r}")
                return 1
            for name, values in columns.items():
                if name in ("phase", "support"):
                    if not set(values) <= {"double", "single", "left", "right"}:
                        print(f"input {n}: column {name} holds {set(values)}\n{data!r}")
                        return 1
                    continue
                bad = ~np.isfinite(values)
                if bad.any() and not name.startswith("cop_"):
                    print(f"input {n}: column {name} let a non-finite number through\n{data!r}")
                    return 1
            if not np.all(np.diff(columns["t"]) > 0):
                print(f"input {n}: t does not increase\n{data!r}")
                return 1
            accepted += 1
    print(f"plot's reader: {o.inputs} mutated CSVs, {refused} refused in one line, {accepted} read as valid")
    return 0


if __name__ == "__main__":
    sys.exit(main())
