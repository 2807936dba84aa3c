#!/usr/bin/env python3
"""Deep grids in seconds (issue #30): the level-16 goals in units of VTK's still render, and deeper levels.

One run measures, on 1 rank with all cores (threads=0), emission-absorption with bench_speed.py's
TABLE over (0, 1) at unit distance 0.05 and the tests' camera (sgtesting.rendering.camera_matrix):
  unit     VTK's vtkFixedPointVolumeRayCastMapper still render (bench_uniform.render_vtk) of the
           level-16 galaxy resampled to a 256^3 float grid (bench_uniform.expand, then cast to
           float32), 512x512, same transfer function and camera, the project's default sample
           distance (box / 256, as sparsegrid.render's default step): median of 3 renders after the
           first. Every other time is also given in these units (seconds / unit).
  level16  the level-16 galaxy (boundary hats, 14.6M coefficients), 512x512, default step, eps 0.03,
           with evaluation "auto" (stats say which path it took), "incremental" and "direct", each
           path in a child process of its own that builds the grid once:
             (a) preview  the first 6.25 % of the rays in the progressive order
                          (sparsegrid.pixel_order(w, h)[: n // 16]) in a fresh render call, so the
                          level-of-detail table is included (its part: table_seconds);
             (b) whole    the whole image, a fresh call (table included);
             (c) exact    the whole image at eps 0. The path auto takes is measured in full; the
                          explicit paths' exact frames are measured in full when a pilot (the first
                          1/256 of the rays, table included) predicts at most EXACT_BUDGET_S, else
                          the pilot's estimate is reported ("estimated": true): the incremental
                          path's exact level-16 frame takes the better part of an hour here.
           Goals (issue #30, auto): (a) <= 4 units, (b) <= 45 units. Times are the render call's wall
           time; ray_seconds is the caster's own clock without the table.
  deep     level 18 (standard and --full) and level 20 (--full only: its build alone takes many
           minutes), each in its own child: build seconds, coefficient bytes, peak RSS, and a
           256x256 render at eps 0.03 (auto): the first frame (a fresh call, table included) and a
           second frame, which counts the rays only (ray_seconds) since a renderer keeps the table
           across frames (vtkSparseGridRayCastMapper does; sparsegrid.render builds it per call).
           A level whose coefficients alone exceed MemTotal is skipped before building; one the
           library refuses (MemoryError) is reported as refused. The level-16 auto child renders
           the same 256x256 frames, so the deep table starts at level 16.
Level 18's child takes about 5 minutes on 2 shared cores (measured; most of it the build).

Each case runs in its own process (peak RSS is its own). Needs X (run under Testing/with_xvfb.sh).
Writes results/deep.json and results/deep.png.
Usage: bench_deep.py [--full | --tiny] [--out DIR]
"""

import json
import os
import statistics
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_speed  # noqa: E402  (TABLE and the emission-absorption options)
import bench_uniform  # noqa: E402  (expand, render_vtk, default_step)
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "deep grids"  # its results' "benchmark"
RESULTS_FILE = "deep.json"

SCRIPT = os.path.abspath(__file__)
SCENE = "galaxy"
GOALS = {"preview": 4.0, "whole": 45.0}  # issue #30, in units, for evaluation "auto"
PATHS = ("auto", "incremental", "direct")
PREVIEW_FRACTION = 16  # (a): the first n // 16 rays, 6.25 %
PILOT_FRACTION = 256  # the rays that estimate an exact frame too slow to measure whole
EXACT_BUDGET_S = {"standard": 120.0, "full": None, "tiny": 0.0}  # None: every exact frame in full

MODES = {
    "full": {
        "unit": {"level": 16, "n": 256, "image": [512, 512], "repeat": 3},
        "level": 16,
        "image": [512, 512],
        "eps": 0.03,
        "deep_levels": [18, 20],
        "deep_image": [256, 256],
    },
    "standard": {
        "unit": {"level": 16, "n": 256, "image": [512, 512], "repeat": 3},
        "level": 16,
        "image": [512, 512],
        "eps": 0.03,
        "deep_levels": [18],
        "deep_image": [256, 256],
    },
    # The machinery only. MAX_LEVEL's coefficients never fit: it exercises the check before building.
    "tiny": {
        "unit": {"level": 7, "n": 32, "image": [32, 32], "repeat": 3},
        "level": 7,
        "image": [32, 32],
        "eps": 0.03,
        "deep_levels": [8, "max"],
        "deep_image": [32, 32],
    },
}


