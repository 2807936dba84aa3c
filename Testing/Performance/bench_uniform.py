#!/usr/bin/env python3
"""Against uniform grids: the same sparse grid expanded to N^3 and rendered by VTK's mappers.

For each built-in scene, the sparse grid is expanded with vtkSparseGridProbe to uniform N^3 grids
(N = 64, 128, 256, 512 where memory allows) and rendered with vtkFixedPointVolumeRayCastMapper and
vtkSmartVolumeMapper; the same view is rendered by the project's mapper directly from the sparse
grid. Same transfer function, camera, image size and sample distance for all. Errors are against a
reference render of the sparse grid by the project's mapper at an eighth of its default step. For
the CT head volume the roles turn: its original voxels rendered by VTK are the reference, its
sparse grids (levels 8, 10) are rendered by the project.

Each case runs in its own process (peak RSS is its own). Needs X (run under Testing/with_xvfb.sh).
Writes results/uniform.json, results/uniform_*.png.
Usage: bench_uniform.py [--full | --tiny] [--out DIR]
"""

import json
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "sparse grid against uniform grids in VTK"  # its results' "benchmark"
RESULTS_FILE = "uniform.json"

SCRIPT = os.path.abspath(__file__)
# The project's mapper samples every 1/256 of the smallest box side when SampleDistance is 0
# (vtkSparseGridRayCastMapper.h); the VTK mappers get the same distance.
DEFAULT_STEP_FRACTION = 1.0 / 256.0
REFERENCE_REFINEMENT = 8  # reference step = default step / 8
CHECK_REFINEMENT = 4  # a second, coarser reference shows how converged the reference is
# Bytes per voxel while expanding and rendering: float64 values + 1-byte valid mask (probe), the
# fixed-point mapper's 16-bit copy, the GPU path's float texture staging: a conservative bound.
BYTES_PER_VOXEL_NEEDED = 8 + 1 + 2 + 4 + 4

MODES = {
    "full": {
        "scenes": ["galaxy", "orbital"],
        "level": 12,
        "sizes": [64, 128, 256, 512],
        "image": [400, 300],
        "repeat": 3,
        "ct_levels": [8, 10],
    },
    "standard": {
        "scenes": ["galaxy", "orbital"],
        "level": 8,
        "sizes": [64, 128, 256, 512],
        "image": [200, 150],
        "repeat": 3,
        "ct_levels": [8, 10],
    },
    "tiny": {"scenes": ["galaxy"], "level": 5, "sizes": [16, 24], "image": [48, 36], "repeat": 1, "ct_levels": [5]},
}


# ---------------------------------------------------------------------------------------------
# Child side: one case per process
def analytic_scene(case):
    import sparsegrid
    from sparsegrid.rendering import Scene

    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName(case["scene"])
    source.SetLevel(case["level"])
    start = time.perf_counter()
    source.Update()
    build_s = time.perf_counter() - start
    scene = Scene(source.GetOutputPort(), source.GetOutput(), tuple(case["image"]), "dvr", outline=False)
    return source, scene, build_s


def ct_reader():
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader

    reader = vtkXMLImageDataReader()
    reader.SetFileName(ct_head_path())
    reader.Update()
    return reader


def ct_scene(case, level):
    """A Scene of the CT head's level-`level` sparse grid, with the voxels' transfer function and
    the face-on camera of the rendering tests, so every CT render shares property and view."""
    import sparsegrid
    from sparsegrid.rendering import Scene, default_property

    reader = ct_reader()
    voxels = reader.GetOutput()
    convert = sparsegrid.vtkImageDataToSparseGrid()
    convert.SetInputConnection(reader.GetOutputPort())
    convert.SetLevel(level)
    start = time.perf_counter()
    convert.Update()
    convert_s = time.perf_counter() - start
    scene = Scene(convert.GetOutputPort(), convert.GetOutput(), tuple(case["image"]), "dvr", outline=False)
    lo, hi = voxels.GetPointData().GetScalars().GetRange()
    b = voxels.GetBounds()
    scene.volume.SetProperty(default_property(lo, hi, min(b[1] - b[0], b[3] - b[2], b[5] - b[4])))
    camera = scene.renderer.GetActiveCamera()
    camera.Elevation(-80)
    camera.OrthogonalizeViewUp()
    scene.renderer.ResetCameraClippingRange(voxels.GetBounds())
    return reader, convert, scene, convert_s


