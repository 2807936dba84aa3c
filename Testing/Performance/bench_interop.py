#!/usr/bin/env python3
"""SG++ 3.3.1 and Tasmanian 8.3 grids: reading their files, evaluating and rendering their adaptive grids.

1. Reading. Each library writes regular grids of rising level (SG++ linearBoundary: Grid.serialize and
   DataVector.toFile; Tasmanian localp-boundary: TasmanianSparseGrid.write, ASCII and binary) until the
   next level's build and write would take longer than the mode's budget; the largest files are read by
   read_sgpp / read_tasmanian and, for reference, by the library itself. Every write and read runs in a
   child process of its own, so a read's peak RSS is its own.
2. Evaluation. Each library refines a grid around a sharp front (as the tests do); our reader loads its
   file as an adaptive grid of exactly its points, and the same random points are evaluated by us (1
   thread and all; and, for comparison, by the grid's regular embedding) and by the library in child
   processes: Tasmanian with OMP_NUM_THREADS at each of our thread counts (OpenMP reads it when the
   library loads), SG++ (single-threaded OperationMultipleEval) with OMP_NUM_THREADS=1.
3. Rendering. An emission-absorption frame of the adaptive grid (direct evaluation), against the time
   the library would need to evaluate as many samples at its measured rate.
Writes results/interop.json and results/interop.png (medians of `repeat` runs; ratios within this run).
Usage: bench_interop.py [--full | --tiny] [--out DIR]
"""

import importlib
import json
import os
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "SG++ and Tasmanian grids"  # its results' "benchmark"
RESULTS_FILE = "interop.json"

SCRIPT = os.path.abspath(__file__)
LIBRARIES = {"sgpp": "SG++ 3.3.1", "tasmanian": "Tasmanian 8.3"}
FORMATS = {"sgpp": ["ascii"], "tasmanian": ["ascii", "binary"]}
TRANSFER_TABLE = [[0.1, 0.2, 0.9, 0.0], [0.9, 0.8, 0.2, 0.6], [1.0, 0.3, 0.1, 0.9]]  # sgtesting.interop.render's

MODES = {
    "full": {
        "write_budget_s": 60.0,
        "max_level": 20,
        "refine_rounds": 10,
        "points": 100_000,
        "image": [256, 192],
        "steps_per_box": 300,
        "repeat": 3,
    },
    "standard": {
        "write_budget_s": 15.0,
        "max_level": 20,
        "refine_rounds": 10,
        "points": 100_000,
        "image": [256, 192],
        "steps_per_box": 300,
        "repeat": 3,
    },
    "tiny": {
        "write_budget_s": 0.5,
        "max_level": 5,
        "refine_rounds": 3,
        "points": 2000,
        "image": [32, 24],
        "steps_per_box": 60,
        "repeat": 1,
    },
}


def random_points(count):
    """The same points in every process, in the adaptive grids' unit cube."""
    return np.random.default_rng(7).random((count, 3))


def thread_counts():
    return sorted({1, len(os.sched_getaffinity(0))})


def grid_paths(folder, library, name):
    """The files of one grid: SG++'s grid and surplus files, or Tasmanian's ASCII and binary files."""
    if library == "sgpp":
        return {"grid": os.path.join(folder, f"{name}.sgpp"), "surpluses": os.path.join(folder, f"{name}.alpha")}
    return {"ascii": os.path.join(folder, f"{name}.tsg"), "binary": os.path.join(folder, f"{name}.tsgb")}


# --- in child processes -------------------------------------------------------------------------
def sgpp_regular(level):
    """SG++'s linearBoundary regular grid of `level` on the unit cube and its surpluses of the front."""
    import pysgpp
    from sgtesting.interop import vanishing_front

    grid = pysgpp.Grid.createLinearBoundaryGrid(3)
    grid.getGenerator().regular(level)
    nodes = pysgpp.DataMatrix(grid.getSize(), 3)
    grid.getStorage().getCoordinateArrays(nodes)
    alpha = pysgpp.DataVector(vanishing_front(nodes.array()))
    pysgpp.createOperationHierarchisation(grid).doHierarchisation(alpha)
    return grid, alpha


