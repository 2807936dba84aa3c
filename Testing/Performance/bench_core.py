#!/usr/bin/env python3
"""Core benchmark: evaluation throughput and hierarchization time against Tasmanian 8.3 and SG++ 3.3.1.

Writes results/core.json and results/core_throughput.png (median of --repeat runs per entry).
Usage: bench_core.py [--levels 6 8 10 12] [--points 1000000] [--repeat 3] [--out DIR]
"""
import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

import sparsegrid

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
from conftest import smooth_bump as field  # noqa: E402  (the tests' function)


def median_time(work, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        work()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def tasmanian_entry(level, x, repeat):
    try:  # the grid the tests compare against
        import Tasmanian
        from test_tasmanian import tasmanian_grid
    except ImportError:
        return None
    grid = tasmanian_grid(level, field)
    seconds = median_time(lambda: grid.evaluateBatch(x), repeat)
    return {"version": Tasmanian.__version__, "points": len(x),
            "points_per_s": len(x) / seconds, "max_error": float(np.abs(grid.evaluateBatch(x)[:, 0] - field(x)).max())}


def sgpp_entry(level, x, repeat):
    """SG++ 3.3's linear grid regular(level) (our level convention), batched evaluation."""
    try:  # the interpolant the tests compare against
        import pysgpp
        from test_sgpp import sgpp_interpolant
    except ImportError:
        return None
    grid, alpha = sgpp_interpolant(level, field)
    points = pysgpp.DataMatrix(x)
    result = pysgpp.DataVector(len(x))
    evaluation = pysgpp.createOperationMultipleEval(grid, points)
    seconds = median_time(lambda: evaluation.eval(alpha, result), repeat)
    return {"version": "3.3.1", "points": len(x), "points_per_s": len(x) / seconds,
            "max_error": float(np.abs(result.array() - field(x)).max())}


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    levels = [r["level"] for r in results]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(levels, [r["points_per_s"]["1"] for r in results], "o-", label="SparseGridVis, 1 thread")
    ax.semilogy(levels, [r["points_per_s"]["2"] for r in results], "s-", label="SparseGridVis, 2 threads")
    tas = [r["tasmanian"]["points_per_s"] if r["tasmanian"] else np.nan for r in results]
    ax.semilogy(levels, tas, "^--", label="Tasmanian 8.3")
    sgpp = [r["sgpp"]["points_per_s"] if r.get("sgpp") else np.nan for r in results]
    ax.semilogy(levels, sgpp, "v--", label="SG++ 3.3.1")
    ax.set_xlabel("level n")
    ax.set_ylabel("points / s")
    ax.set_title("Sparse grid evaluation at random points")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", type=int, nargs="+", default=[6, 8, 10, 12])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--tasmanian-points", type=int, default=200_000,
                        help="points for the (slower) Tasmanian timing")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default=bu.RESULTS)
    parser.add_argument("--quick", action="store_true", help="tiny sizes, to check the machinery")
    args = parser.parse_args(argv)
    if args.quick:
        args.levels, args.points, args.tasmanian_points, args.repeat = [4, 6], 20000, 2000, 1
    os.makedirs(args.out, exist_ok=True)
    rng = np.random.default_rng(7)
    x = rng.random((args.points, 3))
    results = []
    for level in args.levels:
        grid = sparsegrid.SparseGrid(level)
        nodal = field(grid.points())

        def hierarchize():
            grid.surpluses[:] = nodal
            grid.hierarchize()

        hier = median_time(hierarchize, args.repeat)
        rates = {str(t): args.points / median_time(lambda: grid.evaluate(x, threads=t), args.repeat)
                 for t in (1, 2)}
        entry = {
            "level": level,
            "grid_points": grid.num_points,
            "hierarchize_s": hier,
            "points_per_s": rates,
            "max_error": float(np.abs(grid.evaluate(x) - field(x)).max()),
            "tasmanian": tasmanian_entry(level, x[: args.tasmanian_points], args.repeat),
            "sgpp": sgpp_entry(level, x[: args.tasmanian_points // 10], args.repeat),
        }
        if entry["tasmanian"]:
            entry["speedup_1thread_vs_tasmanian"] = rates["1"] / entry["tasmanian"]["points_per_s"]
        if entry["sgpp"]:
            entry["speedup_1thread_vs_sgpp"] = rates["1"] / entry["sgpp"]["points_per_s"]
        results.append(entry)
        print(json.dumps(entry))
    report = bu.header("core evaluation", "tiny" if args.quick else "quick")
    report.update({
        "evaluation_points": args.points,
        "repeat": args.repeat,
        "results": results,
    })
    with open(os.path.join(args.out, "core.json"), "w") as out:
        json.dump(report, out, indent=2)
    plot(results, os.path.join(args.out, "core_throughput.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