def render_options():
    """bench_speed.py's emission-absorption: TABLE over (0, 1), unit distance 0.05, all cores."""
    return dict(bench_speed.options("dvr"), threads=0)


def vtk_camera(matrix, width, height):
    """A vtkCamera whose view-projection at this image's aspect is `matrix` (a perspective
    world->clip matrix), so VTK's mapper sees the view sparsegrid.render is given."""
    from vtkmodules.vtkRenderingCore import vtkCamera

    inverse = np.linalg.inv(matrix)

    def world(x, y, z):
        h = inverse @ np.array([x, y, z, 1.0])
        return h[:3] / h[3]

    # The eye is the point that clip x, y and w all vanish at.
    rows = matrix[[0, 1, 3]]
    eye = np.linalg.solve(rows[:, :3], -rows[:, 3])
    near, far = world(0, 0, -1), world(0, 0, 1)
    direction = (far - near) / np.linalg.norm(far - near)
    top, bottom = world(0, 1, -1) - eye, world(0, -1, -1) - eye
    up = top - bottom
    up -= np.dot(up, direction) * direction
    cosine = np.dot(top, bottom) / (np.linalg.norm(top) * np.linalg.norm(bottom))
    camera = vtkCamera()
    camera.SetPosition(*eye)
    camera.SetFocalPoint(*(eye + direction))
    camera.SetViewUp(*(up / np.linalg.norm(up)))
    camera.SetViewAngle(float(np.degrees(np.arccos(np.clip(cosine, -1.0, 1.0)))))
    camera.SetClippingRange(float(np.dot(near - eye, direction)), float(np.dot(far - eye, direction)))
    m = camera.GetCompositeProjectionTransformMatrix(width / height, -1, 1)
    got = np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    assert np.allclose(got, matrix, rtol=1e-9, atol=1e-9), (got, matrix)
    return camera


def volume_property():
    """The VTK volume property of render_options(): the table's entries spread evenly over the
    range, linear in between (as sparsegrid's TransferFunction), the same unit distance."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty

    options = render_options()
    table, (lo, hi) = options["tf_table"], options["tf_range"]
    colors, opacity = vtkColorTransferFunction(), vtkPiecewiseFunction()
    for k, (r, g, b, a) in enumerate(table):
        value = lo + (hi - lo) * k / (len(table) - 1)
        colors.AddRGBPoint(value, r, g, b)
        opacity.AddPoint(value, a)
    prop = vtkVolumeProperty()
    prop.SetColor(colors)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(options["unit_distance"])
    prop.SetInterpolationTypeToLinear()
    return prop


def composited(rgba, background):
    """sparsegrid.render's premultiplied RGBA (row 0 at the bottom) over `background`, as the
    (H, W, 3) uint8 screenshot of a VTK window (top row first)."""
    rgb = rgba[..., :3] + (1.0 - rgba[..., 3:]) * np.asarray(background)
    return np.clip(np.rint(rgb[::-1] * 255.0), 0, 255).astype(np.uint8)


# ---------------------------------------------------------------------------------------------
# Child side: one case per process
def run_unit(case):
    """VTK's fixed-point still render of the grid resampled to n^3 floats."""
    from sgtesting.rendering import camera_matrix  # the tests' camera
    from vtkmodules.vtkImagingCore import vtkImageCast

    source, scene, build_s = bench_uniform.analytic_scene(dict(case, scene=SCENE))
    image = source.GetOutput()
    bounds = image.GetBounds()
    width, height = case["image"]
    scene.volume.SetProperty(volume_property())
    scene.renderer.SetActiveCamera(vtk_camera(camera_matrix(width, height), width, height))
    volume, expand_s, _, _ = bench_uniform.expand(source, case["n"], bounds)
    cast = vtkImageCast()
    cast.SetInputData(volume)
    cast.SetOutputScalarTypeToFloat()
    cast.Update()
    floats = cast.GetOutput()
    scalars = floats.GetPointData().GetScalars()
    step = bench_uniform.default_step(image)
    timing, pixels = bench_uniform.render_vtk(case, scene, floats, "fixed_point", step)
    np.save(os.path.join(case["images"], "unit.npy"), pixels)
    bu.emit_case(
        {
            "grid_build_seconds": build_s,
            "expand_seconds": expand_s,
            "array_bytes": scalars.GetNumberOfValues() * scalars.GetDataTypeSize(),
            "dtype": scalars.GetDataTypeAsString(),
            "sample_distance": step,
            "background": list(scene.renderer.GetBackground()),
            **timing,
        }
    )