def tasmanian_regular(level):
    from sgtesting.interop import BOXES, vanishing_front
    from sgtesting.tasmanian_grids import make

    return make("localp-boundary", level, BOXES[0], vanishing_front)


def write_files(library, grid, paths):
    """{format: seconds} of the library writing `grid` (SG++: (grid, alpha)) in each of its formats."""
    start = time.perf_counter()
    if library == "sgpp":
        with open(paths["grid"], "w") as f:
            f.write(grid[0].serialize())
        grid[1].toFile(paths["surpluses"])
        return {"ascii": time.perf_counter() - start}
    seconds = {}
    for name in FORMATS["tasmanian"]:
        start = time.perf_counter()
        grid.write(paths[name], bUseBinaryFormat=name == "binary")
        seconds[name] = time.perf_counter() - start
    return seconds


def grid_size(library, grid):
    return grid[0].getSize() if library == "sgpp" else grid.getNumPoints()


def write_ladder(case):
    """Regular grids of rising level, each built and written over the last one's files, until the next
    would take longer than the budget (a level has at least twice the points of the one below)."""
    for module in ("sgtesting.interop", "pysgpp" if case["library"] == "sgpp" else "sgtesting.tasmanian_grids"):
        importlib.import_module(module)  # imported before anything is timed
    build = sgpp_regular if case["library"] == "sgpp" else tasmanian_regular
    paths = grid_paths(case["folder"], case["library"], "regular")
    ladder = []
    for level in range(case["start_level"], case["max_level"] + 1):
        start = time.perf_counter()
        grid = build(level)
        build_s = time.perf_counter() - start
        write_s = write_files(case["library"], grid, paths)
        total = build_s + sum(write_s.values())
        ladder.append(
            {
                "level": level,
                "points": grid_size(case["library"], grid),
                "build_s": build_s,
                "write_s": write_s,
                "total_s": total,
                "file_bytes": {k: os.path.getsize(p) for k, p in paths.items()},
            }
        )
        grid = None  # freed before the next level is built
        growth = max(2.0, total / ladder[-2]["total_s"]) if len(ladder) > 1 else 2.0
        if total * growth > case["budget_s"]:
            break
    bu.emit_case({"ladder": ladder, "paths": paths})


def library_read(library, paths):
    """The library's own reading of its files; returns the grid (SG++: (grid, alpha))."""
    if library == "sgpp":
        import pysgpp

        with open(paths["grid"]) as f:
            grid = pysgpp.Grid.unserialize(f.read())
        return grid, pysgpp.DataVector.fromFile(paths["surpluses"])
    import Tasmanian

    grid = Tasmanian.TasmanianSparseGrid()
    grid.read(paths["path"])
    return grid


def our_read(library, paths):
    import sparsegrid

    if library == "sgpp":
        return sparsegrid.read_sgpp(paths["grid"], paths["surpluses"])
    return sparsegrid.read_tasmanian(paths["path"])


def what_was_read(library, reader, grid):
    """The points we read and whether they make a regular grid, or the points (and SG++'s surpluses)
    the library read."""
    if reader == "ours":
        return {"points": grid.num_points, "regular": grid.is_regular}
    if library == "sgpp":
        return {"points": grid[0].getSize(), "surpluses": grid[1].getSize()}
    return {"points": grid.getNumPoints()}


def read_case(case):
    """Median read time and the peak RSS above the RSS before reading. The first, untimed read imports
    what reading needs and brings the files into the page cache for every repeat."""
    read = our_read if case["reader"] == "ours" else library_read
    result = what_was_read(case["library"], case["reader"], read(case["library"], case["paths"]))
    bu.reset_peak_rss()
    before = bu.status_bytes("VmRSS")
    seconds, times = bu.median_seconds(lambda: read(case["library"], case["paths"]), case["repeat"])
    result.update(seconds=seconds, times_s=times, peak_rss_delta_bytes=bu.status_bytes("VmHWM") - before)
    bu.emit_case(result)


