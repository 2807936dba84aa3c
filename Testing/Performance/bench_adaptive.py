#!/usr/bin/env python3
"""Adaptive grids: memory and evaluation against SG++ and Tasmanian, a scene no regular grid holds, and
the regular path before and after adaptive grids.

1. Depth. Closed point sets refined `depth` levels deep around each of `sources` random points (per
   point every 1D ancestor, tensor products within the level sum depth + 2; the union of them all)
   interpolate a sum of Gaussians there. Per depth: points, memory per point (surpluses and the index
   of the hats), and evaluation at uniform random points and at points clustered at every scale around
   the sources by us, by SG++ (OperationMultipleEval) and by Tasmanian (evaluateBatch), all on one
   thread (OMP_NUM_THREADS=1 before Tasmanian loads).
2. Scene. The point-source scene refined from level 3 (sparsegrid.adaptive_scene): its points, memory
   and the smallest regular grid that would hold it, against the machine's memory; the interpolant's
   error against the analytic field; an emission-absorption frame by direct evaluation and by the
   incremental walker (1 thread and all), each one's difference to the walker's frame at half the
   step, and previews after the first 1/64 and 1/16 of the rays.
3. Libraries' own grids. Grids Tasmanian refines itself (localp, localp-zero and localp-boundary:
   surplus refinement around a non-dyadic point, structure at widths 0.1 to 1e-4) and SG++ refines
   (linear boundary, around a sharp front), read by our readers, evaluated at uniform points and
   near the refined spot by us and by the library that made them, one thread each.
4. Regular path. BenchRegularPath.cxx compiled with the same flags against the cores of the commit
   before adaptive grids (BASE) and of this tree; level-12 evaluation and per-ray times, alternating,
   medians of `repeat` runs, as ratios after / before.
Writes results/adaptive.json and results/adaptive.png.
Usage: bench_adaptive.py [--full | --tiny] [--out DIR]
"""

import json
import os
import subprocess
import sys
import tempfile
import time

if __name__ == "__main__":  # not when report.py or the tests import it for its report section or check
    os.environ["OMP_NUM_THREADS"] = "1"  # Tasmanian's OpenMP reads it when the library loads

import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "adaptive grids"  # its results' "benchmark"
RESULTS_FILE = "adaptive.json"

BASE = "355e38d"  # the last commit before adaptive grids (issue #15)
EVALUATIONS = ("direct", "incremental")
MODES = {
    "full": {
        "depths": [12, 16, 20, 24],
        "sources": 400,
        "points": 20000,
        "scene": (1e-3, 400000),
        "image": [256, 192],
        "regular": {"level": 12, "points": 200000, "image": [128, 96], "repeat": 5},
        "libraries": {"max_points": 60000, "level_limit": 18, "sgpp_steps": 12},
        "repeat": 3,
    },
    "standard": {
        "depths": [12, 16, 20, 24],
        "sources": 200,
        "points": 10000,
        "scene": (1e-3, 200000),
        "image": [64, 48],
        "regular": {"level": 12, "points": 100000, "image": [96, 72], "repeat": 5},
        "libraries": {"max_points": 30000, "level_limit": 16, "sgpp_steps": 10},
        "repeat": 3,
    },
    "tiny": {
        "depths": [6, 8],
        "sources": 4,
        "points": 500,
        "scene": (1e-2, 8000),
        "image": [24, 18],
        "regular": {"level": 5, "points": 2000, "image": [16, 12], "repeat": 1},
        "libraries": {"max_points": 1500, "level_limit": 8, "sgpp_steps": 2},
        "repeat": 1,
    },
}


def source_centres(count):
    """The same random points in every run, inside the unit cube."""
    return np.random.default_rng(3).uniform(0.05, 0.95, (count, 3))


def gaussians(unit, centres, width=0.02):
    """A sum of Gaussians of `width` at the centres, at the points `unit`."""
    values = np.zeros(len(unit))
    for c in centres:
        values += np.exp(-0.5 * ((unit - c) ** 2).sum(axis=1) / width**2)
    return values