def ct_head_path():
    root = os.environ.get("SPARSEGRID_SHARED_DATA") or os.path.join(bu.ROOT, "..", "shared", "data")
    return os.path.join(root, "ct_head_64x64x93.vti")


def default_step(image):
    b = image.GetBounds()
    return DEFAULT_STEP_FRACTION * min(b[1] - b[0], b[3] - b[2], b[5] - b[4])


def time_renders(scene, restart, repeat):
    """First render, then the median of `repeat` more; `restart` makes the next render start over."""
    start = time.perf_counter()
    scene.window.Render()
    first = time.perf_counter() - start

    if repeat == 0:
        return {"first_render_s": first, "render_s": first, "render_times_s": []}

    def again():
        restart()
        scene.window.Render()

    median, times = bu.median_seconds(again, repeat)
    return {"first_render_s": first, "render_s": median, "render_times_s": times}


def render_sparse(case, scene, image_data, step):
    mapper = scene.mapper
    mapper.SetSampleDistance(step)
    bu.reset_peak_rss()
    # The mapper keeps a finished image until something changes; touching the input restarts it.
    timing = time_renders(scene, image_data.Modified, case["repeat"])
    timing["peak_rss_bytes"] = bu.status_bytes("VmHWM")
    timing["samples"] = mapper.GetSamples()
    timing["step"] = step
    return timing


def render_vtk(case, scene, volume_data, mapper_name, step):
    """Renders `volume_data` with a VTK mapper in place of the scene's volume; returns timings."""
    from vtkmodules.vtkRenderingCore import vtkVolume
    from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
    from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkSmartVolumeMapper

    if mapper_name == "fixed_point":
        mapper = vtkFixedPointVolumeRayCastMapper()
        mapper.SetLockSampleDistanceToInputSpacing(0)
    else:
        mapper = vtkSmartVolumeMapper()
        mapper.SetRequestedRenderModeToDefault()
        mapper.SetInteractiveAdjustSampleDistances(0)
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(step)
    mapper.SetInputData(volume_data)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(scene.volume.GetProperty())
    renderer = scene.renderer
    renderer.RemoveVolume(scene.volume)
    renderer.AddVolume(volume)
    bu.reset_peak_rss()
    timing = time_renders(scene, lambda: None, case["repeat"])
    timing["peak_rss_bytes"] = bu.status_bytes("VmHWM")
    timing["step"] = step
    if mapper_name == "smart":
        used = mapper.GetLastUsedRenderMode()
        names = {
            getattr(vtkSmartVolumeMapper, n): n
            for n in dir(vtkSmartVolumeMapper)
            if n.endswith("RenderMode") and isinstance(getattr(vtkSmartVolumeMapper, n), int)
        }
        timing["render_mode"] = names.get(used, str(used))
    pixels = scene.screenshot()
    renderer.RemoveVolume(volume)
    renderer.AddVolume(scene.volume)
    del volume, mapper
    return timing, pixels


def expand(source, n, volume_bounds):
    """The sparse grid probed at an n^3 uniform grid spanning its bounds (values only, float64)."""
    import sparsegrid
    from vtkmodules.vtkCommonDataModel import vtkImageData

    target = vtkImageData()
    target.SetDimensions(n, n, n)
    lo = volume_bounds[0::2]
    hi = volume_bounds[1::2]
    target.SetOrigin(*lo)
    target.SetSpacing(*[(top - bottom) / (n - 1) for bottom, top in zip(lo, hi)])
    probe = sparsegrid.vtkSparseGridProbe()
    probe.SetInputData(target)
    probe.SetSourceConnection(source.GetOutputPort())
    probe.SetMemoryLimit(1e9)
    start = time.perf_counter()
    probe.Update()
    seconds = time.perf_counter() - start
    out = vtkImageData()
    out.ShallowCopy(probe.GetOutput())
    # The mask is the probe's bookkeeping, not part of the volume a user renders.
    out.GetPointData().RemoveArray("vtkValidPointMask")
    values = out.GetPointData().GetArray(0)
    out.GetPointData().SetActiveScalars(values.GetName())
    return out, seconds, values.GetNumberOfValues() * values.GetDataTypeSize(), values.GetDataTypeAsString()