def adaptive_case(case):
    """The library refines a linear grid with boundary around the front; its file for our reader."""
    from sgtesting.sgpp_grids import refined as sgpp_refined
    from sgtesting.tasmanian_grids import refined as tasmanian_refined

    paths = grid_paths(case["folder"], case["library"], "adaptive")
    start = time.perf_counter()
    if case["library"] == "sgpp":
        grid = sgpp_refined(True, steps=case["rounds"])
    else:
        grid = tasmanian_refined("localp-boundary", rounds=case["rounds"])
    build_s = time.perf_counter() - start
    write_files(case["library"], grid, paths)
    bu.emit_case({"points": grid_size(case["library"], grid), "refine_s": build_s, "paths": paths})


def evaluate_case(case):
    """The library's evaluation rate at the random points (OMP_NUM_THREADS set by the parent); its
    values go to `values_path` for the parent to compare."""
    x = random_points(case["points"])
    grid = library_read(case["library"], case["paths"])
    if case["library"] == "sgpp":
        import pysgpp

        grid, alpha = grid
        points = pysgpp.DataMatrix(x)  # the operation keeps a reference, not a copy: keep it alive
        evaluation = pysgpp.createOperationMultipleEval(grid, points)
        result = pysgpp.DataVector(len(x))
        seconds = bu.median_seconds(lambda: evaluation.eval(alpha, result), case["repeat"])[0]
        values = result.array()
    else:
        seconds = bu.median_seconds(lambda: grid.evaluateBatch(x), case["repeat"])[0]
        values = grid.evaluateBatch(x)[:, 0]
    np.save(case["values_path"], values)
    bu.emit_case({"points_per_s": len(x) / seconds})


CHILD_CASES = {"write": write_ladder, "read": read_case, "adaptive": adaptive_case, "evaluate": evaluate_case}


# --- in the parent ------------------------------------------------------------------------------
def child(case, threads=None):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads)) if threads else None
    return bu.run_case(SCRIPT, case, env=env)


def read_paths(library, paths, fmt):
    return paths if library == "sgpp" else {"path": paths[fmt]}


def reading(library, folder, config):
    """The write ladder of `library` and, per format, our read and its read of the largest files."""
    written = child(
        {
            "kind": "write",
            "library": library,
            "folder": folder,
            "start_level": 4,
            "max_level": config["max_level"],
            "budget_s": config["write_budget_s"],
        }
    )
    top = written["ladder"][-1]
    cases = []
    for fmt in FORMATS[library]:
        paths = read_paths(library, written["paths"], fmt)
        base = {"kind": "read", "library": library, "paths": paths, "repeat": config["repeat"]}
        ours, theirs = child(dict(base, reader="ours")), child(dict(base, reader="library"))
        file_bytes = sum(top["file_bytes"].values()) if library == "sgpp" else top["file_bytes"][fmt]
        cases.append(
            {
                "library": library,
                "format": fmt,
                "level": top["level"],
                "points_in_file": top["points"],
                "file_bytes": file_bytes,
                "library_build_s": top["build_s"],
                "library_write_s": top["write_s"][fmt],
                "read_s": ours["seconds"],
                "read_times_s": ours["times_s"],
                "peak_rss_delta_bytes": ours["peak_rss_delta_bytes"],
                "points_read": ours["points"],
                "read_as_regular": ours["regular"],
                "library_read": theirs,
                "library_read_over_ours": theirs["seconds"] / ours["seconds"],
            }
        )
        print(
            f"bench_interop: read {library} {fmt} level {top['level']} ({top['points']} points): "
            f"{ours['seconds']:.3f} s, library {theirs['seconds']:.3f} s",
            file=sys.stderr,
            flush=True,
        )
    return written["ladder"], cases