def point_sources(centres, depth):
    """Levels and indices of the union of the closed sets refined `depth` levels deep around each
    centre (no boundary): every 1D ancestor per axis, tensor products within the level sum depth + 2."""
    levels = np.arange(1, depth + 1)
    triples = np.array([(a, b, c) for a in levels for b in levels for c in levels if a + b + c <= depth + 2])
    rows = []
    for centre in centres:
        index = np.minimum((centre[None, :] * 2.0**triples).astype(np.int64) | 1, 2**triples - 1)
        rows.append(np.concatenate([triples, index], axis=1))
    unique = np.unique(np.concatenate(rows), axis=0)
    return unique[:, :3], unique[:, 3:]


def rate(work, count, repeat):
    return count / bu.median_seconds(work, repeat)[0]


def depth_entry(depth, config, rng):
    import pysgpp
    import sparsegrid

    centres = source_centres(config["sources"])
    levels, indices = point_sources(centres, depth)
    start = time.perf_counter()
    nodes = np.ldexp(indices.astype(float), -levels)
    grid = sparsegrid.SparseGrid.from_points(levels, indices, gaussians(nodes, centres[:8]))
    grid.hierarchize(threads=1)
    build_s = time.perf_counter() - start
    count = config["points"]
    uniform = rng.random((count, 3))
    spread = 2.0 ** -rng.integers(0, depth, (count, 1))
    near = np.clip(centres[rng.integers(0, len(centres), count)] + spread * rng.uniform(-1, 1, (count, 3)), 0, 1)
    entry = {
        "depth": depth,
        "sources": len(centres),
        "points": grid.num_points,
        "closed": grid.is_closed,
        "build_s": build_s,
        "memory_bytes": grid.memory_bytes,
        "bytes_per_point": grid.memory_bytes / grid.num_points,
    }
    sgpp_grid, alpha = sparsegrid.to_sgpp(grid)
    tasmanian = sparsegrid.to_tasmanian(grid)
    for name, x in (("uniform", uniform), ("near", near)):
        ours = grid.evaluate(x, threads=1)
        matrix = pysgpp.DataMatrix(x)  # the operation keeps a reference: keep it alive
        operation = pysgpp.createOperationMultipleEval(sgpp_grid, matrix)
        result = pysgpp.DataVector(len(x))
        operation.eval(alpha, result)
        theirs = {"sgpp": np.array(result.array()), "tasmanian": tasmanian.evaluateBatch(x)[:, 0]}
        scale = max(float(np.abs(ours).max()), 1e-300)
        entry[name] = {
            "ours_points_per_s": rate(lambda: grid.evaluate(x, threads=1), len(x), config["repeat"]),
            "sgpp_points_per_s": rate(lambda: operation.eval(alpha, result), len(x), config["repeat"]),
            "tasmanian_points_per_s": rate(lambda: tasmanian.evaluateBatch(x), len(x), config["repeat"]),
            "max_relative_difference": {k: float(np.abs(v - ours).max()) / scale for k, v in theirs.items()},
        }
    print(
        f"bench_adaptive: depth {depth}, {grid.num_points} points, {entry['bytes_per_point']:.1f} B/point, "
        f"near: ours {entry['near']['ours_points_per_s']:.3g}, SG++ {entry['near']['sgpp_points_per_s']:.3g}, "
        f"Tasmanian {entry['near']['tasmanian_points_per_s']:.3g} points/s",
        file=sys.stderr,
        flush=True,
    )
    return entry


SPOT = np.array([0.3141, 0.5926, 0.5358])  # where the libraries refine: no dyadic point
TASMANIAN_RULES = ("localp", "localp-zero", "localp-boundary")


def spot_field(unit):
    """Gaussians of widths 0.1 to 1e-4 at SPOT: surplus refinement goes deep around it."""
    r2 = ((unit - SPOT) ** 2).sum(axis=1)
    return sum(np.exp(-r2 / w**2) for w in (0.1, 1e-2, 1e-3, 1e-4))


def tasmanian_refined(rule, config):
    """Tasmanian's own surplus refinement of spot_field from depth 3, until max_points."""
    import Tasmanian

    grid = Tasmanian.makeLocalPolynomialGrid(3, 1, 3, 1, rule)
    grid.loadNeededPoints(spot_field(grid.getNeededPoints()).reshape(-1, 1))
    limits = [config["level_limit"]] * 3
    while grid.getNumPoints() < config["max_points"]:
        grid.setSurplusRefinement(1e-3, 0, "classic", limits)
        if grid.getNumNeeded() == 0:
            break
        grid.loadNeededPoints(spot_field(grid.getNeededPoints()).reshape(-1, 1))
    grid.clearRefinement()
    return grid


