#!/usr/bin/env python3
"""Core benchmark: evaluation throughput and hierarchization time against Tasmanian 8.3 and SG++ 3.3.1,
and the evaluator's x86-64-v3 build against its native build.

Writes results/core.json and results/core_throughput.png (median of --repeat runs per entry).
Thread for thread: for every thread count we time ourselves, Tasmanian runs in a child process started
with OMP_NUM_THREADS at that count (its evaluateBatch uses OpenMP on all cores otherwise, and OpenMP
reads the variable when the library loads). SG++'s evaluation is single-threaded: it runs in a child
with OMP_NUM_THREADS=1 and is compared with our one thread.
Instruction sets: BenchEvaluate-<variant> (BenchEvaluate.cxx, one executable per -march, each over its
own compilation of the core) times single-thread evaluation; the variants alternate round by round so
that a change in the machine's load reaches both alike.
Usage: bench_core.py [--full | --tiny] [--levels 6 8 10 12] [--points 1000000] [--repeat 3]
                     [--variant-levels 6 12] [--variant-rounds 5] [--out DIR]
"""

import importlib.util
import json
import os
import signal
import statistics
import subprocess
import sys

import numpy as np

import sparsegrid

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
from sgtesting.fields import smooth_bump as field  # noqa: E402  (the tests' function)

VARIANTS = ("x86-64-v3", "native")


def median_time(work, repeat):
    return bu.median_seconds(work, repeat)[0]


def random_points(count):
    """The same points in every process: a library's subset is the first rows of ours."""
    return np.random.default_rng(7).random((count, 3))


def thread_counts():
    """1, 2 and every core this process may use."""
    return sorted({1, 2, len(os.sched_getaffinity(0))})


def library_case(case):
    """In a child process: one library's evaluation rate at one level (OMP_NUM_THREADS set by the parent)."""
    x = random_points(case["points"])
    if case["library"] == "tasmanian":
        import Tasmanian
        from sgtesting.tasmanian_grids import tasmanian_grid

        grid = tasmanian_grid(case["level"], field)
        values = []
        seconds = median_time(lambda: values.append(grid.evaluateBatch(x)[:, 0]), case["repeat"])
        version = Tasmanian.__version__
    else:  # SG++ 3.3's linear grid regular(level) (our level convention), batched evaluation
        import pysgpp
        from sgtesting.sgpp_grids import sgpp_interpolant

        grid, alpha = sgpp_interpolant(case["level"], field)
        points = pysgpp.DataMatrix(x)  # the operation keeps a reference, not a copy: keep it alive
        evaluation = pysgpp.createOperationMultipleEval(grid, points)
        result = pysgpp.DataVector(len(x))
        seconds = median_time(lambda: evaluation.eval(alpha, result), case["repeat"])
        values = [result.array()]
        version = "3.3.1"
    bu.emit_case(
        {
            "version": version,
            "points": len(x),
            "points_per_s": len(x) / seconds,
            "max_error": float(np.abs(values[-1] - field(x)).max()),
        }
    )


def library_entry(library, level, points, repeat, threads):
    """{"points_per_s": {t: rate}, ...} of `library` timed in one child per thread count; None if missing."""
    if importlib.util.find_spec({"tasmanian": "Tasmanian", "sgpp": "pysgpp"}[library]) is None:
        return None
    entry = None
    for t in threads:
        case = {"library": library, "level": level, "points": points, "repeat": repeat}
        result = bu.run_case(os.path.abspath(__file__), case, env=dict(os.environ, OMP_NUM_THREADS=str(t)))
        if entry is None:
            entry = {k: result[k] for k in ("version", "points", "max_error")}
            entry["points_per_s"] = {}
        entry["points_per_s"][str(t)] = result["points_per_s"]
    return entry


def bench_executable(variant):
    return os.path.join(os.environ.get("SPARSEGRID_BUILD_DIR", ""), "bin", f"BenchEvaluate-{variant}")


def instruction_sets(levels, points, rounds, repeat):
    """Single-thread points/s of each built variant of the evaluator, rounds alternating the variants.
    A variant that fails (built for another CPU than this one) is recorded with its error."""
    built = [v for v in VARIANTS if os.access(bench_executable(v), os.X_OK)]
    report = {
        "points": points,
        "rounds": rounds,
        "repeat_per_round": repeat,
        "not_built": [v for v in VARIANTS if v not in built],
        "results": [],
    }
    for level in levels:
        runs, errors = {v: [] for v in built}, {}
        for _ in range(rounds):
            for variant in [v for v in built if v not in errors]:
                result = subprocess.run(
                    [bench_executable(variant), str(level), str(points), str(repeat)],
                    capture_output=True,
                    text=True,
                    timeout=1800,
                )
                code = result.returncode
                if code != 0:  # SIGILL: built for instructions this CPU lacks
                    how = f"signal {signal.Signals(-code).name}" if code < 0 else f"exit {code}"
                    errors[variant] = f"{how} {result.stderr.strip()[-300:]}".strip()
                else:
                    runs[variant].append(json.loads(result.stdout))
        entry = {"level": level, "variants": {v: {"error": e} for v, e in errors.items()}}
        for variant, done in runs.items():
            if variant in errors:
                continue
            seconds = [s for r in done for s in r["seconds"]]
            entry["grid_points"] = done[0]["grid_points"]
            entry["variants"][variant] = {
                "extensions": done[0]["extensions"],
                "checksum": done[0]["checksum"],
                "points_per_s": points / statistics.median(seconds),
                "points_per_s_range": [points / max(seconds), points / min(seconds)],
                "round_medians_s": [statistics.median(r["seconds"]) for r in done],
            }
        if all(v in entry["variants"] and "error" not in entry["variants"][v] for v in VARIANTS):
            v3, native = (entry["variants"][v] for v in VARIANTS)
            entry["native_over_x86_64_v3"] = native["points_per_s"] / v3["points_per_s"]
            # The fastest runs are the ones least slowed by other processes.
            entry["native_over_x86_64_v3_best"] = native["points_per_s_range"][1] / v3["points_per_s_range"][1]
            # Each round ran both back to back: the spread of these is the run's noise.
            entry["native_over_x86_64_v3_per_round"] = [
                a / b for a, b in zip(v3["round_medians_s"], native["round_medians_s"])
            ]
            entry["checksums_agree"] = abs(v3["checksum"] - native["checksum"]) <= 1e-9 * abs(v3["checksum"])
        report["results"].append(entry)
        print(json.dumps(entry))
    return report