def evaluation(library, folder, config, threads):
    """Our evaluation of the library's adaptive grid against the library's, thread for thread."""
    made = child({"kind": "adaptive", "library": library, "folder": folder, "rounds": config["refine_rounds"]})
    paths = read_paths(library, made["paths"], "binary")
    grid = our_read(library, paths)
    x = random_points(config["points"])
    ours = {
        str(t): len(x) / bu.median_seconds(lambda: grid.evaluate(x, threads=t), config["repeat"])[0] for t in threads
    }
    library_threads = threads if library == "tasmanian" else [1]
    values_path = os.path.join(folder, f"{library}_values.npy")
    theirs = {
        str(t): child(
            {
                "kind": "evaluate",
                "library": library,
                "paths": paths,
                "points": len(x),
                "repeat": config["repeat"],
                "values_path": values_path,
            },
            threads=t,
        )["points_per_s"]
        for t in library_threads
    }
    embedding = grid.to_regular()
    embedded = {
        str(t): len(x) / bu.median_seconds(lambda: embedding.evaluate(x, threads=t), config["repeat"])[0]
        for t in threads
    }
    values, reference = grid.evaluate(x), np.load(values_path)
    difference = float(np.abs(values - reference).max())
    entry = {
        "library": library,
        "rounds": config["refine_rounds"],
        "points_in_file": made["points"],
        "refine_s": made["refine_s"],
        "points_read": grid.num_points,
        "max_level": grid.max_level,
        "embedding_level": embedding.level,
        "embedding_points": embedding.num_points,
        "bounds": grid.bounds,
        "points": len(x),
        "points_per_s": ours,
        "embedding_points_per_s": embedded,
        "library_method": "OperationMultipleEval" if library == "sgpp" else "evaluateBatch",
        "library_points_per_s": theirs,
        "speedup": {t: ours[t] / rate for t, rate in theirs.items()},
        "max_abs_difference": difference,
        "max_relative_difference": difference / max(float(np.abs(reference).max()), 1e-300),
    }
    print(
        f"bench_interop: evaluate {library} adaptive ({made['points']} points, embedding level {embedding.level}): "
        f"ours {ours}, library {theirs} points/s",
        file=sys.stderr,
        flush=True,
    )
    return entry, grid


def render_entry(grid, entry, config, threads):
    """Frame time of our render of the adaptive grid; the library's time for as many samples at its rate."""
    import sparsegrid
    from sgtesting.interop import camera_matrix

    width, height = config["image"]
    values = grid.nodal_values()
    box = min(hi - lo for lo, hi in grid.bounds)
    options = dict(
        tf_range=(float(values.min()), float(values.max())),
        tf_table=np.array(TRANSFER_TABLE),
        unit_distance=box / 8,
        step=box / config["steps_per_box"],
    )
    view = camera_matrix(grid.bounds, width, height)
    frame_s, stats = {}, {}
    for t in threads:
        frame_s[str(t)] = bu.median_seconds(
            lambda: stats.update(sparsegrid.render(grid, view, width, height, threads=t, **options)[2]),
            config["repeat"],
        )[0]
    library_s = {t: stats["samples"] / rate for t, rate in entry["library_points_per_s"].items()}
    return {
        "library": entry["library"],
        "image": config["image"],
        "step": options["step"],
        "evaluation": stats["evaluation"],
        "rays": stats["rays"],
        "samples": stats["samples"],
        "frame_s": frame_s,
        "library_samples_s": library_s,
        "library_over_frame": {t: s / frame_s[t] for t, s in library_s.items()},
    }


def label(library):
    return LIBRARIES[library].split()[0]


def threads_text(t):
    return f"{t} thread{'s' * (t != '1')}"


def millions(count):
    return f"{count / 1e6:.2g}M"