def library_cases(config):
    """Each library's own refined grids, as (library, rule, our grid, its evaluation of points)."""
    import pysgpp
    import sparsegrid
    from sgtesting.sgpp_grids import refined as sgpp_refined

    cases = []
    for rule in TASMANIAN_RULES:
        theirs = tasmanian_refined(rule, config["libraries"])
        cases.append(
            ("Tasmanian", rule, sparsegrid.from_tasmanian(theirs), lambda x, g=theirs: g.evaluateBatch(x)[:, 0])
        )
    grid, alpha = sgpp_refined(True, steps=config["libraries"]["sgpp_steps"])

    def sgpp_eval(x, grid=grid, alpha=alpha):
        matrix = pysgpp.DataMatrix(x)  # the operation keeps a reference: keep it alive
        result = pysgpp.DataVector(len(x))
        pysgpp.createOperationMultipleEval(grid, matrix).eval(alpha, result)
        return np.array(result.array())

    cases.append(("SG++", "linear boundary", sparsegrid.from_sgpp(grid, alpha), sgpp_eval))
    return cases


def library_entries(config, rng):
    """Ours against the library that refined the grid, at uniform points and near where it refined
    (SPOT for Tasmanian's, the front x = 0.37 for SG++'s)."""
    count, entries = config["points"], []
    for library, rule, grid, theirs in library_cases(config):
        uniform = rng.random((count, 3))
        spread = 2.0 ** -rng.integers(0, config["libraries"]["level_limit"], (count, 1))
        centre = SPOT if library == "Tasmanian" else np.array([0.37, 0.5, 0.5])
        near = np.clip(centre + spread * rng.uniform(-1, 1, (count, 3)), 0, 1)
        entry = {
            "library": library,
            "rule": rule,
            "points": grid.num_points,
            "closed": grid.is_closed,
            "bytes_per_point": grid.memory_bytes / grid.num_points,
        }
        for name, x in (("uniform", uniform), ("near", near)):
            ours = grid.evaluate(x, threads=1)
            scale = max(float(np.abs(ours).max()), 1e-300)
            entry[name] = {
                "ours_points_per_s": rate(lambda: grid.evaluate(x, threads=1), count, config["repeat"]),
                "theirs_points_per_s": rate(lambda: theirs(x), count, config["repeat"]),
                "max_relative_difference": float(np.abs(theirs(x) - ours).max()) / scale,
            }
        print(
            f"bench_adaptive: {library} {rule}, {grid.num_points} points, ours / theirs: "
            f"near {entry['near']['ours_points_per_s'] / entry['near']['theirs_points_per_s']:.2f}, "
            f"uniform {entry['uniform']['ours_points_per_s'] / entry['uniform']['theirs_points_per_s']:.2f}",
            file=sys.stderr,
            flush=True,
        )
        entries.append(entry)
    return entries


def regular_bytes(levels):
    """Coefficient bytes of the smallest regular grid with boundary holding these levels; beyond the
    largest level the closed form of the count without boundary, a lower bound."""
    import sparsegrid

    n = int(np.maximum(levels, 1).sum(axis=1).max()) - 2
    if n <= sparsegrid.MAX_LEVEL:
        return n, 8.0 * sparsegrid.point_count(n, True)
    return n, 8.0 * (2.0 ** (n - 1) * (n * n - n + 2) - 1)


