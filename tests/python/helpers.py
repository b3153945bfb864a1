"""What the Python tests share: the CLI's CSVs read as exact columns, bitwise equality of arrays,
and the check that a call lets other threads run."""
import csv
import math
import threading
import time

import numpy as np


# The CSVs' columns of words; every other column is numbers.
WORD_COLUMNS = ("phase", "support", "contact_left", "contact_right")


def read_csv(path):
    """The CLI's CSV (a walk's or a simulation's) as columns of exact doubles (NaN for an empty cell) or strings."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        if name in WORD_COLUMNS:
            columns[name] = np.array(cells)
        else:
            columns[name] = np.array([float(c) if c else math.nan for c in cells])
    return header, columns


def same_bits(a, b):
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def runs_without_the_gil(call):
    """Runs `call` in a thread while this one counts: held, the GIL would let it tick only
    between the calls that build the result."""
    done = threading.Event()
    def run():
        call()
        done.set()
    thread = threading.Thread(target=run)
    start = time.perf_counter()
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0)
    thread.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.02, "the call was too short to tell"
    assert ticks > 100, f"{ticks} ticks in {elapsed:.3f} s: the call held the GIL"
