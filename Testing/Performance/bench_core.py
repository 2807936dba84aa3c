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

# sparsegrid is imported where it measures: report.py and the tests import this module without it.

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402
from sgtesting.fields import smooth_bump as field  # noqa: E402  (the tests' function)

BENCHMARK = "core evaluation"  # its results' "benchmark"
RESULTS_FILE = "core.json"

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


# ---------------------------------------------------------------------------------------------
# The report: its lines of the headline, its section of docs/PERFORMANCE.md, and the check of its results
def headline(data):
    """The deepest level's evaluation rate against the libraries', and x86-64-v3 against native."""
    if not data:
        return []
    top = data["results"][-1]
    ours, tas, sgpp = top["points_per_s"], top.get("tasmanian"), top.get("sgpp")
    more = "".join(f", {ours[t]:.2g} on {t}" for t in ours if t != "1")
    line = f"- **Evaluation** at level {top['level']}: {ours['1']:.2g} points/s on one thread{more}"
    if tas:
        line += (
            f"; thread for thread {' / '.join(f'{x:.0f}x' for x in top['speedup_vs_tasmanian'].values())} "
            f"Tasmanian {tas['version']} on {' / '.join(top['speedup_vs_tasmanian'])} threads"
        )
    if sgpp:
        line += f", {top['speedup_1thread_vs_sgpp']:.0f}x SG++ {sgpp['version']} (single-threaded) on one thread"
    lines = [
        line
        + f"; measured on {ru.machine_text(data['machine'])}, "
        + f"kernels {' '.join(data['build']['arch_flags']) or 'without -march'}."
    ]
    compared = [e for e in data["instruction_sets"]["results"] if "native_over_x86_64_v3" in e]
    if compared:
        e = compared[-1]
        v = e["variants"]
        lines.append(
            f"- **Instruction set** (level {e['level']}, one thread, the same evaluator built twice): "
            f"x86-64-v3 {v['x86-64-v3']['points_per_s']:.3g} points/s, native "
            f"{v['native']['points_per_s']:.3g} points/s: native/x86-64-v3 = "
            f"{e['native_over_x86_64_v3']:.2f} (rounds {ratio_range(e)}, fastest runs "
            f"{e['native_over_x86_64_v3_best']:.2f})."
        )
    return lines


def ratio_range(entry):
    rounds = entry["native_over_x86_64_v3_per_round"]
    return f"{min(rounds):.2f}..{max(rounds):.2f}"


def section(r, data):
    """Evaluation rates by thread count against Tasmanian and SG++, and by instruction set."""
    r.heading("Sparse grid evaluation against Tasmanian")
    if data is None:
        r.add(ru.NOT_MEASURED, "")
        return
    threads = [str(t) for t in data["threads"]]
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        f"Evaluation of the same interpolant (level n without boundary; Tasmanian depth n-1, SG++ "
        f"regular(n)) at {data['evaluation_points']} random points (the libraries on a subset), median of "
        f"{data['repeat']}. Thread for thread: Tasmanian's OpenMP runs in a child process with "
        "OMP_NUM_THREADS at each of our thread counts, and a speed-up divides our rate by Tasmanian's "
        "on as many threads. SG++'s evaluation is single-threaded; it is compared with our one thread.",
        "",
    )
    rows = []
    for e in data["results"]:
        t, g = e.get("tasmanian"), e.get("sgpp")
        row = [e["level"], e["grid_points"]] + [f"{e['points_per_s'][n]:.3g}" for n in threads]
        for n in threads:
            row += (
                [f"{t['points_per_s'][n]:.3g}", f"{e['speedup_vs_tasmanian'][n]:.1f}x"] if t else ["not installed", ""]
            )
        row += [f"{g['points_per_s']['1']:.3g}", f"{e['speedup_1thread_vs_sgpp']:.1f}x"] if g else ["not installed", ""]
        rows.append(row + [ru.sec(e["hierarchize_s"]), f"{e['max_error']:.2g}"])
    header = ["n", "grid points"] + [f"points/s, {n} thread{'s' * (n != '1')}" for n in threads]
    for n in threads:
        header += [f"Tasmanian points/s, {n} thread{'s' * (n != '1')}", "speed-up"]
    r.add(*ru.table(header + ["SG++ points/s, 1 thread", "speed-up", "hierarchize", "max error"], rows))
    r.image("core_throughput.png", "core throughput")
    instruction_sets_section(r, data)