def scene_entry(config, threads, rng):
    import sparsegrid
    from sgtesting.interop import camera_matrix

    threshold, max_points = config["scene"]
    start = time.perf_counter()
    grid = sparsegrid.adaptive_scene("point-source", 3, threshold=threshold, max_points=max_points)
    build_s = time.perf_counter() - start
    level, embedding_bytes = regular_bytes(grid.levels)
    centre, width = np.array([0.5, -0.5, 0.0]), 0.001
    probe = np.concatenate([centre + 4 * width * rng.uniform(-1, 1, (2000, 3)), rng.uniform(-1, 1, (2000, 3))])
    exact = np.exp(-0.5 * ((probe - centre) ** 2).sum(axis=1) / width**2)
    error = np.abs(grid.evaluate(probe) - exact)
    w, h = config["image"]
    # Zoomed on the source: a box of 8 widths around it, seen obliquely.
    box = [[c - 4 * width, c + 4 * width] for c in centre]
    view = camera_matrix(box, w, h)
    options = dict(
        tf_range=(0.0, 1.0),
        tf_table=np.array([[0.1, 0.2, 0.9, 0.0], [0.9, 0.8, 0.2, 0.6], [1.0, 0.3, 0.1, 0.9]]),
        unit_distance=4 * width,
        step=width / 2,
    )
    frames, stats, images = {}, {}, {}  # one frame each: a frame is a long measurement
    for evaluation in EVALUATIONS:
        frames[evaluation], stats[evaluation] = {}, {}
        for t in threads:

            def frame():
                image, _, statistics = sparsegrid.render(grid, view, w, h, threads=t, evaluation=evaluation, **options)
                images[evaluation] = image
                stats[evaluation] = statistics

            frames[evaluation][str(t)] = bu.median_seconds(frame, 1)[0]
    image = images["incremental"]
    finer = sparsegrid.render(grid, view, w, h, evaluation="incremental", **dict(options, step=width / 4))[0]

    def to255(rgba):
        return np.clip(np.rint(255 * rgba[..., :3]), 0, 255)

    previews = {}
    for fraction in (64, 16):
        rendered = w * h // fraction
        shown = sparsegrid.preview(image, rendered)
        previews[f"1/{fraction}"] = {"rays": rendered, "errors": bu.image_errors(to255(shown), to255(image))}
    entry = {
        "threshold": threshold,
        "max_points": max_points,
        "points": grid.num_points,
        "closed": grid.is_closed,
        "max_levels": grid.max_levels,
        "build_s": build_s,
        "memory_bytes": grid.memory_bytes,
        "embedding_level": level,
        "embedding_bytes": embedding_bytes,
        "machine_memory_bytes": bu.meminfo_bytes("MemTotal"),
        "embedding_over_machine_memory": embedding_bytes / bu.meminfo_bytes("MemTotal"),
        "max_error_near_source": float(error[:2000].max()),
        "max_error_elsewhere": float(error[2000:].max()),
        "image": [w, h],
        "rays": stats["direct"]["rays"],
        "samples": stats["direct"]["samples"],
        "block_level": stats["incremental"]["block_level"],
        "mean_kept_subspaces": stats["incremental"]["mean_kept_subspaces"],
        "prepare_s": stats["incremental"]["prepare_seconds"],
        "frame_s": frames,
        "incremental_over_direct": {t: frames["incremental"][t] / frames["direct"][t] for t in frames["direct"]},
        "half_step_errors": {e: bu.image_errors(to255(images[e]), to255(finer)) for e in EVALUATIONS},
        "incremental_vs_direct": bu.image_errors(to255(images["incremental"]), to255(images["direct"])),
        "previews": previews,
    }
    print(
        f"bench_adaptive: point-source scene {grid.num_points} points (embedding level {level}, "
        f"{entry['embedding_over_machine_memory']:.3g}x the machine's memory), frame {frames}",
        file=sys.stderr,
        flush=True,
    )
    return entry, image