def grouped_bars(ax, groups, bars, log=True):
    """Bars side by side per group: bars is [(label, value of a group)]; a missing value leaves a gap."""
    width = 0.8 / len(bars)
    at = np.arange(len(groups))
    for k, (name, value) in enumerate(bars):
        ax.bar(at + (k - (len(bars) - 1) / 2) * width, [value(g) for g in groups], width, label=name)
    ax.set_xticks(at)
    if log:
        ax.set_yscale("log")
        low, high = ax.get_ylim()
        ax.set_ylim(low, high * (high / low) ** 0.35)  # room for the legend above the bars
    else:
        ax.set_ylim(top=ax.get_ylim()[1] * 1.3)
    ax.legend(fontsize=8, ncol=2, loc="upper left")
    ax.grid(True, axis="y", which="both", alpha=0.3)


def plot_reading(time_ax, memory_ax, cases):
    names = [
        f"{label(c['library'])} {c['format']}, level {c['level']}\n{millions(c['points_in_file'])} points "
        f"in the file,\nread as {'a regular grid' if c['read_as_regular'] else 'an adaptive grid'}"
        for c in cases
    ]
    grouped_bars(
        time_ax,
        cases,
        [
            ("SparseGridVis read_sgpp / read_tasmanian", lambda c: c["read_s"]),
            ("the library's own read", lambda c: c["library_read"]["seconds"]),
        ],
    )
    time_ax.set_ylabel("read time, seconds (median)")
    time_ax.set_title("Reading the largest files each library wrote", fontsize=10)
    mib = 2.0**20
    grouped_bars(
        memory_ax,
        cases,
        [
            ("SparseGridVis read", lambda c: c["peak_rss_delta_bytes"] / mib),
            ("the library's own read", lambda c: c["library_read"]["peak_rss_delta_bytes"] / mib),
            ("file size", lambda c: c["file_bytes"] / mib),
        ],
        log=False,
    )
    memory_ax.set_ylabel("MiB")
    memory_ax.set_title("Peak RSS of one read, above the RSS before it", fontsize=10)
    for ax in (time_ax, memory_ax):
        ax.set_xticklabels(names, fontsize=8)


def plot_evaluation(ax, report):
    grids, threads = report["evaluation"]["grids"], [str(t) for t in report["threads"]]
    bars = [(f"SparseGridVis, {threads_text(t)}", lambda g, t=t: g["points_per_s"][t]) for t in threads]
    bars += [(f"its embedding, {threads_text(t)}", lambda g, t=t: g["embedding_points_per_s"][t]) for t in threads]
    bars += [
        (f"the library, {threads_text(t)}", lambda g, t=t: g["library_points_per_s"].get(t, np.nan)) for t in threads
    ]
    grouped_bars(ax, grids, bars)
    ax.set_xticklabels(
        [
            f"{label(g['library'])} adaptive grid, {g['points_in_file']} points\n(embedding level "
            f"{g['embedding_level']}, {g['embedding_points']} points)"
            for g in grids
        ],
        fontsize=8,
    )
    ax.set_ylabel("points / s")
    ax.set_title(f"Evaluation at {report['evaluation']['points']} random points (SG++ is single-threaded)", fontsize=10)


def plot_rendering(ax, renders):
    rows = [(r, t) for r in renders for t in r["frame_s"]]
    grouped_bars(
        ax,
        rows,
        [
            ("SparseGridVis frame", lambda row: row[0]["frame_s"][row[1]]),
            ("the library evaluating as many samples", lambda row: row[0]["library_samples_s"].get(row[1], np.nan)),
        ],
    )
    ax.set_xticklabels(
        [f"{label(r['library'])} grid\n{threads_text(t)}\n{millions(r['samples'])} samples" for r, t in rows],
        fontsize=8,
    )
    ax.set_ylabel("seconds per frame (median)")
    w, h = renders[0]["image"]
    ax.set_title(f"Emission-absorption frame {w}x{h} (SG++: 1 thread only)", fontsize=10)