def run_child(case):
    import sparsegrid

    images = case["images"]
    result = {"rss_after_import_bytes": bu.status_bytes("VmRSS")}
    kind = case["kind"]
    if kind in ("sparse", "uniform"):
        source, scene, build_s = analytic_scene(case)
        image_data = source.GetOutput()
        result["build_s"] = build_s
        result["coefficient_bytes"] = int(sparsegrid.from_image(image_data).surpluses.nbytes)
        step = default_step(image_data)
        if kind == "sparse":
            result["render"] = render_sparse(case, scene, image_data, step / case["refinement"])
            np.save(os.path.join(images, case["name"] + ".npy"), scene.screenshot())
        else:
            bu.reset_peak_rss()
            before = bu.status_bytes("VmRSS")
            volume, seconds, nbytes, dtype = expand(source, case["n"], image_data.GetBounds())
            result.update(
                {
                    "expand_s": seconds,
                    "array_bytes": nbytes,
                    "dtype": dtype,
                    "rss_before_expand_bytes": before,
                    "peak_rss_expand_bytes": bu.status_bytes("VmHWM"),
                }
            )
            for name in ("fixed_point", "smart"):
                result[name], pixels = render_vtk(case, scene, volume, name, step)
                np.save(os.path.join(images, f"{case['name']}_{name}.npy"), pixels)
    elif kind == "ct_sparse":
        reader, convert, scene, convert_s = ct_scene(case, case["level"])
        result["convert_s"] = convert_s
        result["coefficient_bytes"] = int(sparsegrid.from_image(convert.GetOutput()).surpluses.nbytes)
        result["render"] = render_sparse(case, scene, convert.GetOutput(), default_step(reader.GetOutput()))
        np.save(os.path.join(images, case["name"] + ".npy"), scene.screenshot())
    elif kind == "ct_voxels":
        reader, convert, scene, _ = ct_scene(case, case["level"])
        voxels = reader.GetOutput()
        scalars = voxels.GetPointData().GetScalars()
        result["array_bytes"] = scalars.GetNumberOfValues() * scalars.GetDataTypeSize()
        result["dtype"] = scalars.GetDataTypeAsString()
        result["dimensions"] = list(voxels.GetDimensions())
        for name in ("fixed_point", "smart"):
            result[name], pixels = render_vtk(case, scene, voxels, name, default_step(voxels))
            np.save(os.path.join(images, f"{case['name']}_{name}.npy"), pixels)
    else:
        raise ValueError(kind)
    bu.emit_case(result)


# ---------------------------------------------------------------------------------------------
# Parent side
def load(images, name):
    return np.load(os.path.join(images, name + ".npy"))


def analytic_entry(scene_name, config, images, log):
    base = {
        "scene": scene_name,
        "level": config["level"],
        "image": config["image"],
        "repeat": config["repeat"],
        "images": images,
    }
    entry = {"scene": scene_name, "level": config["level"]}
    for name, refinement in (("reference", REFERENCE_REFINEMENT), ("reference_check", CHECK_REFINEMENT), ("sparse", 1)):
        # The reference is rendered once: its timing is not the point, and it is the slowest render.
        repeat = config["repeat"] if name == "sparse" else 0
        entry[name] = bu.run_case(
            SCRIPT, dict(base, kind="sparse", name=f"{scene_name}_{name}", refinement=refinement, repeat=repeat)
        )
        log(f"{scene_name} {name}: {entry[name]['render']['first_render_s']:.2f} s")
    reference = load(images, f"{scene_name}_reference")
    entry["reference_check"]["error"] = bu.image_errors(load(images, f"{scene_name}_reference_check"), reference)
    entry["sparse"]["error"] = bu.image_errors(load(images, f"{scene_name}_sparse"), reference)
    entry["uniform"] = []
    for n in config["sizes"]:
        needed = n**3 * BYTES_PER_VOXEL_NEEDED
        available = bu.meminfo_bytes("MemAvailable")
        if needed > 0.8 * available:
            entry["uniform"].append({"n": n, "skipped": f"needs about {needed} bytes, {available} available"})
            log(f"{scene_name} {n}^3 skipped")
            continue
        result = bu.run_case(SCRIPT, dict(base, kind="uniform", n=n, name=f"{scene_name}_{n}"))
        result["n"] = n
        for name in ("fixed_point", "smart"):
            result[name]["error"] = bu.image_errors(load(images, f"{scene_name}_{n}_{name}"), reference)
        entry["uniform"].append(result)
        log(
            f"{scene_name} {n}^3: expand {result['expand_s']:.2f} s,"
            f" fixed point {result['fixed_point']['render_s']:.3f} s"
            f" (rms {result['fixed_point']['error']['rms']:.2f}), smart {result['smart']['render_s']:.3f} s"
            f" ({result['smart']['render_mode']}, rms {result['smart']['error']['rms']:.2f})"
        )
    return entry