def regular_entry(config, folder):
    before_src, after_src = bu.cores_of(BASE, os.path.join(folder, "before")), ROOT
    binaries = {}
    main = os.path.join(HERE, "BenchRegularPath.cxx")
    for name, src in (("before", before_src), ("after", after_src)):
        out = os.path.join(folder, "build_" + name)
        os.makedirs(out)
        binaries[name] = bu.compile_against_cores(src, main, out, extra_includes=["Filters/Core/Testing"])
    r = config["regular"]
    args = [str(r["level"]), str(r["points"]), str(r["image"][0]), str(r["image"][1]), "1"]
    runs = {"before": [], "after": []}
    for _ in range(r["repeat"]):  # alternating, so both see the same machine
        for name in ("before", "after"):
            out = subprocess.run([binaries[name], *args], check=True, capture_output=True, text=True).stdout
            runs[name].append(json.loads(out))

    def median(results, key, per):
        return float(np.median([x[key][0] for x in results])) / per

    summary = {}
    for name, results in runs.items():
        rays = results[0]["rays"]
        summary[name] = {
            "evaluate_ns_per_point": 1e9 * median(results, "evaluate_s", r["points"]),
            "direct_us_per_ray": 1e6 * median(results, "render_direct_s", rays),
            "incremental_us_per_ray": 1e6 * median(results, "render_incremental_s", rays),
            "sums": [results[0][k] for k in ("value_sum", "direct_pixel_sum", "incremental_pixel_sum")],
        }
    before, after = summary["before"], summary["after"]
    summary.update(
        base=BASE,
        level=r["level"],
        points=r["points"],
        image=r["image"],
        repeat=r["repeat"],
        after_over_before={
            k: after[k] / before[k] for k in ("evaluate_ns_per_point", "direct_us_per_ray", "incremental_us_per_ray")
        },
        same_results=after["sums"] == before["sums"],
    )
    print(
        f"bench_adaptive: regular level {r['level']}, after / before: {summary['after_over_before']}",
        file=sys.stderr,
        flush=True,
    )
    return summary