def plot(report, path):
    plt = bu.pyplot()
    fig, ((read_ax, memory_ax), (eval_ax, render_ax)) = plt.subplots(2, 2, figsize=(12, 9))
    plot_reading(read_ax, memory_ax, report["reading"]["cases"])
    plot_evaluation(eval_ax, report)
    plot_rendering(render_ax, report["rendering"])
    m = report["machine"]
    fig.suptitle(
        f"SG++ 3.3.1 and Tasmanian 8.3 grids in SparseGridVis ({report['mode']} mode) on {m['cpu']}, "
        f"{m['usable_cores']} cores",
        fontsize=11,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its section of docs/PERFORMANCE.md, and the check of its results
def section(r, data):
    """Reading the libraries' files, evaluating and rendering their adaptive grids."""
    r.heading("SG++ and Tasmanian grids")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/interop.json`, from `bench_interop.py`)", "")
        return
    c, threads = data["config"], [str(t) for t in data["threads"]]
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        "Each library wrote regular grids of rising level (SG++ linearBoundary, Tasmanian localp-boundary) "
        f"until the next would take more than {ru.sec(c['write_budget_s'])} to build and write; the largest "
        "files are read by us and by the library, each read in a process of its own (peak RSS above the "
        f"RSS before the read; times median of {c['repeat']}). Every grid loads as exactly its points: "
        "a regular grid when they make one, else an adaptive grid.",
        "",
    )
    rows = [
        [
            f"{e['library']} {e['format']}",
            e["level"],
            e["points_in_file"],
            ru.size(e["file_bytes"]),
            f"{ru.sec(e['library_write_s'])} (build {ru.sec(e['library_build_s'])})",
            f"{'regular' if e['read_as_regular'] else 'adaptive'} ({e['points_read']})",
            ru.sec(e["read_s"]),
            ru.size(e["peak_rss_delta_bytes"]),
            ru.sec(e["library_read"]["seconds"]),
            ru.size(e["library_read"]["peak_rss_delta_bytes"]),
        ]
        for e in data["reading"]["cases"]
    ]
    r.add(
        *ru.table(
            [
                "file",
                "level",
                "points in the file",
                "file size",
                "library's write (build)",
                "read as (points)",
                "our read",
                "our peak RSS",
                "library's read",
                "library's peak RSS",
            ],
            rows,
        )
    )
    r.add(
        f"Adaptive grids each library refined {c['refine_rounds']} rounds around a sharp front, evaluated at "
        f"{data['evaluation']['points']} random points (Tasmanian with OMP_NUM_THREADS at each of our thread "
        "counts, SG++'s single-threaded OperationMultipleEval against our one thread); a "
        f"{c['image'][0]}x{c['image'][1]} emission-absorption frame of the adaptive grid against the library "
        "evaluating as many samples at its rate.",
        "",
    )
    renders = {e["library"]: e for e in data["rendering"]}
    rows = []
    for g in data["evaluation"]["grids"]:
        f = renders[g["library"]]
        for t in threads:
            theirs = g["library_points_per_s"].get(t)
            rows.append(
                [
                    g["library"],
                    g["points_in_file"],
                    f"{g['embedding_level']} ({g['embedding_points']})",
                    t,
                    f"{g['points_per_s'][t]:.3g} (embedding {g['embedding_points_per_s'][t]:.3g})",
                    f"{theirs:.3g} ({g['speedup'][t]:.1f}x)" if theirs else "",
                    f"{g['max_relative_difference']:.2g}",
                    ru.sec(f["frame_s"][t]),
                    f"{ru.sec(f['library_samples_s'][t])} ({f['library_over_frame'][t]:.1f}x)" if theirs else "",
                ]
            )
    r.add(
        *ru.table(
            [
                "grid",
                "points",
                "embedding level (points)",
                "threads",
                "our points/s (its embedding's)",
                "library points/s (ours / library)",
                "max relative difference",
                "our frame",
                "library for as many samples (library / ours)",
            ],
            rows,
        )
    )
    r.image("interop.png", "SG++ and Tasmanian grids")


def check_results(data):
    """What interop.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert bu.finite(data), "a number is not finite"
    threads = [str(t) for t in data["threads"]]
    check_reading(data["reading"], data["config"]["repeat"])
    grids = data["evaluation"]["grids"]
    assert [g["library"] for g in grids] == ["sgpp", "tasmanian"], "evaluation.grids"
    for g in grids:
        library = g["library"]
        assert 0 < g["points_in_file"] == g["points_read"] <= g["embedding_points"], (library, "points")
        assert g["points"] == data["evaluation"]["points"], (library, "points")
        assert sorted(g["points_per_s"]) == sorted(threads), (library, "points_per_s")
        assert all(v > 0 for v in g["points_per_s"].values()), (library, "points_per_s")
        assert sorted(g["embedding_points_per_s"]) == sorted(threads), (library, "embedding_points_per_s")
        expected = ["1"] if library == "sgpp" else threads  # SG++ single-threaded, Tasmanian thread for thread
        assert sorted(g["library_points_per_s"]) == sorted(expected) == sorted(g["speedup"]), (library, "speedup")
        assert all(v > 0 for v in g["library_points_per_s"].values()), (library, "library_points_per_s")
        assert g["max_relative_difference"] <= 1e-12, (library, "max_relative_difference")
    for f, g in zip(data["rendering"], grids):
        assert f["library"] == g["library"] and 0 < f["rays"] <= f["samples"], (g["library"], "rendering")
        assert sorted(f["frame_s"]) == sorted(threads), (g["library"], "rendering.frame_s")
        assert all(v > 0 for v in f["frame_s"].values()), (g["library"], "rendering.frame_s")
        assert sorted(f["library_samples_s"]) == sorted(g["library_points_per_s"]), (g["library"], "library_samples_s")


def check_reading(reading, repeat):
    ladders, cases = reading["ladders"], reading["cases"]
    assert [(c["library"], c["format"]) for c in cases] == [
        ("sgpp", "ascii"),
        ("tasmanian", "ascii"),
        ("tasmanian", "binary"),
    ], "reading.cases"
    for library, ladder in ladders.items():
        levels = [e["level"] for e in ladder]
        assert levels == list(range(4, levels[-1] + 1)), (library, "ladder levels")
        assert all(a["points"] < b["points"] for a, b in zip(ladder, ladder[1:])), (library, "ladder points")
    for c in cases:
        case = (c["library"], c["format"])
        top = ladders[c["library"]][-1]
        assert c["level"] == top["level"] and c["points_in_file"] == top["points"] > 0, (case, "the largest file")
        # The library and we read back as many points as it wrote (SG++'s regular grids are ours).
        assert c["library_read"]["points"] == c["points_in_file"] == c["points_read"], (case, "points read")
        assert c["library_read"].get("surpluses", c["points_in_file"]) == c["points_in_file"], (case, "surpluses")
        assert c["read_as_regular"] == (c["library"] == "sgpp"), (case, "read_as_regular")
        assert c["file_bytes"] > 0 and c["library_write_s"] > 0 and c["read_s"] > 0, (case, "bytes, times")
        assert c["library_read"]["seconds"] > 0 and len(c["read_times_s"]) == repeat, (case, "read times")


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "a write budget of 60 s per grid", argv, child_cases=True)
    if args.case:
        case = json.loads(args.case)
        CHILD_CASES[case["kind"]](case)
        return 0
    config = MODES[mode]
    threads = thread_counts()
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)
    report.update(config=config, threads=threads, libraries=LIBRARIES)
    start, cpu_start = time.perf_counter(), bu.cpu_snapshot()
    with tempfile.TemporaryDirectory(prefix="bench_interop_") as folder:
        ladders, cases = {}, []
        for library in LIBRARIES:
            ladders[library], done = reading(library, folder, config)
            cases += done
        report["reading"] = {"ladders": ladders, "cases": cases}
        grids, renders = [], []
        for library in LIBRARIES:
            entry, grid = evaluation(library, folder, config, threads)
            grids.append(entry)
            renders.append(render_entry(grid, entry, config, threads))
        report["evaluation"] = {"points": config["points"], "grids": grids}
        report["rendering"] = renders
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "interop.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
