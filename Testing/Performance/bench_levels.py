#!/usr/bin/env python3
"""Level scaling: coefficient memory, build time and frame time of a built-in scene for n = 6..18.

Each level runs in its own process, so its peak RSS is its own. The uniform grid of the same
resolution, (2^n + 1)^3 float32 values, is computed (not built) and compared with this machine's
MemTotal to mark where it stops fitting. Needs X (run under Testing/with_xvfb.sh).
Writes results/levels.json and results/levels.png.
Usage: bench_levels.py [--full | --tiny] [--out DIR]
"""

import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "level scaling"  # its results' "benchmark"
RESULTS_FILE = "levels.json"

SCRIPT = os.path.abspath(__file__)
UNIFORM_BYTES_PER_VALUE = 4  # float32, the smallest type a user would render a smooth field in

MODES = {
    "full": {"scene": "galaxy", "levels": list(range(6, 19)), "image": [128, 96], "repeat": 3},
    "standard": {"scene": "galaxy", "levels": list(range(6, 15)), "image": [64, 48], "repeat": 3},
    "tiny": {"scene": "galaxy", "levels": [4, 5, 6], "image": [24, 18], "repeat": 1},
}


def run_child(case):
    import sparsegrid
    from sparsegrid.rendering import Scene

    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName(case["scene"])
    source.SetLevel(case["level"])
    rss_before = bu.status_bytes("VmRSS")
    start = time.perf_counter()
    source.Update()
    build_s = time.perf_counter() - start
    image = source.GetOutput()
    grid = sparsegrid.from_image(image)
    result = {
        "build_s": build_s,
        "points": grid.num_points,
        "coefficient_bytes": int(grid.surpluses.nbytes),
        "rss_before_build_bytes": rss_before,
        "peak_rss_build_bytes": bu.status_bytes("VmHWM"),
    }
    scene = Scene(source.GetOutputPort(), image, tuple(case["image"]), "dvr", outline=False)
    start = time.perf_counter()
    scene.window.Render()
    result["first_frame_s"] = time.perf_counter() - start

    def frame():
        image.Modified()  # the mapper keeps a finished image until its input or view changes
        scene.window.Render()

    result["frame_s"], result["frame_times_s"] = bu.median_seconds(frame, case["repeat"])
    result["samples_per_frame"] = scene.mapper.GetSamples()
    result["peak_rss_bytes"] = bu.status_bytes("VmHWM")
    bu.emit_case(result)