def plot(report, image, path):
    plt = bu.pyplot()
    fig, (depth_ax, memory_ax, frame_ax) = plt.subplots(1, 3, figsize=(15, 4.6))
    rows = report["depths"]
    points = [r["points"] for r in rows]
    for key, name in (
        ("ours", "SparseGridVis"),
        ("sgpp", "SG++ OperationMultipleEval"),
        ("tasmanian", "Tasmanian evaluateBatch"),
    ):
        for where, style in (("near", "o-"), ("uniform", "s--")):
            depth_ax.loglog(points, [r[where][f"{key}_points_per_s"] for r in rows], style, label=f"{name}, {where}")
    for r in rows:
        depth_ax.annotate(f"depth {r['depth']}", (r["points"], r["near"]["ours_points_per_s"]), fontsize=7)
    depth_ax.set_xlabel("points in the grid")
    depth_ax.set_ylabel("points / s, 1 thread")
    depth_ax.set_title("Evaluation of point sets refined around a point", fontsize=10)
    depth_ax.legend(fontsize=7)
    memory_ax.semilogx(points, [r["bytes_per_point"] for r in rows], "o-")
    memory_ax.set_xlabel("points in the grid")
    memory_ax.set_ylabel("bytes per point (surpluses and index)")
    memory_ax.set_title("Memory", fontsize=10)
    memory_ax.set_ylim(0, max(r["bytes_per_point"] for r in rows) * 1.3)
    frame_ax.imshow(np.clip(image[::-1, :, :3] + (1 - image[::-1, :, 3:]) * 0.15, 0, 1))
    s = report["scene"]
    frame_ax.set_title(
        f"point-source: {s['points']} points, embedding level {s['embedding_level']}\n"
        f"({s['embedding_over_machine_memory']:.2g}x this machine's memory)",
        fontsize=9,
    )
    frame_ax.axis("off")
    m = report["machine"]
    fig.suptitle(f"Adaptive grids ({report['mode']} mode) on {m['cpu']}, {m['usable_cores']} cores", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its section of docs/PERFORMANCE.md, and the check of its results
def section(r, data):
    """Point sets by depth against the libraries, the point-source scene, the regular path."""
    r.heading("Adaptive grids")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/adaptive.json`, from `bench_adaptive.py`)", "")
        return
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        f"Closed point sets refined `depth` levels deep around each of {data['config']['sources']} random "
        "points (per point every 1D ancestor, tensor products within the level sum depth + 2; their "
        "union), interpolating a sum of Gaussians; evaluated on one thread each (Tasmanian with "
        "OMP_NUM_THREADS=1) at uniform points and at points clustered at every scale around the sources.",
        "",
    )
    depths_table(r, data["depths"])
    libraries_table(r, data["libraries"])
    scene_text(r, data["scene"])
    regular_path_text(r, data["regular_path"])
    r.image("adaptive.png", "Adaptive grids")


def depths_table(r, depths):
    rows = []
    for e in depths:
        row = [e["depth"], e["points"], f"{e['bytes_per_point']:.1f}"]
        for where in ("near", "uniform"):
            x = e[where]
            row += [
                f"{x['ours_points_per_s']:.3g}",
                f"{x['sgpp_points_per_s']:.3g}",
                f"{x['tasmanian_points_per_s']:.3g}",
            ]
        row.append(f"{max(max(e[w]['max_relative_difference'].values()) for w in ('near', 'uniform')):.2g}")
        rows.append(row)
    r.add(
        *ru.table(
            [
                "depth",
                "points",
                "bytes/point",
                "ours near",
                "SG++ near",
                "Tasmanian near",
                "ours uniform",
                "SG++ uniform",
                "Tasmanian uniform",
                "max relative difference",
            ],
            rows,
        )
    )


def libraries_table(r, cases):
    """The libraries' own refined grids: ours against the library that made them."""
    rows = []
    for c in cases:
        row = [
            f"{c['library']} {c['rule']}",
            c["points"],
            "yes" if c["closed"] else "no",
            f"{c['bytes_per_point']:.1f}",
        ]
        for where in ("near", "uniform"):
            x = c[where]
            row += [
                f"{x['ours_points_per_s']:.3g}",
                f"{x['theirs_points_per_s']:.3g}",
                f"{x['ours_points_per_s'] / x['theirs_points_per_s']:.1f}x",
            ]
        row.append(f"{max(c[w]['max_relative_difference'] for w in ('near', 'uniform')):.2g}")
        rows.append(row)
    r.add(
        "Grids the libraries refined themselves (Tasmanian's surplus refinement around a non-dyadic point "
        "with structure at widths 0.1 to 1e-4, SG++'s around a sharp front), read by our readers and "
        "evaluated by us and by the library that made them, one thread each, near where they are refined "
        "and at uniform points:",
        "",
        *ru.table(
            [
                "grid",
                "points",
                "closed",
                "bytes/point",
                "ours near",
                "library near",
                "ratio",
                "ours uniform",
                "library uniform",
                "ratio",
                "max relative difference",
            ],
            rows,
        ),
    )


def scene_text(r, s):
    """The point-source scene: its size against the smallest regular grid, its errors, frames and previews."""
    frames = {
        e: ", ".join(f"{ru.sec(v)} on {t} thread{'s' * (t != '1')}" for t, v in times.items())
        for e, times in s["frame_s"].items()
    }
    ratios = ", ".join(f"{v:.2g} on {t} thread{'s' * (t != '1')}" for t, v in s["incremental_over_direct"].items())
    half = s["half_step_errors"]
    previews = "; ".join(
        f"after {k} of the rays PSNR {p['errors']['psnr_db']:.1f} dB" for k, p in s["previews"].items()
    )
    r.add(
        f"The point-source scene refined from level 3 (threshold {s['threshold']:g}, at most {s['max_points']} "
        f"points): {s['points']} points, {ru.size(s['memory_bytes'])}, levels up to {s['max_levels']}. The smallest "
        f"regular grid holding it is of level {s['embedding_level']}: {ru.size(s['embedding_bytes'])} of "
        f"coefficients, {s['embedding_over_machine_memory']:.3g} times this machine's memory. Its error "
        f"against the analytic Gaussian: {s['max_error_near_source']:.2g} near the source, "
        f"{s['max_error_elsewhere']:.2g} elsewhere. A {s['image'][0]}x{s['image'][1]} emission-absorption "
        f"frame around the source ({s['samples']} samples): by direct evaluation {frames['direct']}; by the "
        f"incremental walker {frames['incremental']} (incremental / direct: {ratios}; its block table of "
        f"level {s['block_level']}, {s['mean_kept_subspaces']:.0f} subspaces a block on average, is "
        f"included and took {ru.sec(s['prepare_s'])}). Against the walker's frame at half the step: "
        f"direct {half['direct']['max_abs']:.0f}/255, incremental {half['incremental']['max_abs']:.0f}/255 at "
        f"most; the two frames differ by {s['incremental_vs_direct']['max_abs']:.0f}/255 at most. "
        f"Previews: {previews}.",
        "",
    )


def regular_path_text(r, g):
    """The regular path before and after adaptive grids, as ratios after / before."""
    b, a, q = g["before"], g["after"], g["after_over_before"]
    r.add(
        f"The regular path before (commit {g['base']}) and after adaptive grids, the same benchmark compiled "
        f"against both cores and run alternately ({g['repeat']} runs, medians, 1 thread): level-{g['level']} "
        f"evaluation {b['evaluate_ns_per_point']:.0f} -> {a['evaluate_ns_per_point']:.0f} ns/point (after / before "
        f"{q['evaluate_ns_per_point']:.3f}); rays of a {g['image'][0]}x{g['image'][1]} frame, direct "
        f"{b['direct_us_per_ray']:.1f} -> {a['direct_us_per_ray']:.1f} us ({q['direct_us_per_ray']:.3f}), "
        f"incremental {b['incremental_us_per_ray']:.1f} -> {a['incremental_us_per_ray']:.1f} us "
        f"({q['incremental_us_per_ray']:.3f}); the same values and pixels: {g['same_results']}.",
        "",
    )


def check_results(data):
    """What adaptive.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert bu.finite(data), "a number is not finite"
    depths = data["depths"]
    assert [d["depth"] for d in depths] == data["config"]["depths"], "depths"
    assert all(a["points"] < b["points"] for a, b in zip(depths, depths[1:])), "depths: points"
    for d in depths:
        # Surplus, hat numbers, hash table and tree: at most 68 bytes a point (docs/METHOD.md).
        assert d["closed"] and 8 < d["bytes_per_point"] <= 68, (d["depth"], "closed, bytes_per_point")
        for where in ("near", "uniform"):
            x = d[where]
            assert all(v <= 1e-12 for v in x["max_relative_difference"].values()), (d["depth"], where, "difference")
            assert x["ours_points_per_s"] > 0 and x["tasmanian_points_per_s"] > 0, (d["depth"], where, "points_per_s")
    check_scene(data["scene"], data["threads"])
    check_libraries(data["libraries"])
    regular = data["regular_path"]
    assert regular["same_results"], "regular_path.same_results"
    assert sorted(regular["after_over_before"]) == [
        "direct_us_per_ray",
        "evaluate_ns_per_point",
        "incremental_us_per_ray",
    ], "regular_path.after_over_before"
    assert all(v > 0 for v in regular["after_over_before"].values()), "regular_path.after_over_before"


def check_libraries(cases):
    names = [(c["library"], c["rule"]) for c in cases]
    assert names == [("Tasmanian", rule) for rule in TASMANIAN_RULES] + [("SG++", "linear boundary")], "libraries"
    for c in cases:
        assert c["points"] > 0 and c["bytes_per_point"] > 8, (c["rule"], "points, bytes_per_point")
        for where in ("near", "uniform"):
            x = c[where]
            # Deep sums of large surpluses near the spot: the libraries round differently.
            assert x["max_relative_difference"] <= 1e-11, (c["rule"], where, "difference")
            assert x["ours_points_per_s"] > 0 and x["theirs_points_per_s"] > 0, (c["rule"], where, "points_per_s")


def check_scene(scene, threads):
    assert scene["closed"] and scene["points"] <= scene["max_points"], "scene: closed, points"
    assert scene["embedding_bytes"] > 8 * scene["points"], "scene.embedding_bytes"
    for evaluation in EVALUATIONS:
        assert sorted(scene["frame_s"][evaluation]) == sorted(map(str, threads)), ("scene.frame_s", evaluation)
        assert scene["half_step_errors"][evaluation]["max_abs"] <= 255, ("scene.half_step_errors", evaluation)
    # Both exact at the same samples.
    assert scene["incremental_vs_direct"]["max_abs"] <= 1, "scene.incremental_vs_direct"
    assert set(scene["previews"]) == {"1/64", "1/16"}, "scene.previews"


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "a denser scene, larger images and grids", argv)
    config = MODES[mode]
    threads = sorted({1, len(os.sched_getaffinity(0))})
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)
    report.update(config=config, threads=threads)
    start, cpu_start = time.perf_counter(), bu.cpu_snapshot()
    rng = np.random.default_rng(5)
    report["depths"] = [depth_entry(depth, config, rng) for depth in config["depths"]]
    report["scene"], image = scene_entry(config, threads, rng)
    report["libraries"] = library_entries(config, rng)
    with tempfile.TemporaryDirectory(prefix="bench_adaptive_") as folder:
        report["regular_path"] = regular_entry(config, folder)
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, image, os.path.join(args.out, "adaptive.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