def build_grid(level):
    import sparsegrid

    start = time.perf_counter()
    grid = sparsegrid.scene(SCENE, level)
    return grid, time.perf_counter() - start


def timed_render(grid, size, pixels=None, **options):
    """One fresh sparsegrid.render call (it builds its level-of-detail table): its wall seconds,
    the caster's ray seconds and the table's, the path it took; and the image."""
    import sparsegrid
    from sgtesting.rendering import camera_matrix

    matrix = camera_matrix(*size)
    start = time.perf_counter()
    rgba, _, stats = sparsegrid.render(grid, matrix, *size, pixels=pixels, **options)
    seconds = time.perf_counter() - start
    return {
        "seconds": seconds,
        "ray_seconds": stats["seconds"],
        "table_seconds": stats.get("prepare_seconds", 0.0),
        "evaluation": stats["evaluation"],
        "rays": stats["rays"],
        "samples": stats["samples"],
        "mean_kept_subspaces": stats.get("mean_kept_subspaces"),
        "step": stats["step"],
        "estimated": False,
    }, rgba


def estimated_render(grid, size, budget, **options):
    """The whole frame when a pilot (the first 1/PILOT_FRACTION of the rays in the progressive
    order, table included) predicts at most `budget` seconds (None: always), else the pilot's
    estimate: its table and overhead plus its ray seconds scaled to every ray."""
    import sparsegrid

    if budget is None:
        return timed_render(grid, size, **options)[0]
    order = sparsegrid.pixel_order(*size)
    pilot = order[: max(1, len(order) // PILOT_FRACTION)]
    measured = timed_render(grid, size, pixels=pilot, **options)[0]
    scale = len(order) / len(pilot)
    estimate = dict(
        measured,
        seconds=measured["seconds"] + measured["ray_seconds"] * (scale - 1.0),
        ray_seconds=measured["ray_seconds"] * scale,
        samples=int(round(measured["samples"] * scale)),
        rays=len(order),
        estimated=True,
        pilot_rays=len(pilot),
        pilot_seconds=measured["seconds"],
    )
    if estimate["seconds"] <= budget:
        return dict(timed_render(grid, size, **options)[0], pilot_estimate_seconds=estimate["seconds"])
    return estimate


def frames(grid, size, eps):
    """The deep levels' frames: a fresh call (table included), then a second one."""
    first, _ = timed_render(grid, size, eps=eps, evaluation="auto", **render_options())
    second, _ = timed_render(grid, size, eps=eps, evaluation="auto", **render_options())
    return {"image": list(size), "eps": eps, "first": first, "second": second}


def run_level16(case):
    import sparsegrid

    bu.reset_peak_rss()
    grid, build_s = build_grid(case["level"])
    result = {
        "evaluation": case["evaluation"],
        "build_seconds": build_s,
        "coefficient_bytes": int(grid.surpluses.nbytes),
        "points": int(grid.num_points),
        "peak_rss_after_build_bytes": bu.status_bytes("VmHWM"),
    }
    size = tuple(case["image"])
    options = dict(render_options(), evaluation=case["evaluation"])
    order = sparsegrid.pixel_order(*size)
    preview = order[: len(order) // PREVIEW_FRACTION]
    result["preview"], _ = timed_render(grid, size, pixels=preview, eps=case["eps"], **options)
    result["whole"], rgba = timed_render(grid, size, eps=case["eps"], **options)
    np.save(os.path.join(case["images"], f"whole_{case['evaluation']}.npy"), rgba)
    budget = None if case["evaluation"] == "auto" else case["exact_budget_s"]
    result["exact"] = estimated_render(grid, size, budget, eps=0.0, **options)
    if case["evaluation"] == "auto":
        result["deep_frames"] = frames(grid, tuple(case["deep_image"]), case["eps"])
    result["peak_rss_bytes"] = bu.status_bytes("VmHWM")
    bu.emit_case(result)


def run_deep(case):
    bu.reset_peak_rss()
    try:
        grid, build_s = build_grid(case["level"])
    except MemoryError as e:
        bu.emit_case({"refused": str(e)})
        return
    result = {
        "build_seconds": build_s,
        "coefficient_bytes": int(grid.surpluses.nbytes),
        "points": int(grid.num_points),
        "peak_rss_after_build_bytes": bu.status_bytes("VmHWM"),
    }
    result.update(frames(grid, tuple(case["image"]), case["eps"]))
    result["peak_rss_bytes"] = bu.status_bytes("VmHWM")
    bu.emit_case(result)


def run_child(case):
    {"unit": run_unit, "level16": run_level16, "deep": run_deep}[case["kind"]](case)


# ---------------------------------------------------------------------------------------------
# Parent side
def in_units(entry, unit):
    """Adds seconds / unit beside every measured time of a render entry."""
    entry["units"] = entry["seconds"] / unit
    entry["ray_units"] = entry["ray_seconds"] / unit
    return entry


def deep_entry(level, config, unit, log):
    import sparsegrid

    needed = sparsegrid.point_count(level, True) * 8
    total = bu.meminfo_bytes("MemTotal")
    entry = {"level": level, "expected_coefficient_bytes": needed, "mem_total_bytes": total}
    if needed > total:
        entry["skipped"] = f"its coefficients need {needed} bytes, more than MemTotal ({total} bytes)"
        log(f"level {level}: skipped, {entry['skipped']}")
        return entry
    case = {"kind": "deep", "level": level, "image": config["deep_image"], "eps": config["eps"]}
    try:
        entry.update(bu.run_case(SCRIPT, case, timeout=6 * 3600))
    except RuntimeError as e:  # killed (out of memory) or failed: the report says so
        entry["failed"] = str(e)[-2000:]
        log(f"level {level}: failed")
        return entry
    if "refused" in entry:
        log(f"level {level}: refused by the library: {entry['refused']}")
        return entry
    for name in ("first", "second"):
        in_units(entry[name], unit)
    log(
        f"level {level}: build {entry['build_seconds']:.1f} s, {entry['coefficient_bytes'] / 2**20:.0f} MiB, "
        f"peak RSS {entry['peak_rss_bytes'] / 2**20:.0f} MiB, first frame {entry['first']['seconds']:.2f} s, "
        f"second {entry['second']['ray_seconds']:.2f} s"
    )
    return entry


def level16_entries(config, budget, unit, images, log):
    paths = {}
    for evaluation in PATHS:
        case = dict(
            kind="level16",
            level=config["level"],
            image=config["image"],
            eps=config["eps"],
            evaluation=evaluation,
            exact_budget_s=budget,
            deep_image=config["deep_image"],
            images=images,
        )
        entry = bu.run_case(SCRIPT, case, timeout=6 * 3600)
        for name in ("preview", "whole", "exact"):
            in_units(entry[name], unit)
        if "deep_frames" in entry:
            for name in ("first", "second"):
                in_units(entry["deep_frames"][name], unit)
        paths[evaluation] = entry
        log(
            f"level {config['level']} {evaluation} ({entry['whole']['evaluation']}): "
            f"build {entry['build_seconds']:.1f} s,"
            + "".join(
                f" {name} {entry[name]['seconds']:.2f} s ({entry[name]['units']:.1f} units"
                + (", estimated)" if entry[name]["estimated"] else ")")
                for name in ("preview", "whole", "exact")
            )
        )
    return paths


def goals(paths):
    auto = paths["auto"]
    return {
        name: {"units": auto[name]["units"], "at_most_units": limit, "met": auto[name]["units"] <= limit}
        for name, limit in GOALS.items()
    }


def plot(report, path):
    plt = bu.pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 3.6))
    paths = report["level16"]["paths"]
    names = ("preview", "whole", "exact")
    width = 0.26
    for k, evaluation in enumerate(PATHS):
        entry = paths[evaluation]
        xs = [i + (k - 1) * width for i in range(len(names))]
        bars = left.bar(
            xs,
            [entry[n]["units"] for n in names],
            width,
            label=f"{evaluation} ({entry['whole']['evaluation']})" if evaluation == "auto" else evaluation,
        )
        for bar, n in zip(bars, names):
            if entry[n]["estimated"]:
                bar.set_hatch("//")
    for name, limit in GOALS.items():
        left.axhline(limit, color="gray", lw=0.8, ls="--")
        left.annotate(f"goal ({name}) <= {limit:g} units", (-0.45, limit), fontsize=7, ha="left", va="bottom")
    left.set_yscale("log")
    left.set_xticks(range(len(names)))
    left.set_xticklabels(["(a) 6.25 % + table", "(b) whole", "(c) exact (eps 0)"], fontsize=8)
    left.set_ylabel(f"units (VTK still render, {report['unit']['render_s']:.3g} s)")
    size = report["level16"]["image"]
    left.set_title(f"level {report['level16']['level']}, {size[0]}x{size[1]} (hatched: estimated)", fontsize=9)
    left.legend(fontsize=7)
    rows = [(str(report["level16"]["level"]), paths["auto"]["deep_frames"], paths["auto"])] + [
        (str(d["level"]), d, d) for d in report["deep"] if "first" in d
    ]
    xs = range(len(rows))
    right.plot(xs, [r[1]["first"]["seconds"] for r in rows], "o-", label="first frame (table included)")
    right.plot(xs, [r[1]["second"]["ray_seconds"] for r in rows], "s-", label="second frame (rays)")
    right.plot(xs, [r[2]["build_seconds"] for r in rows], "^--", label="build")
    right.set_xticks(list(xs))
    right.set_xticklabels([f"level {r[0]}" for r in rows], fontsize=8)
    right.set_yscale("log")
    right.set_ylabel("seconds")
    image = report["deep_image"]
    right.set_title(f"deeper, {image[0]}x{image[1]}, eps {report['eps']:g}", fontsize=9)
    right.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its lines of the headline, its section of docs/PERFORMANCE.md, and the check of its results
DEEP_CASES = (
    ("preview", "(a) first 6.25 % of the rays, table included"),
    ("whole", "(b) whole image"),
    ("exact", "(c) exact (eps 0) whole image"),
)


def met_text(goal):
    return f"<= {goal['at_most_units']:g} units: {'met' if goal['met'] else '**not met**'}"


def headline(data):
    """Level 16's goals in units of VTK's still render."""
    if not data:
        return []
    l16, unit = data["level16"], data["unit"]
    auto, goals = l16["paths"]["auto"], l16["goals"]
    w, h = l16["image"]
    exact = auto["exact"]
    return [
        f"- **Level {l16['level']}** (galaxy, {auto['points']} coefficients, {w}x{h}, eps {ru.num(data['eps'])}, "
        f"auto took the {l16['auto_took']} path): the first 6.25 % of the rays with the table in "
        f"{ru.sec(auto['preview']['seconds'])} ({auto['preview']['units']:.1f} units, "
        f"goal {met_text(goals['preview'])}), "
        f"the whole image in {ru.sec(auto['whole']['seconds'])} ({auto['whole']['units']:.0f} units, goal "
        f"{met_text(goals['whole'])}), the exact frame in {ru.sec(exact['seconds'])}"
        + (" (estimated)" if exact["estimated"] else "")
        + f"; a unit is VTK's fixed-point still render of a {unit['n']}^3 resample, {ru.sec(unit['render_s'])}."
    ]


def section(r, data):
    """The unit, level 16 by path against the goals, the deeper levels, and what it means."""
    r.heading("Deep grids")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/deep.json`, from `bench_deep.py`)", "")
        return
    r.add(ru.source_line(data, RESULTS_FILE), "")
    unit_text(r, data)
    level16_table(r, data)
    deeper_table(r, data)
    r.image("deep.png", "level 16 in units against the goals, and deeper levels")


def unit_text(r, data):
    """What a unit is: VTK's still render of a resample, and the settings every render shares."""
    unit = data["unit"]
    transfer = data["transfer"]
    same = ""
    if "error_vs_auto_whole" in unit:
        same = (
            f" Its image and the sparse grid's whole image (b, auto) differ by RMS "
            f"{unit['error_vs_auto_whole']['rms']:.1f} (0..255): the same view, less the detail the resample loses."
        )
    r.add(
        f"**The unit**: VTK's `vtkFixedPointVolumeRayCastMapper` still render of the level-{unit['level']} "
        f"galaxy resampled to {unit['n']}^3 {unit['dtype']} ({ru.size(unit['array_bytes'])}), "
        f"{unit['image'][0]}x{unit['image'][1]}, sample distance {ru.num(unit['sample_distance'])} (the project's "
        f"default step), median of {unit['repeat']} renders after the first: **{ru.sec(unit['render_s'])}** (first "
        f"render {ru.sec(unit['first_render_s'])}). Every render here: emission-absorption with bench_speed.py's "
        f"table over ({ru.num(transfer['range'][0])}, {ru.num(transfer['range'][1])}), unit distance "
        f"{ru.num(transfer['unit_distance'])}, the tests' camera, {data['ranks']} rank x all cores.{same}",
        "",
    )


def level16_table(r, data):
    l16 = data["level16"]
    paths, goals = l16["paths"], l16["goals"]
    auto = paths["auto"]
    w, h = l16["image"]
    r.add(f"### Level {l16['level']}, {w}x{h}, eps {ru.num(data['eps'])}", "")
    r.add(
        f"Galaxy with boundary hats: {auto['points']} coefficients ({ru.size(auto['coefficient_bytes'])}), built in "
        f"{ru.sec(auto['build_seconds'])}; default step {ru.num(auto['whole']['step'])}. Wall time of a fresh "
        "`sparsegrid.render` call, which builds the level-of-detail table (its part in brackets), and in units. "
        f"`auto` took the **{l16['auto_took']}** path, which is measured whole. An explicit path's exact frame "
        "marked estimated is its pilot's estimate (the first rays of the progressive order, table included, "
        "the rays' time scaled to the whole image), reported where the pilot predicted more than "
        f"{ru.sec(data['exact_budget_s']) if data.get('exact_budget_s') else 'the budget'}.",
        "",
    )
    rows = []
    for name, label in DEEP_CASES:
        goal = met_text(goals[name]) if name in goals else "reported"
        rows.append([label] + [deep_cell(paths[p][name]) for p in PATHS] + [goal])
    rows.append(["peak RSS"] + [ru.size(paths[p]["peak_rss_bytes"]) for p in PATHS] + [""])
    r.add(*ru.table(["case", f"auto ({l16['auto_took']})", "incremental", "direct", "goal (auto)"], rows))


def deeper_table(r, data):
    l16 = data["level16"]
    auto = l16["paths"]["auto"]
    iw, ih = data["deep_image"]
    r.add(
        f"### Deeper: {iw}x{ih}, eps {ru.num(data['eps'])}, auto",
        "",
        f"Each level in a child process of its own (peak RSS is its own; level {l16['level']}'s is the auto "
        "child above, which also rendered these frames). First frame: a fresh call, table included; second "
        "frame: its rays only, since a renderer keeps the table across frames.",
        "",
    )
    rows = [deep_row(l16["level"], auto, auto["deep_frames"])]
    rows += [deep_row(e["level"], e, e) for e in data["deep"]]
    r.add(*ru.table(["level", "coefficients", "build", "peak RSS", "first frame", "second frame"], rows))
    if data["mode"] == "standard":
        r.add("Level 20 is measured by `bench_deep.py --full` only (its build alone takes many minutes).", "")
    r.add(deep_meaning(data), "")


def deep_cell(e):
    """Seconds and units of one render entry, the table's part, and whether it was estimated."""
    text = f"{ru.sec(e['seconds'])} = {e['units']:.1f} units (table {ru.sec(e['table_seconds'])})"
    if e["estimated"]:
        text += f", estimated from {e['pilot_rays']} rays"
    return text


def deep_row(level, entry, frames):
    """A row of the deeper levels' table: what the child measured, or why there is nothing."""
    for reason in ("skipped", "refused"):
        if reason in entry:
            return [level, ru.size(entry["expected_coefficient_bytes"]), f"{reason}: {entry[reason]}", "", "", ""]
    if "failed" in entry:
        last = entry["failed"].strip().splitlines()[-1:] or ["?"]
        return [level, ru.size(entry["expected_coefficient_bytes"]), f"**failed**: {last[0][:200]}", "", "", ""]
    first, second = frames["first"], frames["second"]
    return [
        level,
        f"{ru.size(entry['coefficient_bytes'])} ({entry['points']} points)",
        ru.sec(entry["build_seconds"]),
        ru.size(entry["peak_rss_bytes"]),
        f"{ru.sec(first['seconds'])} = {first['units']:.1f} units (table {ru.sec(first['table_seconds'])}, "
        f"{first['evaluation']})",
        f"{ru.sec(second['ray_seconds'])} = {second['ray_units']:.1f} units",
    ]


def deep_meaning(data):
    """A sentence of what the numbers say: the goals, where the preview's time goes, and the cost per level."""
    l16 = data["level16"]
    auto, goals = l16["paths"]["auto"], l16["goals"]
    preview = auto["preview"]
    names = {"preview": "the 6.25 % preview (table included)", "whole": "the whole image"}
    verdict = " and ".join(
        f"{names[name]} in {g['units']:.1f} units (goal at most {g['at_most_units']:g}: "
        f"{'met' if g['met'] else 'not met'})"
        for name, g in goals.items()
    )
    text = (
        f"What it means: at level {l16['level']}, with auto on the {l16['auto_took']} path, the sparse grid "
        f"renders {verdict}, a unit being VTK's still render of a resample; the level-of-detail table is "
        f"{100 * preview['table_seconds'] / preview['seconds']:.0f} % of the "
        f"preview's time and {100 * auto['whole']['table_seconds'] / auto['whole']['seconds']:.0f} % of the "
        "whole image's"
    )
    measured = [e for e in data["deep"] if "first" in e]
    if measured:
        top = measured[-1]
        levels = top["level"] - l16["level"]
        base = auto["deep_frames"]
        text += (
            f"; from level {l16['level']} to {top['level']} the coefficients grow "
            f"{top['coefficient_bytes'] / auto['coefficient_bytes']:.1f}x, the build "
            f"{top['build_seconds'] / auto['build_seconds']:.1f}x, the first frame "
            f"{top['first']['seconds'] / base['first']['seconds']:.1f}x and the second frame's rays "
            f"{top['second']['ray_seconds'] / base['second']['ray_seconds']:.1f}x over {levels} "
            + ("level" if levels == 1 else "levels")
        )
    return text + "."


def check_results(data):
    """What deep.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert bu.finite(data), "a number is not finite"
    assert data["ranks"] == 1 and data["threads"] == 0 and data["eps"] == 0.03, "ranks, threads, eps"
    assert data["transfer"]["unit_distance"] == 0.05 and data["transfer"]["range"] == [0.0, 1.0], "transfer"
    unit = data["unit"]
    check_unit(unit)
    l16 = data["level16"]
    paths = l16["paths"]
    assert sorted(paths) == sorted(PATHS) and l16["auto_took"] in ("incremental", "direct"), "level16.paths"
    for evaluation, entry in paths.items():
        check_path(evaluation, entry, l16, unit)
    goals = l16["goals"]
    assert {name: g["at_most_units"] for name, g in goals.items()} == {"preview": 4.0, "whole": 45.0}, "goals"
    for name, g in goals.items():
        assert g["units"] == paths["auto"][name]["units"], ("goals", name, "units")
        assert g["met"] == (g["units"] <= g["at_most_units"]), ("goals", name, "met")
    measured = [e for e in data["deep"] if "first" in e]
    for e in measured:
        where = ("deep", e["level"])
        assert e["coefficient_bytes"] == e["points"] * 8 == e["expected_coefficient_bytes"], (where, "coefficients")
        assert e["peak_rss_bytes"] >= e["peak_rss_after_build_bytes"] > 0, (where, "peak RSS")
        assert e["build_seconds"] > 0, (where, "build_seconds")
    check_frames(paths["auto"]["deep_frames"], l16["level"], data, unit)
    for e in measured:
        check_frames(e, e["level"], data, unit)


def check_unit(unit):
    assert unit["repeat"] == 3 and len(unit["render_times_s"]) == 3 and unit["first_render_s"] > 0, "unit: renders"
    assert unit["render_s"] == statistics.median(unit["render_times_s"]) > 0, "unit.render_s"
    assert unit["dtype"] == "float" and unit["array_bytes"] == unit["n"] ** 3 * 4, "unit: dtype, array_bytes"
    assert unit["sample_distance"] == unit["step"] > 0 and unit["peak_rss_bytes"] > 0, "unit: step, peak RSS"
    # The same view: both images show the scene.
    assert 0 < unit["error_vs_auto_whole"]["rms"] < 255, "unit.error_vs_auto_whole"


def check_path(evaluation, entry, l16, unit):
    """One path's level-16 renders: (a) the preview, (b) the whole image, (c) the exact frame."""
    w, h = l16["image"]
    assert entry["coefficient_bytes"] == entry["points"] * 8 and entry["build_seconds"] > 0, (evaluation, "build")
    assert entry["peak_rss_bytes"] >= entry["peak_rss_after_build_bytes"] > 0, (evaluation, "peak RSS")
    for name, count in {"preview": w * h // PREVIEW_FRACTION, "whole": w * h, "exact": w * h}.items():
        e, where = entry[name], (evaluation, name)
        # auto takes one path for every case (it depends on the step, not on eps or the rays).
        assert e["evaluation"] == (l16["auto_took"] if evaluation == "auto" else evaluation), where
        assert e["rays"] == count and e["samples"] > 0 and e["ray_seconds"] > 0 and e["table_seconds"] >= 0, where
        assert e["units"] == e["seconds"] / unit["render_s"], (where, "units")
        assert e["ray_units"] == e["ray_seconds"] / unit["render_s"], (where, "ray_units")
        if e["estimated"]:
            assert name == "exact" and evaluation != "auto", (where, "estimated")
            assert e["pilot_rays"] == max(1, w * h // 256), (where, "pilot_rays")
            assert e["seconds"] >= e["pilot_seconds"] > 0, (where, "pilot_seconds")
        else:
            assert e["seconds"] >= e["ray_seconds"] + e["table_seconds"], (where, "seconds")


def check_frames(f, level, data, unit):
    """A level's first and second frame at the deeper levels' size (level 16's: the auto path's deep_frames)."""
    assert f["image"] == data["deep_image"] and f["eps"] == data["eps"], (level, "image, eps")
    for name in ("first", "second"):
        e, where = f[name], (level, name)
        assert e["rays"] == f["image"][0] * f["image"][1] and not e["estimated"], (where, "rays, estimated")
        assert e["evaluation"] in ("incremental", "direct"), (where, "evaluation")
        assert e["seconds"] >= e["ray_seconds"] > 0, (where, "seconds")
        assert e["units"] == e["seconds"] / unit["render_s"], (where, "units")


def main(argv=None):
    args, mode = bu.parse_mode(
        __doc__.splitlines()[0], "level 20 as well (its build takes long)", argv, child_cases=True
    )
    if args.case:
        run_child(json.loads(args.case))
        return 0
    import sparsegrid

    config = MODES[mode]
    deep_levels = [sparsegrid.MAX_LEVEL if level == "max" else level for level in config["deep_levels"]]
    budget = EXACT_BUDGET_S[mode]
    os.makedirs(args.out, exist_ok=True)

    def log(message):
        print(f"bench_deep: {message}", file=sys.stderr, flush=True)

    start, cpu_start = time.perf_counter(), bu.cpu_snapshot()
    report = bu.header(BENCHMARK, mode)
    report.update(
        {
            "scene": SCENE,
            "eps": config["eps"],
            "threads": 0,
            "ranks": 1,
            "transfer": {
                "mode": "dvr",
                "table": bench_speed.TABLE.tolist(),
                "range": list(render_options()["tf_range"]),
                "unit_distance": render_options()["unit_distance"],
            },
            "goals_units": GOALS,
            "preview_fraction": 1.0 / PREVIEW_FRACTION,
            "exact_budget_s": budget,
            "pilot_fraction": 1.0 / PILOT_FRACTION,
            "deep_image": config["deep_image"],
        }
    )
    with tempfile.TemporaryDirectory() as images:
        unit = bu.run_case(SCRIPT, dict(config["unit"], kind="unit", images=images))
        unit.update(config["unit"])
        report["unit"] = unit
        log(
            f"unit: VTK fixed point, {unit['n']}^3 {unit['dtype']} of level {unit['level']} at "
            f"{unit['image'][0]}x{unit['image'][1]}: {unit['render_s']:.3f} s (first {unit['first_render_s']:.3f} s)"
        )
        paths = level16_entries(config, budget, unit["render_s"], images, log)
        if (config["unit"]["level"], config["unit"]["image"]) == (config["level"], config["image"]):
            mine = composited(np.load(os.path.join(images, "whole_auto.npy")), unit["background"])
            unit["error_vs_auto_whole"] = bu.image_errors(np.load(os.path.join(images, "unit.npy")), mine)
    report["level16"] = {
        "level": config["level"],
        "image": config["image"],
        "paths": paths,
        "auto_took": paths["auto"]["whole"]["evaluation"],
        "goals": goals(paths),
    }
    report["deep"] = [deep_entry(level, config, unit["render_s"], log) for level in deep_levels]
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "deep.png"))
    log(f"done in {report['seconds']:.0f} s; other processes used {100 * report['other_processes_cpu_share']:.0f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
