#!/usr/bin/env python3
"""Parallel rendering measured: 1 vs 2 MPI ranks (one thread each) and 1 vs 2 threads (one rank).

Runs Python/scripts/sgrender.py under mpiexec with --stats and takes the median of its total
render time (scene construction and MPI start-up excluded) over --repeat runs, with the load
balance (fastest / slowest rank) of each run. Needs X (run under Testing/with_xvfb.sh).
Writes results/parallel.json and results/parallel.png.
Usage: bench_parallel.py [--full | --tiny] [--out DIR]
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_pixel_order  # noqa: E402  (the load balance it simulates, in this benchmark's section)
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "parallel rendering: ranks and threads"  # its results' "benchmark"
RESULTS_FILE = "parallel.json"

SGRENDER = os.path.join(bu.ROOT, "Python", "scripts", "sgrender.py")
CONFIGURATIONS = [(1, 1), (2, 1), (1, 2)]  # (ranks, threads per rank)

MODES = {
    "full": {"scene": "galaxy", "level": 12, "image": [400, 300], "repeat": 5},
    # Five runs: the median then holds against another process taking a core for a moment.
    "standard": {"scene": "galaxy", "level": 10, "image": [200, 150], "repeat": 5},
    "tiny": {"scene": "galaxy", "level": 5, "image": [32, 24], "repeat": 1},
}


def render_once(config, ranks, threads, workdir):
    stats_path = os.path.join(workdir, f"stats_{ranks}_{threads}.json")
    env = dict(
        os.environ,
        OMPI_ALLOW_RUN_AS_ROOT="1",
        OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
        OMPI_MCA_rmaps_base_oversubscribe="1",
    )
    # Open MPI binds each of one or two ranks to a core: one rank's threads would share it.
    command = [
        "mpiexec",
        "--bind-to",
        "none",
        "-n",
        str(ranks),
        sys.executable,
        SGRENDER,
        "--scene",
        config["scene"],
        "--level",
        str(config["level"]),
        "--size",
        *map(str, config["image"]),
        "--mode",
        "dvr",
        "--threads",
        str(threads),
        "--out",
        os.path.join(workdir, "image"),
        "--stats",
        stats_path,
    ]
    result = subprocess.run(command, capture_output=True, text=True, env=env, timeout=1800)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed:\n{result.stdout[-2000:]}\n{result.stderr[-2000:]}")
    with open(stats_path) as f:
        return json.load(f)


def plot(report, path):
    plt = bu.pyplot()
    rows = report["runs"]
    labels = [f"{r['ranks']} rank(s) x {r['threads']} thread(s)" for r in rows]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.bar(labels, [r["total_s"] for r in rows], color=["#888", "#36c", "#c63"])
    for k, r in enumerate(rows):
        ax.annotate(
            f"{r['speedup_vs_serial']:.2f}x",
            (k, r["total_s"]),
            ha="center",
            fontsize=8,
            xytext=(0, 3),
            textcoords="offset points",
        )
    ax.set_ylabel("render time (s, median)")
    c = report["config"]
    ax.set_title(f"{c['scene']} level {c['level']}, {c['image'][0]}x{c['image'][1]}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its section of docs/PERFORMANCE.md, and the check of its results
def section(r, data):
    """The ranks and threads measured here, then under the same heading the load balance that
    bench_pixel_order.py simulates to many ranks: its results, its load_balance_section. One section
    of both because both answer how rendering scales with ranks."""
    r.heading("Parallel rendering")
    if data is None:
        r.add("### Measured", "", ru.NOT_MEASURED, "")
    else:
        measured(r, data)
    bench_pixel_order.load_balance_section(r, r.load(bench_pixel_order.RESULTS_FILE))


def measured(r, data):
    c = data["config"]
    r.add(
        "### Measured",
        "",
        ru.source_line(data, RESULTS_FILE),
        "",
        f"`sgrender.py --stats` on {c['scene']} level {c['level']}, {c['image'][0]}x{c['image'][1]}, "
        f"median of {c['repeat']} runs (render time only; start-up and scene construction excluded). "
        "The machine has "
        f"{data['machine']['cores']} cores, so 2 ranks or 2 threads is its whole width.",
        "",
    )
    rows = [
        [
            run["ranks"],
            run["threads"],
            ru.sec(run["total_s"]),
            f"{run['speedup_vs_serial']:.2f}",
            f"{run['parallel_efficiency']:.2f}",
            f"{run['load_balance']:.3f}",
        ]
        for run in data["runs"]
    ]
    r.add(
        *ru.table(
            [
                "ranks",
                "threads per rank",
                "render time",
                "speed-up",
                "efficiency",
                "load balance (fastest/slowest)",
            ],
            rows,
        )
    )
    r.image("parallel.png", "ranks and threads")


def check_results(data):
    """What parallel.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert [(run["ranks"], run["threads"]) for run in data["runs"]] == CONFIGURATIONS, "runs"
    for run in data["runs"]:
        where = (run["ranks"], run["threads"])
        assert run["total_s"] > 0 and 0 < run["load_balance"] <= 1, (where, "total_s, load_balance")
        assert len(run["rank_seconds"]) == run["ranks"], (where, "rank_seconds")
    assert bu.finite(data), "a number is not finite"


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "level 12, 400x300", argv, child_cases=False)
    config = MODES[mode]
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)
    report["config"] = config
    start = time.perf_counter()
    cpu_start = bu.cpu_snapshot()
    runs = []
    with tempfile.TemporaryDirectory() as workdir:
        for ranks, threads in CONFIGURATIONS:
            stats = [render_once(config, ranks, threads, workdir) for _ in range(config["repeat"])]
            runs.append(
                {
                    "ranks": ranks,
                    "threads": threads,
                    "total_s": statistics.median(s["total_seconds"] for s in stats),
                    "total_times_s": [s["total_seconds"] for s in stats],
                    "load_balance": statistics.median(s["load_balance"] for s in stats),
                    "rank_seconds": stats[-1]["ranks"],
                }
            )
            print(
                f"bench_parallel: {ranks} rank(s) x {threads} thread(s): {runs[-1]['total_s']:.3f} s",
                file=sys.stderr,
                flush=True,
            )
    serial = runs[0]["total_s"]
    for r in runs:
        r["speedup_vs_serial"] = serial / r["total_s"]
        r["parallel_efficiency"] = r["speedup_vs_serial"] / (r["ranks"] * r["threads"])
    report["runs"] = runs
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "parallel.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
