"""The Python module's costs beside the C++ ones (BENCHMARKS.md, "From Python"):

1. the per-call overhead of biped7.dynamics.mass_matrix(model, q) on one state: the Python
   call's median time less the C++ call's (BM_mass_matrix);
2. the batched call on 10^5 states against the C++ loop over the same states
   as ratios: into an `out=` array against the C++ loop into a buffer it reuses
   (BM_mass_matrix_batch/100000), and into a new array (65 MB whose pages the kernel provides on
   first touch) against the C++ loop into a new buffer (BM_mass_matrix_batch_new/100000);
3. a sweep's throughput on a LocalCluster of 2 workers against 1: the same grid of walks (the
   default walk at 48 step lengths), timed after a warm-up sweep so that the workers' start and
   their import of biped7 are left out.

    PYTHONPATH=build/release/python build/venv/bin/python benchmarks/bench_python.py \
        --bench build/bench/benchmarks/bench

The C++ figures come from the `bench` binary given (Google Benchmark, JSON, median of 5); without
it only the Python side is printed. Every figure is a median of `--repetitions` rounds.
"""
import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

import biped7
from biped7 import dynamics


def cpp_medians(bench, pattern):
    """name -> median real time [ns] of the C++ benchmarks matching `pattern`."""
    out = subprocess.run([bench, f"--benchmark_filter={pattern}", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    return {b["run_name"]: b["real_time"] * scale[b["time_unit"]]
            for b in json.loads(out)["benchmarks"] if b.get("aggregate_name") == "median"}


def per_call_ns(model, q, repetitions):
    """Median over rounds of the time of one mass_matrix call [ns] (a million calls a round)."""
    timer = timeit.Timer(lambda: dynamics.mass_matrix(model, q))
    calls = 1_000_000
    return statistics.median(timer.timeit(calls) / calls * 1e9 for _ in range(repetitions))


def batch_ns(model, states, repetitions, out=None):
    rounds = []
    for _ in range(repetitions):
        start = time.perf_counter()
        dynamics.mass_matrix(model, states, out=out)
        rounds.append((time.perf_counter() - start) * 1e9)
    return statistics.median(rounds)


def sweep_seconds(workers, grid, repetitions):
    """Median time of a sweep of `grid` on a LocalCluster of `workers` (warm) [s], and its rows."""
    import dask
    from dask.distributed import Client, LocalCluster
    with tempfile.TemporaryDirectory() as scratch, dask.config.set({"temporary-directory": scratch}), \
            LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                         local_directory=scratch) as cluster, Client(cluster) as client:
        biped7.sweep(grid, client=client)  # warm-up: every worker imports biped7 and has the model
        rounds, table = [], None
        for _ in range(repetitions):
            start = time.perf_counter()
            table = biped7.sweep(grid, client=client)
            rounds.append(time.perf_counter() - start)
    return statistics.median(rounds), table


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", help="the bench binary (Google Benchmark) for the C++ figures")
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--no-sweep", action="store_true", help="leave out the sweep (needs dask.distributed)")
    args = parser.parse_args()

    model = biped7.load_model()
    q = np.array([0.1, 0.7, 0.05, -0.3, 0.5, -0.2, 0.2, 0.3, -0.1])  # bench_dynamics.cpp's state
    n = 100_000
    states = q + 1e-5 * (np.arange(n) % 1000)[:, None]  # as BM_mass_matrix_batch fills them
    one = per_call_ns(model, q, args.repetitions)
    batch = batch_ns(model, states, args.repetitions)
    into = np.empty((n, 9, 9))
    dynamics.mass_matrix(model, states, out=into)  # its pages touched once, as the C++ loop's are
    batch_out = batch_ns(model, states, args.repetitions, into)
    cpp = cpp_medians(args.bench, "BM_mass_matrix") if args.bench else {}

    print(f"mass_matrix, one state, from Python: {one:.0f} ns a call")
    if "BM_mass_matrix" in cpp:
        print(f"  C++ BM_mass_matrix: {cpp['BM_mass_matrix']:.0f} ns; overhead {one - cpp['BM_mass_matrix']:.0f} ns "
              "(target < 1000 ns)")
    print(f"mass_matrix, {n} states in one call, from Python: {batch / 1e6:.2f} ms into a new array, "
          f"{batch_out / 1e6:.2f} ms into out=")
    loop, loop_new = cpp.get(f"BM_mass_matrix_batch/{n}"), cpp.get(f"BM_mass_matrix_batch_new/{n}")
    if loop and loop_new:
        print(f"  C++ BM_mass_matrix_batch/{n} (its buffer reused): {loop / 1e6:.2f} ms; "
              f"BM_mass_matrix_batch_new/{n} (a new buffer each batch): {loop_new / 1e6:.2f} ms")
        print(f"  ratios (target <= 1.5): out= to reused {batch_out / loop:.2f}, new to new {batch / loop_new:.2f}, "
              f"new to reused {batch / loop:.2f}")

    if not args.no_sweep:
        grid = {"step_length": [round(0.47 + 0.001 * k, 3) for k in range(48)]}
        one_worker, rows1 = sweep_seconds(1, grid, args.repetitions)
        two_workers, rows2 = sweep_seconds(2, grid, args.repetitions)
        assert rows1.equals(rows2), "the two sweeps' rows differ"
        points = len(rows1)
        print(f"sweep of {points} walks: 1 worker {one_worker:.2f} s ({points / one_worker:.1f} walks/s), "
              f"2 workers {two_workers:.2f} s ({points / two_workers:.1f} walks/s); "
              f"throughput x{one_worker / two_workers:.2f} (target >= 1.6); {int(rows1['feasible'].sum())} feasible")
    return 0


if __name__ == "__main__":
    sys.exit(main())