def plot(report, path):
    plt = bu.pyplot()
    rows = report["levels"]
    levels = [r["level"] for r in rows]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4))
    left.semilogy(levels, [r["coefficient_bytes"] for r in rows], "o-", label="sparse grid coefficients")
    left.semilogy(levels, [r["peak_rss_bytes"] for r in rows], "s-", label="peak RSS of the run (sparse)")
    left.semilogy(levels, [r["uniform_bytes"] for r in rows], "^--", label="uniform (2^n+1)^3 float32")
    left.axhline(report["mem_total_bytes"], color="k", lw=0.8)
    left.annotate(
        "MemTotal", (levels[0], report["mem_total_bytes"]), fontsize=8, xytext=(0, 3), textcoords="offset points"
    )
    if report["uniform_stops_fitting_at_level"] in levels:
        left.axvline(
            report["uniform_stops_fitting_at_level"] - 0.5, color="r", ls=":", label="uniform grid stops fitting"
        )
    left.set_xlabel("level n")
    left.set_ylabel("bytes")
    left.legend(fontsize=8)
    left.grid(True, which="both", alpha=0.3)
    right.semilogy(levels, [r["build_s"] for r in rows], "o-", label="build (scene construction)")
    right.semilogy(
        levels,
        [r["frame_s"] for r in rows],
        "s-",
        label=f"frame {report['config']['image'][0]}x{report['config']['image'][1]} (median)",
    )
    right.set_xlabel("level n")
    right.set_ylabel("seconds")
    right.legend(fontsize=8)
    right.grid(True, which="both", alpha=0.3)
    fig.suptitle(f"Level scaling, {report['config']['scene']}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its lines of the headline, its section of docs/PERFORMANCE.md, and the check of its results
def headline(data):
    """The deepest level measured against the uniform grid of its resolution."""
    if not data or not data["levels"]:
        return []
    top = data["levels"][-1]
    return [
        f"- **Level {top['level']}** ({top['points']} points): {ru.size(top['coefficient_bytes'])} of coefficients, "
        f"built in {ru.sec(top['build_s'])}, a {data['config']['image'][0]}x{data['config']['image'][1]} "
        f"frame in {ru.sec(top['frame_s'])}; the uniform grid of the same resolution would need "
        f"{ru.size(top['uniform_bytes'])}. On this machine a uniform float32 grid stops fitting in memory at "
        f"level {data['uniform_stops_fitting_at_level']}."
    ]


def section(r, data):
    """Memory, build and frame time by level, against the uniform grid of each level."""
    r.heading("Level scaling")
    if data is None:
        r.add(ru.NOT_MEASURED, "")
        return
    c = data["config"]
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        f"Scene {c['scene']}; build is `vtkSparseGridSource` (sampling and hierarchization); frame is a "
        f"{c['image'][0]}x{c['image'][1]} render by the project's mapper, median of {c['repeat']} after the first. "
        "The built-in scenes carry boundary hats, hence more points than the README's count without. "
        f"The uniform column is (2^n+1)^3 values of {data['uniform_bytes_per_value']} bytes, computed, not built, "
        f"against MemTotal = {ru.size(data['mem_total_bytes'])}: it stops fitting at level "
        f"{data['uniform_stops_fitting_at_level']}.",
        "",
    )
    rows = [
        [
            row["level"],
            row["points"],
            ru.size(row["coefficient_bytes"]),
            ru.size(row["peak_rss_bytes"]),
            ru.sec(row["build_s"]),
            ru.sec(row["frame_s"]),
            ru.size(row["uniform_bytes"]),
            "yes" if row["uniform_fits_in_memory"] else "**no**",
        ]
        for row in data["levels"]
    ]
    header = ["n", "points", "coefficients", "peak RSS", "build", "frame", "uniform grid", "uniform fits"]
    r.add(*ru.table(header, rows))
    r.image("levels.png", "level scaling")


def check_results(data):
    """What levels.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    for row in data["levels"]:
        level = row["level"]
        assert row["coefficient_bytes"] == row["points"] * 8, (level, "coefficient_bytes")
        assert row["build_s"] > 0 and row["frame_s"] > 0 and row["peak_rss_bytes"] > 0, (level, "times, peak RSS")
        assert row["uniform_bytes"] == (2**level + 1) ** 3 * 4, (level, "uniform_bytes")
        assert row["uniform_fits_in_memory"] == (row["uniform_bytes"] <= data["mem_total_bytes"]), (level, "fits")
    level = data["uniform_stops_fitting_at_level"]
    assert (2**level + 1) ** 3 * 4 > data["mem_total_bytes"] >= (2 ** (level - 1) + 1) ** 3 * 4, "stops fitting"
    assert bu.finite(data), "a number is not finite"


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "n = 6..18, 128x96", argv, child_cases=True)
    if args.case:
        run_child(json.loads(args.case))
        return 0
    config = MODES[mode]
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)
    report["config"] = config
    mem_total = bu.meminfo_bytes("MemTotal")
    report["mem_total_bytes"] = mem_total
    report["uniform_bytes_per_value"] = UNIFORM_BYTES_PER_VALUE
    start = time.perf_counter()
    cpu_start = bu.cpu_snapshot()
    rows = []
    for level in config["levels"]:
        row = bu.run_case(
            SCRIPT, {"scene": config["scene"], "level": level, "image": config["image"], "repeat": config["repeat"]}
        )
        row["level"] = level
        row["uniform_bytes"] = (2**level + 1) ** 3 * UNIFORM_BYTES_PER_VALUE
        row["uniform_fits_in_memory"] = row["uniform_bytes"] <= mem_total
        rows.append(row)
        print(
            f"bench_levels: n={level}: {row['points']} points, build {row['build_s']:.3f} s, "
            f"frame {row['frame_s']:.3f} s",
            file=sys.stderr,
            flush=True,
        )
    report["levels"] = rows
    # Uniform sizes grow monotonically with n, so the first level that does not fit is the mark.
    too_big = [level for level in range(1, 31) if (2**level + 1) ** 3 * UNIFORM_BYTES_PER_VALUE > mem_total]
    report["uniform_stops_fitting_at_level"] = too_big[0] if too_big else None
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "levels.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
