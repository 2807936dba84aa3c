#!/usr/bin/env python3
"""Speed against error of the ray caster's evaluation paths (issue #6).

Writes results/speed.json and results/speed_*.png:
  per_ray      per-ray time of direct vs incremental evaluation over levels and steps (dvr), with the
               largest pixel difference between the two images;
  equal_error  for xray, dvr and iso on the galaxy scene: the frame time each path needs to come
               within 1/255 of the exact image (direct: the coarsest step that reaches it);
  lod          frame time and image error over an eps sweep, global vs blockwise truncation;
The level-16 scene is measured by bench_deep.py.
All times on one thread unless said; medians of --repeat runs.
Usage: bench_speed.py [--full | --tiny] [--repeat N] [--out DIR]
"""

import os
import statistics
import sys
import time

import numpy as np

# sparsegrid is imported where it measures: report.py and the tests import this module without it.

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "speed against error"  # its results' "benchmark"
RESULTS_FILE = "speed.json"

TABLE = np.array([[0, 0, 0, 0], [0.9, 0.5, 0.2, 0.0], [1.0, 0.8, 0.4, 0.6], [1, 1, 1, 1.0]])
CELL_STEPS = [0.125, 0.25, 0.5, 1.0, 2.0, 4.0]


def timed(work, repeat):
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = work()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def difference_255(a, b):
    return float(np.abs(a - b).max() * 255)


def options(mode):
    return dict(
        mode=mode,
        tf_table=TABLE,
        tf_range=(0.0, 1.0),
        unit_distance=0.05,
        xray_scale=1.0,
        iso=[(0.5, (1.0, 0.6, 0.3), 1.0)],
    )


def cell(grid):
    return 2.0 / 2**grid.level  # the scenes live on [-1, 1]^3