def ct_entry(config, images, log):
    base = {"image": config["image"], "repeat": config["repeat"], "images": images}
    entry = {"volume": os.path.basename(ct_head_path())}
    entry["voxels"] = bu.run_case(SCRIPT, dict(base, kind="ct_voxels", name="ct_voxels", level=config["ct_levels"][0]))
    reference = load(images, "ct_voxels_fixed_point")
    entry["voxels"]["smart"]["error_vs_fixed_point"] = bu.image_errors(load(images, "ct_voxels_smart"), reference)
    entry["sparse"] = []
    for level in config["ct_levels"]:
        result = bu.run_case(SCRIPT, dict(base, kind="ct_sparse", name=f"ct_sparse_{level}", level=level))
        result["level"] = level
        mine = load(images, f"ct_sparse_{level}")
        result["error_vs_fixed_point"] = bu.image_errors(mine, reference)
        result["error_vs_smart"] = bu.image_errors(mine, load(images, "ct_voxels_smart"))
        entry["sparse"].append(result)
        log(
            f"ct head level {level}: render {result['render']['render_s']:.3f} s, "
            f"rms vs VTK fixed point {result['error_vs_fixed_point']['rms']:.2f}"
        )
    return entry


def montage(path, title, panels):
    """One row of labelled renders."""
    plt = bu.pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(2.6 * len(panels), 2.6))
    for ax, (label, pixels) in zip(np.atleast_1d(axes), panels):
        ax.imshow(pixels)
        ax.set_title(label, fontsize=8)
        ax.axis("off")
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


ERROR_FLOOR = 0.01  # RMS errors below this (bit-identical renders) are drawn on the floor of the log axis