def instruction_sets_section(r, data):
    sets = data["instruction_sets"]
    native = data["build"].get("native_march")
    r.add(
        "### Instruction set: x86-64-v3 against native",
        "",
        "`BenchEvaluate` (Testing/Performance) built twice from the same sources, the core compiled "
        f"with `-march=x86-64-v3` (AVX2, FMA, BMI2) and with `-march=native`{f' ({native} here)' if native else ''}, "
        f"evaluates {sets['points']} random points on one thread: {sets['rounds']} rounds that run both "
        f"variants back to back, {sets['repeat_per_round']} evaluations each. Points/s from the median "
        "time, the range from the slowest and fastest; the ratio's range over the rounds shows the noise, "
        "and the ratio of the fastest runs is the one least slowed by other processes.",
        "",
    )
    if sets["not_built"]:
        r.add(f"Not built here: {', '.join(sets['not_built'])} (the compiler or this CPU lacks it).", "")
    rows = []
    for e in sets["results"]:
        row = [e["level"], e.get("grid_points", "")]
        for variant in ("x86-64-v3", "native"):
            v = e["variants"].get(variant)
            if v is None:
                row.append("not built")
            elif "error" in v:
                row.append("failed: " + " ".join(v["error"].split()).replace("|", "/"))
            else:
                low, high = v["points_per_s_range"]
                row.append(f"{v['points_per_s']:.3g} ({low:.3g}..{high:.3g})")
        ratio = e.get("native_over_x86_64_v3")
        row.append(
            f"**{ratio:.2f}** (rounds {ratio_range(e)}, fastest {e['native_over_x86_64_v3_best']:.2f})" if ratio else ""
        )
        rows.append(row)
    r.add(*ru.table(["n", "grid points", "x86-64-v3 points/s", "native points/s", "native / x86-64-v3"], rows))


def check_results(data):
    """What core.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    threads = [str(t) for t in data["threads"]]
    assert threads[:2] == ["1", "2"], "threads"
    for entry in data["results"]:
        check_level(entry, threads, data["repeat"])
    check_instruction_sets(data["instruction_sets"], data["machine"])
    assert bu.finite(data), "a number is not finite"


def check_level(entry, threads, repeat):
    level = entry["level"]
    assert all(entry["points_per_s"][t] > 0 for t in threads), (level, "points_per_s")
    # Tasmanian thread for thread (one child process per count), SG++ on one thread.
    tasmanian, sgpp = entry["tasmanian"], entry["sgpp"]
    assert sorted(tasmanian["points_per_s"]) == sorted(threads), (level, "tasmanian.points_per_s")
    assert all(tasmanian["points_per_s"][t] > 0 for t in threads), (level, "tasmanian.points_per_s")
    assert sorted(entry["speedup_vs_tasmanian"]) == sorted(threads), (level, "speedup_vs_tasmanian")
    assert list(sgpp["points_per_s"]) == ["1"] and sgpp["points_per_s"]["1"] > 0, (level, "sgpp.points_per_s")
    assert sgpp["max_error"] < 1 and tasmanian["max_error"] < 1, (level, "the libraries' max_error")
    times = entry.get("hierarchize_times_s")  # results older than 6031973 lack it
    if times is not None:  # the reported time is the median of the timed runs
        assert len(times) == repeat and min(times) > 0, (level, "hierarchize_times_s")
        assert entry["hierarchize_s"] == statistics.median(times), (level, "hierarchize_s")


def check_instruction_sets(sets, machine):
    built = [v for v in VARIANTS if v not in sets["not_built"]]
    for entry in sets["results"]:
        level = entry["level"]
        assert sorted(entry["variants"]) == sorted(built), (level, "variants")
        for name, variant in entry["variants"].items():
            assert variant["points_per_s"] > 0, (level, name, "points_per_s")
            low, high = variant["points_per_s_range"]
            assert low <= variant["points_per_s"] <= high, (level, name, "points_per_s_range")
        if len(built) == 2:
            assert entry["native_over_x86_64_v3"] > 0 and entry["native_over_x86_64_v3_best"] > 0, (level, "ratios")
            assert len(entry["native_over_x86_64_v3_per_round"]) == sets["rounds"], (level, "ratio per round")
            assert entry["checksums_agree"], (level, "checksums_agree")
        if {"avx2", "fma", "bmi2"} <= set(machine["vector_flags"]):  # GCC 12 builds it here
            assert "x86-64-v3" in built, "x86-64-v3 not built on a CPU that has it"
            assert {"avx2", "fma"} <= set(entry["variants"]["x86-64-v3"]["extensions"]), (level, "extensions")


def main(argv=None):
    import sparsegrid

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
    report = bu.header(BENCHMARK, mode)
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
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(results, os.path.join(args.out, "core_throughput.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