def per_ray(levels, size, repeat):
    import sparsegrid
    from sgtesting.rendering import camera_matrix  # the tests' camera: one view for both

    rows = []
    for level in levels:
        # Level 14's direct path is slow: a quarter of the rays, measured once.
        w, h = size if level < 14 else (max(1, size[0] // 2), max(1, size[1] // 2))
        runs = repeat if level < 14 else 1
        matrix = camera_matrix(w, h)
        grid = sparsegrid.scene("galaxy", level)
        for steps in CELL_STEPS:
            entry = {"level": level, "step_cells": steps, "image": [w, h]}
            images = {}
            for name, evaluation, skip in (
                ("direct", "direct", True),
                ("incremental", "incremental", True),
                ("incremental_noskip", "incremental", False),
            ):
                seconds, (rgba, _, stats) = timed(
                    lambda: sparsegrid.render(
                        grid,
                        matrix,
                        w,
                        h,
                        step=steps * cell(grid),
                        evaluation=evaluation,
                        threads=1,
                        skip_empty=skip,
                        **options("dvr"),
                    ),
                    runs,
                )
                entry[f"{name}_us_per_ray"] = stats["seconds"] / stats["rays"] * 1e6
                if evaluation == "incremental":
                    entry["prepare_seconds"] = stats["prepare_seconds"]
                images[name] = rgba
            entry["speedup"] = entry["direct_us_per_ray"] / entry["incremental_us_per_ray"]
            entry["speedup_noskip"] = entry["direct_us_per_ray"] / entry["incremental_noskip_us_per_ray"]
            entry["max_difference_255"] = max(
                difference_255(images["direct"], images[k]) for k in ("incremental", "incremental_noskip")
            )
            rows.append(entry)
            print(
                f"per-ray n={level} step={steps} cells: direct {entry['direct_us_per_ray']:.0f} us, "
                f"incremental {entry['incremental_us_per_ray']:.0f} us ({entry['speedup']:.1f}x), "
                f"without skipping {entry['incremental_noskip_us_per_ray']:.0f} us ({entry['speedup_noskip']:.1f}x), "
                f"max diff {entry['max_difference_255']:.2g}/255",
                flush=True,
            )
    return rows


def frame(grid, matrix, size, repeat, **extra):
    """Render time (the caster's own clock: rays only, not the level-of-detail table), image, stats."""
    import sparsegrid

    extra.setdefault("threads", 1)
    seconds, (rgba, _, stats) = timed(lambda: sparsegrid.render(grid, matrix, *size, **extra), repeat)
    return stats["seconds"], rgba, stats


def equal_error(level, size, repeat):
    """Frame time to reach 1/255 of the exact image, per mode and path."""
    import sparsegrid
    from sgtesting.rendering import camera_matrix

    grid = sparsegrid.scene("galaxy", level)
    matrix = camera_matrix(*size)
    result = {}
    for mode in ("xray", "dvr", "iso"):
        base = options(mode)
        # The exact image: incremental (exact per piece for xray and iso; a 1/8-cell step for dvr).
        fine = 0.125 * cell(grid) if mode == "dvr" else 0.0
        _, reference, _ = frame(grid, matrix, size, 1, evaluation="incremental", step=fine, **base)
        rows = {"direct": [], "incremental": [], "incremental_lod": []}
        for steps in reversed(CELL_STEPS):  # coarsest first
            seconds, rgba, _ = frame(grid, matrix, size, repeat, evaluation="direct", step=steps * cell(grid), **base)
            rows["direct"].append(
                {"step_cells": steps, "seconds": seconds, "max_difference_255": difference_255(rgba, reference)}
            )
        walk_step = 0.0 if mode != "dvr" else None
        for steps in [0.0] if mode != "dvr" else list(reversed(CELL_STEPS)):
            seconds, rgba, stats = frame(
                grid, matrix, size, repeat, evaluation="incremental", step=steps * cell(grid), **base
            )
            rows["incremental"].append(
                {
                    "step_cells": steps,
                    "seconds": seconds,
                    "max_difference_255": difference_255(rgba, reference),
                    "prepare_seconds": stats["prepare_seconds"],
                }
            )
        # Level of detail on top of the incremental path's best step.
        for eps in (1e-2, 3e-3, 1e-3, 3e-4, 1e-4):
            steps = walk_step if walk_step is not None else best_step(rows["incremental"])
            seconds, rgba, stats = frame(
                grid, matrix, size, repeat, evaluation="incremental", step=(steps or 0.0) * cell(grid), eps=eps, **base
            )
            rows["incremental_lod"].append(
                {
                    "eps": eps,
                    "step_cells": steps,
                    "seconds": seconds,
                    "max_difference_255": difference_255(rgba, reference),
                    "mean_kept_subspaces": stats["mean_kept_subspaces"],
                    "prepare_seconds": stats["prepare_seconds"],
                }
            )
        summary = {}
        for path, entries in rows.items():
            good = [e for e in entries if e["max_difference_255"] <= 1.0]
            summary[path] = min(good, key=lambda e: e["seconds"]) if good else None
        if summary["direct"]:
            best = min(e["seconds"] for e in (summary["incremental"], summary["incremental_lod"]) if e)
            summary["speedup_at_equal_error"] = summary["direct"]["seconds"] / best
        result[mode] = {"rows": rows, "best": summary}
        print(
            f"equal error {mode}: "
            + ", ".join(f"{k} {v['seconds']:.2f}s" for k, v in summary.items() if isinstance(v, dict))
            + (f"; speed-up {summary['speedup_at_equal_error']:.1f}x" if "speedup_at_equal_error" in summary else ""),
            flush=True,
        )
    return result


def best_step(entries):
    good = [e for e in entries if e["max_difference_255"] <= 1.0]
    return max(e["step_cells"] for e in good) if good else 0.125


def lod_sweep(level, size, repeat):
    import sparsegrid
    from sgtesting.rendering import camera_matrix

    result = {}
    for scene in ("orbital", "galaxy"):
        grid = sparsegrid.scene(scene, level)
        matrix = camera_matrix(*size)
        base = options("xray")
        exact_seconds, exact, _ = frame(grid, matrix, size, repeat, evaluation="incremental", **base)
        rows = []
        for eps in (1e-4, 1e-3, 3e-3, 1e-2, 3e-2):
            for lod in ("global", "blockwise"):
                seconds, rgba, stats = frame(
                    grid, matrix, size, repeat, evaluation="incremental", eps=eps, lod=lod, **base
                )
                rows.append(
                    {
                        "eps": eps,
                        "lod": lod,
                        "seconds": seconds,
                        "speedup": exact_seconds / seconds,
                        "max_difference_255": difference_255(rgba, exact),
                        "mean_kept_subspaces": stats["mean_kept_subspaces"],
                    }
                )
                print(
                    f"lod {scene} eps={eps:g} {lod}: {seconds:.2f}s ({exact_seconds / seconds:.1f}x), "
                    f"{rows[-1]['max_difference_255']:.2f}/255, {stats['mean_kept_subspaces']:.0f} subspaces",
                    flush=True,
                )
        result[scene] = {"exact_seconds": exact_seconds, "rows": rows}
    return result


def pixels_across_box(matrix, size):
    """Width in pixels of the box's projection: the footprint of one pixel is box / this."""
    corners = np.array([[x, y, z, 1.0] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    clip = corners @ matrix.T
    ndc = clip[:, :2] / clip[:, 3:4]
    return float(max((ndc[:, 0].max() - ndc[:, 0].min()) * size[0], (ndc[:, 1].max() - ndc[:, 1].min()) * size[1]) / 2)


def footprint(level, size, repeat):
    """Does dropping subspaces finer than a pixel change the image? The level-k interpolant of a
    scene is the level-n one without the subspaces above level k (surpluses are hierarchical), so
    rendering the level-k scene measures exactly that truncation."""
    import sparsegrid
    from sgtesting.rendering import camera_matrix

    matrix = camera_matrix(*size)
    across = pixels_across_box(matrix, size)
    result = {"pixels_across_box": across, "pixel_level": float(np.log2(across)), "rows": []}
    for scene in ("orbital", "galaxy"):
        full = sparsegrid.scene(scene, level)
        base = options("dvr")
        step = 0.5 * cell(full)
        exact_seconds, exact, _ = frame(full, matrix, size, repeat, evaluation="incremental", step=step, **base)
        for k in range(max(3, level - 6), level):
            coarse = sparsegrid.scene(scene, k)
            seconds, rgba, _ = frame(coarse, matrix, size, repeat, evaluation="incremental", step=step, **base)
            result["rows"].append(
                {
                    "scene": scene,
                    "level": k,
                    "seconds": seconds,
                    "speedup": exact_seconds / seconds,
                    "max_difference_255": difference_255(rgba, exact),
                }
            )
            print(
                f"footprint {scene}: level {k} of {level} ({across:.0f} pixels across): "
                f"{result['rows'][-1]['max_difference_255']:.1f}/255, {exact_seconds / seconds:.1f}x",
                flush=True,
            )
    return result


def plot(report, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4))
    for level in sorted({r["level"] for r in report["per_ray"]}):
        rows = [r for r in report["per_ray"] if r["level"] == level]
        axes[0].loglog(
            [r["step_cells"] for r in rows], [r["direct_us_per_ray"] for r in rows], "o--", label=f"direct n={level}"
        )
        axes[0].loglog(
            [r["step_cells"] for r in rows],
            [r["incremental_us_per_ray"] for r in rows],
            "s-",
            label=f"incremental n={level}",
        )
    axes[0].set(xlabel="step (finest cells)", ylabel="time per ray (us)", title="dvr, galaxy")
    axes[0].legend(fontsize=7)
    for mode, entry in report["equal_error"].items():
        for path, marker in (("direct", "o--"), ("incremental", "s-"), ("incremental_lod", "^-")):
            rows = entry["rows"][path]
            axes[1].loglog(
                [r["seconds"] for r in rows],
                [max(r["max_difference_255"], 1e-3) for r in rows],
                marker,
                label=f"{mode} {path}",
            )
    axes[1].axhline(1.0, color="gray", lw=0.8)
    axes[1].set(xlabel="frame time (s)", ylabel="max pixel difference (1/255)", title="speed against error")
    axes[1].legend(fontsize=6)
    for scene, entry in report["lod"].items():
        for lod in ("global", "blockwise"):
            rows = [r for r in entry["rows"] if r["lod"] == lod]
            axes[2].loglog(
                [r["eps"] for r in rows],
                [r["seconds"] for r in rows],
                "o-" if lod == "blockwise" else "o--",
                label=f"{scene} {lod}",
            )
    axes[2].set(xlabel="eps", ylabel="frame time (s)", title="level of detail (xray)")
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "speed.png"), dpi=90)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its lines of the headline, its section of docs/PERFORMANCE.md, and the check of its results
def headline(data):
    """Incremental against direct per ray at level 12, and the speed-ups at equal error."""
    if not data:
        return []
    lines = []
    at = [e for e in data["per_ray"] if e["level"] == 12 and e["step_cells"] == 0.5]
    if at:
        e = at[0]
        lines.append(
            f"- **Incremental evaluation** (level-12 galaxy, emission-absorption at half-cell steps): "
            f"{e['incremental_us_per_ray']:.0f} us per ray against {e['direct_us_per_ray']:.0f} us for direct "
            f"evaluation ({e['speedup']:.1f}x; {e['speedup_noskip']:.1f}x without empty-space skipping), "
            f"images within {e['max_difference_255']:.2g}/255."
        )
    gains = [
        f"{mode} {entry['best']['speedup_at_equal_error']:.1f}x"
        for mode, entry in data["equal_error"].items()
        if entry["best"].get("speedup_at_equal_error")
    ]
    if gains:
        lines.append(
            f"- **At equal error** (within 1/255 of the exact image, level-12 galaxy) the incremental and "
            f"level-of-detail paths are faster than the best direct render by: {', '.join(gains)}."
        )
    return lines


def section(r, data):
    """Per-ray cost, frame time at equal error, level of detail and the pixel footprint."""
    r.heading("Speed against error")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/speed.json`, from `bench_speed.py`)", "")
        return
    w, h = data["image"]
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        f"Galaxy scene unless said, {w}x{h} pixels, one thread, median of {data['repeat']}. Steps are in "
        "finest mesh widths 2^-n of the box. _Direct_ evaluates every kept subspace at every sample; "
        "_incremental_ walks the exact cubic pieces between the grid's planes (`--evaluation`), with "
        "empty-space skipping; _LOD_ adds the blockwise `--epsilon` truncation.",
        "",
    )
    per_ray_table(r, data)
    equal_error_table(r, data["equal_error"])
    lod_tables(r, data["lod"])
    if data.get("footprint"):
        footprint_table(r, data["footprint"])
    r.image("speed.png", "speed against error")


def per_ray_table(r, data):
    r.add("### Per-ray cost (emission-absorption)", "")
    images = sorted({tuple(e.get("image", data["image"])) for e in data["per_ray"]}, reverse=True)
    r.add(
        "Ray time only; the level-of-detail table (built once per data set and kept across camera "
        "changes) is the last column. Images: "
        + ", ".join(f"{a}x{b}" for a, b in images)
        + " (the finest level on the smallest).",
        "",
    )
    rows = [
        [
            e["level"],
            ru.num(e["step_cells"]),
            f"{e['direct_us_per_ray']:.0f}",
            f"{e['incremental_us_per_ray']:.0f}",
            f"{e['speedup']:.1f}x",
            f"{e['incremental_noskip_us_per_ray']:.0f}",
            f"{e['speedup_noskip']:.1f}x",
            f"{e['max_difference_255']:.2g}",
            ru.sec(e["prepare_seconds"]),
        ]
        for e in data["per_ray"]
    ]
    r.add(
        *ru.table(
            [
                "n",
                "step",
                "direct (us/ray)",
                "incremental (us/ray)",
                "speed-up",
                "without skipping (us/ray)",
                "speed-up",
                "max difference (1/255)",
                "table",
            ],
            rows,
        )
    )


def equal_error_table(r, equal_error):
    r.add("### Frame time at equal error (within 1/255 of the exact image)", "")
    rows = []
    for mode, entry in equal_error.items():
        best = entry["best"]
        speedup = best.get("speedup_at_equal_error")
        rows.append(
            [
                mode,
                equal_error_cell(best.get("direct")),
                equal_error_cell(best.get("incremental")),
                equal_error_cell(best.get("incremental_lod")),
                f"**{speedup:.1f}x**" if speedup else "-",
            ]
        )
    r.add(*ru.table(["mode", "direct", "incremental", "incremental + LOD", "speed-up"], rows))


def equal_error_cell(e):
    """A path's fastest frame within 1/255: its time, step or eps, error and table time."""
    if not e:
        return "not reached"
    what = f"step {ru.num(e['step_cells'])}" if e.get("step_cells") else "exact pieces"
    if "eps" in e:
        what += f", eps {ru.num(e['eps'])}"
    table_time = f", table {ru.sec(e['prepare_seconds'])}" if e.get("prepare_seconds") else ""
    return f"{ru.sec(e['seconds'])} ({what}, {e['max_difference_255']:.2f}/255{table_time})"


def lod_tables(r, lod):
    r.add("### Level of detail (X-ray): global against blockwise truncation", "")
    for scene, entry in lod.items():
        r.add(f"{scene}: exact frame {ru.sec(entry['exact_seconds'])}.", "")
        rows = [
            [
                ru.num(e["eps"]),
                e["lod"],
                ru.sec(e["seconds"]),
                f"{e['speedup']:.1f}x",
                f"{e['max_difference_255']:.2f}",
                f"{e['mean_kept_subspaces']:.0f}",
            ]
            for e in entry["rows"]
        ]
        r.add(
            *ru.table(
                ["eps", "truncation", "frame", "speed-up", "max difference (1/255)", "kept subspaces per block"], rows
            )
        )


def footprint_table(r, fp):
    r.add(
        "### Dropping subspaces finer than a pixel",
        "",
        f"The box spans {fp['pixels_across_box']:.0f} pixels (pixel level {fp['pixel_level']:.1f}). Rendering the "
        "level-k scene equals dropping every subspace above level k. Measured, not kept: the errors below "
        "are far above 1/255.",
        "",
    )
    rows = [
        [e["scene"], e["level"], ru.sec(e["seconds"]), f"{e['speedup']:.1f}x", f"{e['max_difference_255']:.1f}"]
        for e in fp["rows"]
    ]
    r.add(*ru.table(["scene", "kept up to level", "frame", "speed-up", "max difference (1/255)"], rows))


def check_results(data):
    """What speed.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert bu.finite(data), "a number is not finite"
    # Direct and incremental sample the same points: the images agree.
    assert all(r["max_difference_255"] <= 1.0 for r in data["per_ray"]), "per_ray.max_difference_255"
    assert set(data["equal_error"]) == {"xray", "dvr", "iso"}, "equal_error"
    for mode, entry in data["equal_error"].items():
        assert entry["best"]["incremental"] is not None, (mode, "the exact path always reaches 1/255")
    assert {r["lod"] for r in data["lod"]["galaxy"]["rows"]} == {"global", "blockwise"}, "lod.galaxy.rows"
    assert data["footprint"]["rows"], "footprint.rows"


def main(argv=None):
    args, mode = bu.parse_mode(
        __doc__.splitlines()[0],
        "larger images",
        argv,
        options=lambda parser: parser.add_argument("--repeat", type=int, default=3),
    )
    os.makedirs(args.out, exist_ok=True)
    levels, image, level, repeat = {
        "tiny": ([5, 6], (8, 6), 6, 1),
        "standard": ([8, 10, 12, 14], (24, 18), 12, args.repeat),
        "full": ([8, 10, 12, 14], (64, 48), 12, args.repeat),
    }[mode]
    start = bu.cpu_snapshot()
    report = bu.header(BENCHMARK, mode)
    report.update(
        {
            "image": list(image),
            "repeat": repeat,
            "per_ray": per_ray(levels, image, repeat),
            "equal_error": equal_error(level, image, repeat),
            "lod": lod_sweep(level, image, repeat),
            "footprint": footprint(level, image, repeat),
        }
    )
    report["other_processes_cpu_share"] = bu.other_cpu_share(start)
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, args.out)


if __name__ == "__main__":
    main()