def plot_speed_error(path, entries):
    """RMS error against render time (top) and against the time to the first image, expansion or
    build included (bottom): each uniform size per VTK mapper, and the sparse grid render."""
    plt = bu.pyplot()
    fig, axes = plt.subplots(2, len(entries), figsize=(5.2 * len(entries), 7.5), squeeze=False)
    for column, entry in enumerate(entries):
        done = [u for u in entry["uniform"] if "skipped" not in u]
        sparse = entry["sparse"]
        for row, (label, uniform_time, sparse_time) in enumerate(
            (
                ("render time (s, median)", lambda u, m: u[m]["render_s"], sparse["render"]["render_s"]),
                (
                    "expansion + first render (s)",
                    lambda u, m: u["expand_s"] + u[m]["first_render_s"],
                    sparse["build_s"] + sparse["render"]["first_render_s"],
                ),
            )
        ):
            ax = axes[row][column]
            for name, marker in (("fixed_point", "o-"), ("smart", "s-")):
                xs = [uniform_time(u, name) for u in done]
                ys = [max(ERROR_FLOOR, u[name]["error"]["rms"]) for u in done]
                ax.plot(xs, ys, marker, label=f"VTK {name.replace('_', ' ')} (uniform)")
                for u, x, y in zip(done, xs, ys):
                    ax.annotate(f"{u['n']}^3", (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
            ax.plot(
                [sparse_time],
                [max(ERROR_FLOOR, sparse["error"]["rms"])],
                "r*",
                markersize=12,
                label=f"sparse grid, level {entry['level']} (build + render)"
                if row
                else f"sparse grid, level {entry['level']}",
            )
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(label)
            ax.set_ylabel("RMS pixel error (0..255)")
            ax.set_title(f"{entry['scene']}, level {entry['level']}")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its lines of the headline, its section of docs/PERFORMANCE.md, and the check of its results
def headline(data):
    """Per scene: the sparse grid's render against VTK's on the largest uniform grid measured."""
    if not data:
        return []
    lines = []
    for entry in data["scenes"]:
        sparse = entry["sparse"]
        done = [u for u in entry["uniform"] if "skipped" not in u]
        if not done:
            continue
        largest = done[-1]
        fp = largest["fixed_point"]
        lines.append(
            f"- **{entry['scene']}, level {entry['level']}, {data['config']['image'][0]}x"
            f"{data['config']['image'][1]}**: the sparse grid ({ru.size(sparse['coefficient_bytes'])} of "
            f"coefficients) renders in {ru.sec(sparse['render']['render_s'])} with RMS error "
            f"{sparse['error']['rms']:.2f} (0..255) against the fine-step reference; expanded to "
            f"{largest['n']}^3 ({ru.size(largest['array_bytes'])}, {ru.sec(largest['expand_s'])} to expand) VTK's "
            f"fixed-point mapper takes {ru.sec(fp['render_s'])} with RMS error {fp['error']['rms']:.2f}, "
            f"the smart mapper ({largest['smart']['render_mode']}) {ru.sec(largest['smart']['render_s'])} with "
            f"{largest['smart']['error']['rms']:.2f}."
        )
    return lines


def section(r, data):
    """Each scene's sparse grid against its uniform grids in VTK's mappers, then the CT head's voxels."""
    r.heading("Against uniform grids rendered by VTK")
    if data is None:
        r.add(ru.NOT_MEASURED, "")
        return
    c = data["config"]
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        f"Each built-in scene is built as a level-{c['level']} sparse grid, expanded with `vtkSparseGridProbe` "
        f"to uniform N^3 float64 grids and rendered by `vtkFixedPointVolumeRayCastMapper` and "
        f"`vtkSmartVolumeMapper` at {c['image'][0]}x{c['image'][1]}, with the transfer function, camera and "
        f"sample distance of the project's mapper ({ru.num(c['default_step_fraction_of_box'])} of the smallest box "
        f"side, its default; otherwise the project's mapper keeps its defaults, exact: no level of detail). "
        f"Errors (max abs / RMS in 0..255 / PSNR) are against the project's render at {c['reference_step']}; "
        f"the same render at {c['reference_check_step']} shows how converged that reference is. Times are medians of "
        f"{c['repeat']} renders after the first; the first render (uploads, tables) is listed apart. "
        "Peak RSS is per phase (expanding, rendering with one mapper), in a process of its own that holds "
        f"about {ru.size(data['scenes'][0]['sparse']['rss_after_import_bytes'])} after importing VTK and the "
        "project, before any data.",
        "",
    )
    for entry in data["scenes"]:
        scene_table(r, c, entry)
    r.image("uniform_speed_error.png", "render time against error")
    ct_head_table(r, data["ct_head"])


def scene_table(r, c, entry):
    """A scene's sparse render, its reference check and its uniform grids by both VTK mappers."""
    s = entry["sparse"]
    r.add(f"### {entry['scene']}, level {entry['level']}", "")
    rows = [
        [
            "sparse grid, project mapper",
            ru.size(s["coefficient_bytes"]),
            ru.sec(s["build_s"]) + " (build)",
            ru.size(s["render"]["peak_rss_bytes"]),
            ru.sec(s["render"]["first_render_s"]),
            ru.sec(s["render"]["render_s"]),
            ru.err(s["error"]),
        ],
        [
            f"reference check ({c['reference_check_step']})",
            "",
            "",
            "",
            ru.sec(entry["reference_check"]["render"]["first_render_s"]),
            "",
            ru.err(entry["reference_check"]["error"]),
        ],
    ]
    for u in entry["uniform"]:
        if "skipped" in u:
            rows.append([f"uniform {u['n']}^3", "skipped: " + u["skipped"], "", "", "", "", ""])
            continue
        for name, label in (("fixed_point", "fixed point"), ("smart", "smart")):
            m = u[name]
            mode = f" ({m['render_mode']})" if name == "smart" else ""
            rows.append(
                [
                    f"uniform {u['n']}^3, VTK {label}{mode}",
                    ru.size(u["array_bytes"]),
                    ru.sec(u["expand_s"]) + " (expand)",
                    ru.size(m["peak_rss_bytes"]),
                    ru.sec(m["first_render_s"]),
                    ru.sec(m["render_s"]),
                    ru.err(m["error"]),
                ]
            )
    r.add(
        *ru.table(
            [
                "render",
                "data memory",
                "preparation",
                "peak RSS while rendering",
                "first render",
                "render (median)",
                "error max / RMS / PSNR",
            ],
            rows,
        )
    )
    r.add(
        "Peak RSS while expanding: "
        + ", ".join(f"{u['n']}^3 {ru.size(u['peak_rss_expand_bytes'])}" for u in entry["uniform"] if "skipped" not in u)
        + ".",
        "",
    )
    r.image(f"uniform_images_{entry['scene']}.png", f"{entry['scene']} renders")


def ct_head_table(r, ct):
    """The CT head's voxels by VTK against its sparse grids by the project."""
    v = ct["voxels"]
    r.add(
        f"### CT head ({ct['volume']}, {'x'.join(map(str, v['dimensions']))} {v['dtype']} voxels)",
        "",
        "Here the original voxels rendered by VTK's fixed-point mapper are the reference; the sparse "
        "grids are built from the voxels (`vtkImageDataToSparseGrid`, trilinear samples, boundary "
        "hats) and rendered by the project. Error columns: against the VTK fixed-point render, and "
        "against the VTK smart-mapper render.",
        "",
    )
    rows = [
        [
            "voxels, VTK fixed point",
            ru.size(v["array_bytes"]),
            "",
            ru.size(v["fixed_point"]["peak_rss_bytes"]),
            ru.sec(v["fixed_point"]["render_s"]),
            "reference",
            "",
        ],
        [
            f"voxels, VTK smart ({v['smart']['render_mode']})",
            ru.size(v["array_bytes"]),
            "",
            ru.size(v["smart"]["peak_rss_bytes"]),
            ru.sec(v["smart"]["render_s"]),
            ru.err(v["smart"]["error_vs_fixed_point"]),
            "reference",
        ],
    ]
    for e in ct["sparse"]:
        rows.append(
            [
                f"sparse grid level {e['level']}, project mapper",
                ru.size(e["coefficient_bytes"]),
                ru.sec(e["convert_s"]) + " (convert)",
                ru.size(e["render"]["peak_rss_bytes"]),
                ru.sec(e["render"]["render_s"]),
                ru.err(e["error_vs_fixed_point"]),
                ru.err(e["error_vs_smart"]),
            ]
        )
    r.add(
        *ru.table(
            [
                "render",
                "data memory",
                "preparation",
                "peak RSS while rendering",
                "render (median)",
                "error vs VTK fixed point",
                "error vs VTK smart",
            ],
            rows,
        )
    )
    r.image("uniform_images_ct_head.png", "CT head renders")


def check_results(data):
    """What uniform.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert data["machine"]["mem_total_bytes"] > 0, "machine.mem_total_bytes"
    for entry in data["scenes"]:
        scene = entry["scene"]
        for name in ("reference", "reference_check", "sparse"):
            assert entry[name]["render"]["render_s"] > 0 and entry[name]["coefficient_bytes"] > 0, (scene, name)
        # The reference has converged: its check (twice its step) is closer to it than the sparse render.
        assert entry["reference_check"]["error"]["rms"] < entry["sparse"]["error"]["rms"], (scene, "reference_check")
        measured = [u for u in entry["uniform"] if "skipped" not in u]
        assert measured, (scene, "uniform: every size skipped")
        for u in measured:
            assert u["expand_s"] > 0 and u["array_bytes"] == u["n"] ** 3 * 8, (scene, u["n"], "expand_s, array_bytes")
            assert u["peak_rss_expand_bytes"] > 0, (scene, u["n"], "peak_rss_expand_bytes")
            for mapper in ("fixed_point", "smart"):
                m = u[mapper]
                assert m["render_s"] > 0 and m["first_render_s"] > 0 and m["peak_rss_bytes"] > 0, (scene, mapper)
                assert set(m["error"]) >= {"max_abs", "rms", "psnr_db"}, (scene, mapper, "error")
            assert u["smart"]["render_mode"], (scene, u["n"], "smart.render_mode")
    check_ct_head(data["ct_head"])
    assert bu.finite(data), "a number is not finite"


def check_ct_head(ct):
    assert ct["voxels"]["array_bytes"] > 0 and ct["voxels"]["fixed_point"]["render_s"] > 0, "ct_head.voxels"
    # The three CT errors are distances between the same three images: the triangle inequality holds.
    vtk_mappers = ct["voxels"]["smart"]["error_vs_fixed_point"]
    for e in ct["sparse"]:
        for measure in ("rms", "max_abs"):
            to_fixed_point, to_smart = e["error_vs_fixed_point"][measure], e["error_vs_smart"][measure]
            assert abs(to_fixed_point - to_smart) - 1e-9 <= vtk_mappers[measure] <= to_fixed_point + to_smart + 1e-9, (
                "ct_head.sparse",
                e["level"],
                measure,
            )
    for e in ct["sparse"]:
        assert e["render"]["render_s"] > 0 and e["error_vs_fixed_point"]["rms"] > 0 and e["error_vs_smart"], (
            "ct_head.sparse",
            e["level"],
        )


def main(argv=None):
    args, mode = bu.parse_mode(__doc__.splitlines()[0], "level 12, 400x300", argv, child_cases=True)
    if args.case:
        run_child(json.loads(args.case))
        return 0
    config = MODES[mode]
    os.makedirs(args.out, exist_ok=True)

    def log(message):
        print(f"bench_uniform: {message}", file=sys.stderr, flush=True)

    report = bu.header(BENCHMARK, mode)
    report["config"] = {k: v for k, v in config.items()}
    report["config"].update(
        {
            "reference_step": f"default step / {REFERENCE_REFINEMENT}",
            "reference_check_step": f"default step / {CHECK_REFINEMENT}",
            "sample_distance": "default step of the project's mapper for every mapper",
            "default_step_fraction_of_box": DEFAULT_STEP_FRACTION,
        }
    )
    start = time.perf_counter()
    cpu_start = bu.cpu_snapshot()
    with tempfile.TemporaryDirectory() as images:
        report["scenes"] = [analytic_entry(s, config, images, log) for s in config["scenes"]]
        report["ct_head"] = ct_entry(config, images, log)
        for entry in report["scenes"]:
            s = entry["scene"]
            panels = [
                (f"reference (step/{REFERENCE_REFINEMENT})", load(images, f"{s}_reference")),
                (f"sparse grid, level {entry['level']}", load(images, f"{s}_sparse")),
            ]
            for u in entry["uniform"]:
                if "skipped" not in u:
                    panels += [
                        (f"{u['n']}^3 fixed point", load(images, f"{s}_{u['n']}_fixed_point")),
                        (f"{u['n']}^3 smart", load(images, f"{s}_{u['n']}_smart")),
                    ]
            montage(os.path.join(args.out, f"uniform_images_{s}.png"), f"{s}: renders compared", panels)
        panels = [
            ("voxels, VTK fixed point", load(images, "ct_voxels_fixed_point")),
            ("voxels, VTK smart", load(images, "ct_voxels_smart")),
        ]
        panels += [
            (f"sparse grid, level {e['level']}", load(images, f"ct_sparse_{e['level']}"))
            for e in report["ct_head"]["sparse"]
        ]
        montage(os.path.join(args.out, "uniform_images_ct_head.png"), "CT head: renders compared", panels)
    plot_speed_error(os.path.join(args.out, "uniform_speed_error.png"), report["scenes"])
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    log(f"done in {report['seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