def plot(results, path):
    plt = bu.pyplot()
    levels = [r["level"] for r in results]
    fig, ax = plt.subplots(figsize=(6, 4))
    for t, marker in zip(results[0]["points_per_s"], "os*Dx"):
        label = f"{t} thread{'s' if t != '1' else ''}"
        ax.semilogy(levels, [r["points_per_s"][t] for r in results], marker + "-", label=f"SparseGridVis, {label}")
        tas = [r["tasmanian"]["points_per_s"][t] if r["tasmanian"] else np.nan for r in results]
        ax.semilogy(levels, tas, marker + "--", label=f"Tasmanian 8.3, {label}")
    sgpp = [r["sgpp"]["points_per_s"]["1"] if r.get("sgpp") else np.nan for r in results]
    ax.semilogy(levels, sgpp, "v:", label="SG++ 3.3.1, 1 thread")
    ax.set_xlabel("level n")
    ax.set_ylabel("points / s")
    ax.set_title("Sparse grid evaluation at random points")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def add_options(parser):
    parser.add_argument("--levels", type=int, nargs="+", default=[6, 8, 10, 12])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument(
        "--tasmanian-points",
        type=int,
        default=200_000,
        help="points for the (slower) Tasmanian timing; SG++ gets a tenth",
    )
    parser.add_argument(
        "--variant-levels",
        type=int,
        nargs="+",
        default=[6, 12],
        help="levels of the x86-64-v3 against native comparison",
    )
    parser.add_argument(
        "--variant-rounds",
        type=int,
        default=5,
        help="rounds of that comparison, each running every variant --repeat times",
    )
    parser.add_argument("--repeat", type=int, default=3)


def main(argv=None):
    args, mode = bu.parse_mode(
        __doc__.splitlines()[0],
        "the standard sizes: this benchmark has no larger ones",
        argv,
        child_cases=True,
        options=add_options,
    )
    if args.case:
        return library_case(json.loads(args.case))
    if mode == "tiny":
        args.levels, args.points, args.tasmanian_points, args.repeat = [4, 6], 20000, 2000, 1
        args.variant_levels, args.variant_rounds = [6], 1
    os.makedirs(args.out, exist_ok=True)
    start = bu.cpu_snapshot()
    x = random_points(args.points)
    threads = thread_counts()
    results = []
    for level in args.levels:
        grid = sparsegrid.SparseGrid(level)
        nodal = field(grid.points())

        def hierarchize():
            grid.surpluses[:] = nodal
            grid.hierarchize()

        hier, hier_times = bu.median_seconds(hierarchize, args.repeat)
        rates = {str(t): args.points / median_time(lambda: grid.evaluate(x, threads=t), args.repeat) for t in threads}
        entry = {
            "level": level,
            "grid_points": grid.num_points,
            "hierarchize_s": hier,
            "hierarchize_times_s": hier_times,
            "points_per_s": rates,
            "max_error": float(np.abs(grid.evaluate(x) - field(x)).max()),
            "tasmanian": library_entry("tasmanian", level, args.tasmanian_points, args.repeat, threads),
            "sgpp": library_entry("sgpp", level, args.tasmanian_points // 10, args.repeat, [1]),
        }
        if entry["tasmanian"]:
            entry["speedup_vs_tasmanian"] = {t: rates[t] / r for t, r in entry["tasmanian"]["points_per_s"].items()}
        if entry["sgpp"]:
            entry["speedup_1thread_vs_sgpp"] = rates["1"] / entry["sgpp"]["points_per_s"]["1"]
        results.append(entry)
        print(json.dumps(entry))
    report = bu.header("core evaluation", mode)
    report.update(
        {
            "evaluation_points": args.points,
            "repeat": args.repeat,
            "threads": threads,
            "results": results,
            "instruction_sets": instruction_sets(args.variant_levels, args.points, args.variant_rounds, args.repeat),
            "other_processes_cpu_share": bu.other_cpu_share(start),
        }
    )
    bu.write_results(report, args.out, "core.json")
    plot(results, os.path.join(args.out, "core_throughput.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
