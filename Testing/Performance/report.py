#!/usr/bin/env python3
"""Writes docs/PERFORMANCE.md from the benchmark results (results/*.json): every number in it comes
from those files; a section whose file is missing says how to produce it instead of failing.

Usage: report.py [--results DIR] [--out FILE]
"""

import argparse
import json
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_util as bu  # noqa: E402

OTHERS_NOTICEABLE = 0.1  # share of CPU time taken by other processes that makes timings suspect
NOT_MEASURED = "_Not measured yet: run `./sgvis bench`._"
SECTIONS = [
    "1. Against uniform grids rendered by VTK",
    "2. Level scaling",
    "3. Speed against error",
    "4. Parallel rendering",
    "5. Preview quality",
    "6. Sparse grid evaluation against Tasmanian",
    "7. SG++ and Tasmanian grids",
    "8. Across hosts",
    "9. Interaction",
    "10. Adaptive grids",
    "11. Walker before and after",
    "12. Deep grids",
]


def load(results, name):
    path = os.path.join(results, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def size(nbytes):
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes:.0f} B"


def sec(seconds):
    if seconds >= 100:
        return f"{seconds:.0f} s"
    if seconds >= 1:
        return f"{seconds:.2f} s"
    return f"{seconds * 1000:.3g} ms"


def num(value, digits=3):
    return f"{value:.{digits}g}" if isinstance(value, float) else str(value)


def err(e):
    """max / RMS / PSNR of an image_errors dict."""
    if e.get("identical"):
        return "0 / 0 / identical"
    return f"{e['max_abs']:.0f} / {e['rms']:.2f} / {e['psnr_db']:.1f} dB"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines + [""]


def machine_text(m):
    """CPU model, family/model, core count and widest vector extension of a results file's machine."""
    flags = m.get("vector_flags", [])
    vectors = "AVX-512" if "avx512f" in flags else "AVX2, no AVX-512" if "avx2" in flags else "no AVX2"
    ident = f"{m['vendor']} family {m['family']} model {m['model']}, " if m.get("vendor") else ""
    return f"{m['cpu']} ({ident}{m['cores']} cores, {vectors})"


def build_text(b):
    """Compiler and kernel flags of a results file's build."""
    return (
        f"{b['compiler']['id']} {b['compiler']['version']} {' '.join(b['kernel_flags'])} (SPARSEGRID_ARCH={b['arch']})"
    )


def source_line(data, name):
    share = data.get("other_processes_cpu_share")
    busy = ""
    if share is not None:
        busy = f"; other processes used {100 * share:.0f} % of the machine's CPU time meanwhile"
        if share > OTHERS_NOTICEABLE:
            busy += " (**times pessimistic: the cores were shared**)"
    where = f" on {machine_text(data['machine'])}" if "machine" in data else ""
    if "build" in data:
        where += f", kernels built by {build_text(data['build'])}"
    return (
        f"_From `{name}`: mode {data.get('mode', '?')}, run {data.get('date', '?')} at commit "
        f"{data.get('commit', '?')}{where}{busy}._"
    )


class Report:
    def __init__(self, results, out):
        self.results = results
        self.link_base = os.path.relpath(results, os.path.dirname(os.path.abspath(out)))
        self.lines = []

    def image(self, name, alt):
        if os.path.exists(os.path.join(self.results, name)):
            self.lines.append(f"![{alt}]({self.link_base}/{name})")
            self.lines.append("")

    def add(self, *lines):
        self.lines.extend(lines)


# ---------------------------------------------------------------------------------------------
def headline(uniform, levels, speed=None, core=None, deep=None):
    """The few numbers the README quotes."""
    lines = []
    if speed:
        at = [e for e in speed["per_ray"] if e["level"] == 12 and e["step_cells"] == 0.5]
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
            for mode, entry in speed["equal_error"].items()
            if entry["best"].get("speedup_at_equal_error")
        ]
        if gains:
            lines.append(
                f"- **At equal error** (within 1/255 of the exact image, level-12 galaxy) the incremental and "
                f"level-of-detail paths are faster than the best direct render by: {', '.join(gains)}."
            )
    if deep:
        lines += deep_headline(deep)
    if core:
        lines += core_headline(core)
    if uniform:
        for entry in uniform["scenes"]:
            sparse = entry["sparse"]
            done = [u for u in entry["uniform"] if "skipped" not in u]
            if not done:
                continue
            largest = done[-1]
            fp = largest["fixed_point"]
            lines.append(
                f"- **{entry['scene']}, level {entry['level']}, {uniform['config']['image'][0]}x"
                f"{uniform['config']['image'][1]}**: the sparse grid ({size(sparse['coefficient_bytes'])} of "
                f"coefficients) renders in {sec(sparse['render']['render_s'])} with RMS error "
                f"{sparse['error']['rms']:.2f} (0..255) against the fine-step reference; expanded to "
                f"{largest['n']}^3 ({size(largest['array_bytes'])}, {sec(largest['expand_s'])} to expand) VTK's "
                f"fixed-point mapper takes {sec(fp['render_s'])} with RMS error {fp['error']['rms']:.2f}, "
                f"the smart mapper ({largest['smart']['render_mode']}) {sec(largest['smart']['render_s'])} with "
                f"{largest['smart']['error']['rms']:.2f}."
            )
    if levels and levels["levels"]:
        top = levels["levels"][-1]
        lines.append(
            f"- **Level {top['level']}** ({top['points']} points): {size(top['coefficient_bytes'])} of coefficients, "
            f"built in {sec(top['build_s'])}, a {levels['config']['image'][0]}x{levels['config']['image'][1]} "
            f"frame in {sec(top['frame_s'])}; the uniform grid of the same resolution would need "
            f"{size(top['uniform_bytes'])}. On this machine a uniform float32 grid stops fitting in memory at "
            f"level {levels['uniform_stops_fitting_at_level']}."
        )
    return lines


def section_uniform(r, data):
    r.add(f"## {SECTIONS[0]}", "")
    if data is None:
        r.add(NOT_MEASURED, "")
        return
    c = data["config"]
    r.add(
        source_line(data, "uniform.json"),
        "",
        f"Each built-in scene is built as a level-{c['level']} sparse grid, expanded with `vtkSparseGridProbe` "
        f"to uniform N^3 float64 grids and rendered by `vtkFixedPointVolumeRayCastMapper` and "
        f"`vtkSmartVolumeMapper` at {c['image'][0]}x{c['image'][1]}, with the transfer function, camera and "
        f"sample distance of the project's mapper ({num(c['default_step_fraction_of_box'])} of the smallest box "
        f"side, its default; otherwise the project's mapper keeps its defaults, exact: no level of detail). "
        f"Errors (max abs / RMS in 0..255 / PSNR) are against the project's render at {c['reference_step']}; "
        f"the same render at {c['reference_check_step']} shows how converged that reference is. Times are medians of "
        f"{c['repeat']} renders after the first; the first render (uploads, tables) is listed apart. "
        "Peak RSS is per phase (expanding, rendering with one mapper), in a process of its own that holds "
        f"about {size(data['scenes'][0]['sparse']['rss_after_import_bytes'])} after importing VTK and the "
        "project, before any data.",
        "",
    )
    for entry in data["scenes"]:
        s = entry["sparse"]
        r.add(f"### {entry['scene']}, level {entry['level']}", "")
        rows = [
            [
                "sparse grid, project mapper",
                size(s["coefficient_bytes"]),
                sec(s["build_s"]) + " (build)",
                size(s["render"]["peak_rss_bytes"]),
                sec(s["render"]["first_render_s"]),
                sec(s["render"]["render_s"]),
                err(s["error"]),
            ],
            [
                f"reference check ({c['reference_check_step']})",
                "",
                "",
                "",
                sec(entry["reference_check"]["render"]["first_render_s"]),
                "",
                err(entry["reference_check"]["error"]),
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
                        size(u["array_bytes"]),
                        sec(u["expand_s"]) + " (expand)",
                        size(m["peak_rss_bytes"]),
                        sec(m["first_render_s"]),
                        sec(m["render_s"]),
                        err(m["error"]),
                    ]
                )
        r.add(
            *table(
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
            + ", ".join(
                f"{u['n']}^3 {size(u['peak_rss_expand_bytes'])}" for u in entry["uniform"] if "skipped" not in u
            )
            + ".",
            "",
        )
        r.image(f"uniform_images_{entry['scene']}.png", f"{entry['scene']} renders")
    r.image("uniform_speed_error.png", "render time against error")
    ct = data["ct_head"]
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
            size(v["array_bytes"]),
            "",
            size(v["fixed_point"]["peak_rss_bytes"]),
            sec(v["fixed_point"]["render_s"]),
            "reference",
            "",
        ],
        [
            f"voxels, VTK smart ({v['smart']['render_mode']})",
            size(v["array_bytes"]),
            "",
            size(v["smart"]["peak_rss_bytes"]),
            sec(v["smart"]["render_s"]),
            err(v["smart"]["error_vs_fixed_point"]),
            "reference",
        ],
    ]
    for e in ct["sparse"]:
        rows.append(
            [
                f"sparse grid level {e['level']}, project mapper",
                size(e["coefficient_bytes"]),
                sec(e["convert_s"]) + " (convert)",
                size(e["render"]["peak_rss_bytes"]),
                sec(e["render"]["render_s"]),
                err(e["error_vs_fixed_point"]),
                err(e["error_vs_smart"]),
            ]
        )
    r.add(
        *table(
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


def section_levels(r, data):
    r.add(f"## {SECTIONS[1]}", "")
    if data is None:
        r.add(NOT_MEASURED, "")
        return
    c = data["config"]
    r.add(
        source_line(data, "levels.json"),
        "",
        f"Scene {c['scene']}; build is `vtkSparseGridSource` (sampling and hierarchization); frame is a "
        f"{c['image'][0]}x{c['image'][1]} render by the project's mapper, median of {c['repeat']} after the first. "
        "The built-in scenes carry boundary hats, hence more points than the README's count without. "
        f"The uniform column is (2^n+1)^3 values of {data['uniform_bytes_per_value']} bytes, computed, not built, "
        f"against MemTotal = {size(data['mem_total_bytes'])}: it stops fitting at level "
        f"{data['uniform_stops_fitting_at_level']}.",
        "",
    )
    rows = [
        [
            row["level"],
            row["points"],
            size(row["coefficient_bytes"]),
            size(row["peak_rss_bytes"]),
            sec(row["build_s"]),
            sec(row["frame_s"]),
            size(row["uniform_bytes"]),
            "yes" if row["uniform_fits_in_memory"] else "**no**",
        ]
        for row in data["levels"]
    ]
    r.add(*table(["n", "points", "coefficients", "peak RSS", "build", "frame", "uniform grid", "uniform fits"], rows))
    r.image("levels.png", "level scaling")


def section_speed(r, data):
    r.add(f"## {SECTIONS[2]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/speed.json`, from `bench_speed.py`)", "")
        return
    w, h = data["image"]
    r.add(
        source_line(data, "speed.json"),
        "",
        f"Galaxy scene unless said, {w}x{h} pixels, one thread, median of {data['repeat']}. Steps are in "
        "finest mesh widths 2^-n of the box. _Direct_ evaluates every kept subspace at every sample; "
        "_incremental_ walks the exact cubic pieces between the grid's planes (`--evaluation`), with "
        "empty-space skipping; _LOD_ adds the blockwise `--epsilon` truncation.",
        "",
    )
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
            num(e["step_cells"]),
            f"{e['direct_us_per_ray']:.0f}",
            f"{e['incremental_us_per_ray']:.0f}",
            f"{e['speedup']:.1f}x",
            f"{e['incremental_noskip_us_per_ray']:.0f}",
            f"{e['speedup_noskip']:.1f}x",
            f"{e['max_difference_255']:.2g}",
            sec(e["prepare_seconds"]),
        ]
        for e in data["per_ray"]
    ]
    r.add(
        *table(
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
    r.add("### Frame time at equal error (within 1/255 of the exact image)", "")
    rows = []
    for mode, entry in data["equal_error"].items():
        best = entry["best"]

        def cell(path):
            e = best.get(path)
            if not e:
                return "not reached"
            what = f"step {num(e['step_cells'])}" if e.get("step_cells") else "exact pieces"
            if "eps" in e:
                what += f", eps {num(e['eps'])}"
            table_time = f", table {sec(e['prepare_seconds'])}" if e.get("prepare_seconds") else ""
            return f"{sec(e['seconds'])} ({what}, {e['max_difference_255']:.2f}/255{table_time})"

        speedup = best.get("speedup_at_equal_error")
        rows.append(
            [
                mode,
                cell("direct"),
                cell("incremental"),
                cell("incremental_lod"),
                f"**{speedup:.1f}x**" if speedup else "-",
            ]
        )
    r.add(*table(["mode", "direct", "incremental", "incremental + LOD", "speed-up"], rows))
    r.add("### Level of detail (X-ray): global against blockwise truncation", "")
    for scene, entry in data["lod"].items():
        r.add(f"{scene}: exact frame {sec(entry['exact_seconds'])}.", "")
        rows = [
            [
                num(e["eps"]),
                e["lod"],
                sec(e["seconds"]),
                f"{e['speedup']:.1f}x",
                f"{e['max_difference_255']:.2f}",
                f"{e['mean_kept_subspaces']:.0f}",
            ]
            for e in entry["rows"]
        ]
        r.add(
            *table(
                ["eps", "truncation", "frame", "speed-up", "max difference (1/255)", "kept subspaces per block"], rows
            )
        )
    fp = data.get("footprint")
    if fp:
        r.add(
            "### Dropping subspaces finer than a pixel",
            "",
            f"The box spans {fp['pixels_across_box']:.0f} pixels (pixel level {fp['pixel_level']:.1f}). Rendering the "
            "level-k scene equals dropping every subspace above level k. Measured, not kept: the errors below "
            "are far above 1/255.",
            "",
        )
        rows = [
            [e["scene"], e["level"], sec(e["seconds"]), f"{e['speedup']:.1f}x", f"{e['max_difference_255']:.1f}"]
            for e in fp["rows"]
        ]
        r.add(*table(["scene", "kept up to level", "frame", "speed-up", "max difference (1/255)"], rows))
    r.image("speed.png", "speed against error")


def section_parallel(r, parallel, pixel):
    r.add(f"## {SECTIONS[3]}", "")
    if parallel is None:
        r.add("### Measured", "", NOT_MEASURED, "")
    else:
        c = parallel["config"]
        r.add(
            "### Measured",
            "",
            source_line(parallel, "parallel.json"),
            "",
            f"`sgrender.py --stats` on {c['scene']} level {c['level']}, {c['image'][0]}x{c['image'][1]}, "
            f"median of {c['repeat']} runs (render time only; start-up and scene construction excluded). "
            "The machine has "
            f"{parallel['machine']['cores']} cores, so 2 ranks or 2 threads is its whole width.",
            "",
        )
        rows = [
            [
                r_["ranks"],
                r_["threads"],
                sec(r_["total_s"]),
                f"{r_['speedup_vs_serial']:.2f}",
                f"{r_['parallel_efficiency']:.2f}",
                f"{r_['load_balance']:.3f}",
            ]
            for r_ in parallel["runs"]
        ]
        r.add(
            *table(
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
    r.add("### Load balance simulated to many ranks", "")
    if pixel is None:
        r.add(NOT_MEASURED, "")
        return
    r.add(
        source_line(pixel, "pixel_order.json"),
        "",
        "Per-pixel costs are the samples per ray of a proxy render; each scheme assigns the pixels to "
        "ranks and the table gives fastest / slowest rank load (1 is perfect).",
        "",
    )
    for name, scene in pixel["load_balance"].items():
        schemes = scene["schemes"]
        counts = [row["ranks"] for row in next(iter(schemes.values()))]
        shown = sorted({counts[0], counts[len(counts) // 2], counts[-1]})
        rows = []
        for scheme, entries in schemes.items():
            by_count = {e["ranks"]: e for e in entries}
            rows.append([scheme] + [f"{by_count[n]['fastest_over_slowest']:.3f}" for n in shown])
        r.add(f"**{name}** ({scene['image'][0]}x{scene['image'][1]})", "")
        r.add(*table(["scheme"] + [f"{n} ranks" for n in shown], rows))
        r.image(f"pixel_balance_{name}.png", f"load balance {name}")


def section_preview(r, pixel):
    r.add(f"## {SECTIONS[4]}", "")
    if pixel is None:
        r.add(NOT_MEASURED, "")
        return
    r.add(
        source_line(pixel, "pixel_order.json"),
        "",
        "PSNR (dB) / SSIM of the preview after a fraction of the rays against the final image: four "
        "orders, each *interpolated* (the renderer's pull-push previews, `sparsegrid.reconstruct`, applied "
        "to every order alike) and with *nearest fill*, and the sparse grid order with the block fill "
        "previews used before. Goal: the sparse grid order at least as good as every other order at "
        "every fraction under each reconstruction.",
        "",
    )
    for name, data in pixel["preview"].items():
        orders = data["series"]
        fractions = [e["fraction"] for e in next(iter(orders.values()))]
        rows = [[order] + [f"{e['psnr']:.1f} / {e['ssim']:.3f}" for e in entries] for order, entries in orders.items()]
        met = ", ".join(f"{r}: {'met' if ok else 'NOT met'}" for r, ok in data["goal"].items())
        r.add(f"**{name}** (goal {met})", "")
        r.add(*table(["order, reconstruction"] + [f"{100 * f:g} %" for f in fractions], rows))
        r.image(f"pixel_preview_{name}.png", f"preview {name}")


def core_headline(core):
    top = core["results"][-1]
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
        + f"; measured on {machine_text(core['machine'])}, "
        + f"kernels {' '.join(core['build']['arch_flags']) or 'without -march'}."
    ]
    compared = [e for e in core["instruction_sets"]["results"] if "native_over_x86_64_v3" in e]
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


def section_core(r, data):
    r.add(f"## {SECTIONS[5]}", "")
    if data is None:
        r.add(NOT_MEASURED, "")
        return
    threads = [str(t) for t in data["threads"]]
    r.add(
        source_line(data, "core.json"),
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
        rows.append(row + [sec(e["hierarchize_s"]), f"{e['max_error']:.2g}"])
    header = ["n", "grid points"] + [f"points/s, {n} thread{'s' * (n != '1')}" for n in threads]
    for n in threads:
        header += [f"Tasmanian points/s, {n} thread{'s' * (n != '1')}", "speed-up"]
    r.add(*table(header + ["SG++ points/s, 1 thread", "speed-up", "hierarchize", "max error"], rows))
    r.image("core_throughput.png", "core throughput")
    section_instruction_sets(r, data)


def section_instruction_sets(r, data):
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
    r.add(*table(["n", "grid points", "x86-64-v3 points/s", "native points/s", "native / x86-64-v3"], rows))


def section_interop(r, data):
    r.add(f"## {SECTIONS[6]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/interop.json`, from `bench_interop.py`)", "")
        return
    c, threads = data["config"], [str(t) for t in data["threads"]]
    r.add(
        source_line(data, "interop.json"),
        "",
        "Each library wrote regular grids of rising level (SG++ linearBoundary, Tasmanian localp-boundary) "
        f"until the next would take more than {sec(c['write_budget_s'])} to build and write; the largest "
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
            size(e["file_bytes"]),
            f"{sec(e['library_write_s'])} (build {sec(e['library_build_s'])})",
            f"{'regular' if e['read_as_regular'] else 'adaptive'} ({e['points_read']})",
            sec(e["read_s"]),
            size(e["peak_rss_delta_bytes"]),
            sec(e["library_read"]["seconds"]),
            size(e["library_read"]["peak_rss_delta_bytes"]),
        ]
        for e in data["reading"]["cases"]
    ]
    r.add(
        *table(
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
                    sec(f["frame_s"][t]),
                    f"{sec(f['library_samples_s'][t])} ({f['library_over_frame'][t]:.1f}x)" if theirs else "",
                ]
            )
    r.add(
        *table(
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


def slots_text(slots):
    return " + ".join(f"{n} on {host}" for host, n in slots.items())


def phase_row(t):
    p = t["per_pass_s"]
    if t["program"] == "sgrender":
        return [
            "sgrender",
            slots_text(t["slots"]),
            t["passes"],
            sec(p["cast"]),
            sec(p["gather"]),
            sec(p["display"]),
            sec(p["other"]),
            sec(t["total_s"] / t["passes"]),
        ]
    return [
        "pvserver (client wall)",
        slots_text(t["slots"]),
        f"{t['frames']} x {t['passes_per_frame']}",
        sec(p["cast_estimate"]) + " (estimate)",
        sec(p["composite_transfer_display"]) + " (with display)",
        "",
        "",
        sec(p["client_wall"]),
    ]


def section_adaptive(r, data):
    r.add(f"## {SECTIONS[9]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/adaptive.json`, from `bench_adaptive.py`)", "")
        return
    r.add(
        source_line(data, "adaptive.json"),
        "",
        f"Closed point sets refined `depth` levels deep around each of {data['config']['sources']} random "
        "points (per point every 1D ancestor, tensor products within the level sum depth + 2; their "
        "union), interpolating a sum of Gaussians; evaluated on one thread each (Tasmanian with "
        "OMP_NUM_THREADS=1) at uniform points and at points clustered at every scale around the sources.",
        "",
    )
    rows = []
    for e in data["depths"]:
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
        *table(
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
    s = data["scene"]
    frames = {
        e: ", ".join(f"{sec(v)} on {t} thread{'s' * (t != '1')}" for t, v in times.items())
        for e, times in s["frame_s"].items()
    }
    ratios = ", ".join(f"{v:.2g} on {t} thread{'s' * (t != '1')}" for t, v in s["incremental_over_direct"].items())
    half = s["half_step_errors"]
    previews = "; ".join(
        f"after {k} of the rays PSNR {p['errors']['psnr_db']:.1f} dB" for k, p in s["previews"].items()
    )
    r.add(
        f"The point-source scene refined from level 3 (threshold {s['threshold']:g}, at most {s['max_points']} "
        f"points): {s['points']} points, {size(s['memory_bytes'])}, levels up to {s['max_levels']}. The smallest "
        f"regular grid holding it is of level {s['embedding_level']}: {size(s['embedding_bytes'])} of "
        f"coefficients, {s['embedding_over_machine_memory']:.3g} times this machine's memory. Its error "
        f"against the analytic Gaussian: {s['max_error_near_source']:.2g} near the source, "
        f"{s['max_error_elsewhere']:.2g} elsewhere. A {s['image'][0]}x{s['image'][1]} emission-absorption "
        f"frame around the source ({s['samples']} samples): by direct evaluation {frames['direct']}; by the "
        f"incremental walker {frames['incremental']} (incremental / direct: {ratios}; its block table of "
        f"level {s['block_level']}, {s['mean_kept_subspaces']:.0f} subspaces a block on average, is "
        f"included and took {sec(s['prepare_s'])}). Against the walker's frame at half the step: "
        f"direct {half['direct']['max_abs']:.0f}/255, incremental {half['incremental']['max_abs']:.0f}/255 at "
        f"most; the two frames differ by {s['incremental_vs_direct']['max_abs']:.0f}/255 at most. "
        f"Previews: {previews}.",
        "",
    )
    g = data["regular_path"]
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
    r.image("adaptive.png", "Adaptive grids")


def section_walker(r, data):
    r.add(f"## {SECTIONS[10]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/walker.json`, from `bench_walker.py`)", "")
        return
    u, w = data["user"], data["walker"]
    r.add(source_line(data, "walker.json"), "")
    rows = []
    for name, label in (
        ("default", "default (transparent up to the median)"),
        ("old", "old (up to 15 % of the range)"),
    ):
        e = u["looks"][name]
        rows.append(
            [
                label,
                sec(e["direct"]["ray_seconds"]),
                sec(e["incremental"]["ray_seconds"]),
                e["incremental"]["samples"],
                f"{e['direct_over_incremental']:.1f}x",
            ]
        )
    r.add(
        f"`{u['command']}` on {u['ranks']} rank x {u['threads']} threads, ray seconds, median of {u['repeat']}:",
        "",
        *table(["look", "direct", "incremental", "incremental pieces", "direct / incremental"], rows),
    )
    rows = []
    for f in w["frames"]:
        for tf, e in f["transfers"].items():
            b, a, q = e["before"], e["after"], e["after_over_before"]
            rows.append(
                [
                    f["level"],
                    f"{f['image'][0]}x{f['image'][1]}",
                    "bench_speed.py's" if tf == "speed" else "default look",
                    f"{b['direct_us_per_ray']:.0f} -> {a['direct_us_per_ray']:.0f} ({q['direct_us_per_ray']:.3f})",
                    f"{b['incremental_us_per_ray']:.0f} -> {a['incremental_us_per_ray']:.0f} "
                    f"({q['incremental_us_per_ray']:.3f})",
                    f"{b['incremental_samples']} -> {a['incremental_samples']}",
                    "yes" if all(e["same_pixels"].values()) else "**no**",
                ]
            )
    goal = u["goal"]
    dirty = w.get("after_uncommitted_core_files")
    after = w["after"] + (f" (uncommitted changes to {', '.join(dirty)})" if dirty else "")
    r.add(
        f"The walker itself (`BenchWalker.cxx` compiled against the cores of {w['base']} and of {after}, run "
        f"alternately, 1 thread, step {w['frames'][0]['step_cells']:g} cells, median of {w['repeat']}): us per ray "
        "before -> after (after / before).",
        "",
        *table(
            ["n", "image", "table", "direct", "incremental", "incremental pieces", "same pixels"],
            rows,
        ),
        f"With the default look incremental is {goal['ratio']:.1f}x faster than direct (goal >= "
        f"{goal['direct_over_incremental_at_least']:g}x: {'met' if goal['met'] else '**not met**'}), with the old "
        f"look {u['looks']['old']['direct_over_incremental']:.1f}x; the walker against {w['base']} is "
        f"{'no slower' if w['no_slower'] else '**slower**'} on bench_speed.py's table (after / before at most "
        f"{1 + w['no_slower_tolerance']:g}) and renders {'the same' if w['same_pixels'] else '**other**'} pixels."
        + (
            " So what sets the ratio is the look: transparent only below the median, it leaves empty-space "
            "skipping almost no block to skip (the incremental pieces above)."
            if w["no_slower"]
            and not goal["met"]
            and u["looks"]["old"]["direct_over_incremental"] >= goal["direct_over_incremental_at_least"]
            else ""
        ),
        "",
    )
    r.image("walker.png", "walker regression: direct / incremental by look, and after / before")


DEEP_CASES = (
    ("preview", "(a) first 6.25 % of the rays, table included"),
    ("whole", "(b) whole image"),
    ("exact", "(c) exact (eps 0) whole image"),
)


def met_text(goal):
    return f"<= {goal['at_most_units']:g} units: {'met' if goal['met'] else '**not met**'}"


def deep_headline(data):
    """Level 16's goals in units of VTK's still render, from bench_deep.py."""
    l16, unit = data["level16"], data["unit"]
    auto, goals = l16["paths"]["auto"], l16["goals"]
    w, h = l16["image"]
    exact = auto["exact"]
    return [
        f"- **Level {l16['level']}** (galaxy, {auto['points']} coefficients, {w}x{h}, eps {num(data['eps'])}, "
        f"auto took the {l16['auto_took']} path): the first 6.25 % of the rays with the table in "
        f"{sec(auto['preview']['seconds'])} ({auto['preview']['units']:.1f} units, goal {met_text(goals['preview'])}), "
        f"the whole image in {sec(auto['whole']['seconds'])} ({auto['whole']['units']:.0f} units, goal "
        f"{met_text(goals['whole'])}), the exact frame in {sec(exact['seconds'])}"
        + (" (estimated)" if exact["estimated"] else "")
        + f"; a unit is VTK's fixed-point still render of a {unit['n']}^3 resample, {sec(unit['render_s'])}."
    ]


def deep_cell(e):
    """Seconds and units of one render entry, the table's part, and whether it was estimated."""
    text = f"{sec(e['seconds'])} = {e['units']:.1f} units (table {sec(e['table_seconds'])})"
    if e["estimated"]:
        text += f", estimated from {e['pilot_rays']} rays"
    return text


def deep_row(level, entry, frames):
    """A row of the deeper levels' table: what the child measured, or why there is nothing."""
    for reason in ("skipped", "refused"):
        if reason in entry:
            return [level, size(entry["expected_coefficient_bytes"]), f"{reason}: {entry[reason]}", "", "", ""]
    if "failed" in entry:
        last = entry["failed"].strip().splitlines()[-1:] or ["?"]
        return [level, size(entry["expected_coefficient_bytes"]), f"**failed**: {last[0][:200]}", "", "", ""]
    first, second = frames["first"], frames["second"]
    return [
        level,
        f"{size(entry['coefficient_bytes'])} ({entry['points']} points)",
        sec(entry["build_seconds"]),
        size(entry["peak_rss_bytes"]),
        f"{sec(first['seconds'])} = {first['units']:.1f} units (table {sec(first['table_seconds'])}, "
        f"{first['evaluation']})",
        f"{sec(second['ray_seconds'])} = {second['ray_units']:.1f} units",
    ]


def section_deep(r, data):
    r.add(f"## {SECTIONS[11]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/deep.json`, from `bench_deep.py`)", "")
        return
    unit, l16 = data["unit"], data["level16"]
    paths, goals = l16["paths"], l16["goals"]
    auto = paths["auto"]
    w, h = l16["image"]
    r.add(source_line(data, "deep.json"), "")
    transfer = data["transfer"]
    same = ""
    if "error_vs_auto_whole" in unit:
        same = (
            f" Its image and the sparse grid's whole image (b, auto) differ by RMS "
            f"{unit['error_vs_auto_whole']['rms']:.1f} (0..255): the same view, less the detail the resample loses."
        )
    r.add(
        f"**The unit**: VTK's `vtkFixedPointVolumeRayCastMapper` still render of the level-{unit['level']} "
        f"galaxy resampled to {unit['n']}^3 {unit['dtype']} ({size(unit['array_bytes'])}), "
        f"{unit['image'][0]}x{unit['image'][1]}, sample distance {num(unit['sample_distance'])} (the project's "
        f"default step), median of {unit['repeat']} renders after the first: **{sec(unit['render_s'])}** (first "
        f"render {sec(unit['first_render_s'])}). Every render here: emission-absorption with bench_speed.py's "
        f"table over ({num(transfer['range'][0])}, {num(transfer['range'][1])}), unit distance "
        f"{num(transfer['unit_distance'])}, the tests' camera, {data['ranks']} rank x all cores.{same}",
        "",
    )
    r.add(f"### Level {l16['level']}, {w}x{h}, eps {num(data['eps'])}", "")
    r.add(
        f"Galaxy with boundary hats: {auto['points']} coefficients ({size(auto['coefficient_bytes'])}), built in "
        f"{sec(auto['build_seconds'])}; default step {num(auto['whole']['step'])}. Wall time of a fresh "
        "`sparsegrid.render` call, which builds the level-of-detail table (its part in brackets), and in units. "
        f"`auto` took the **{l16['auto_took']}** path, which is measured whole. An explicit path's exact frame "
        "marked estimated is its pilot's estimate (the first rays of the progressive order, table included, "
        "the rays' time scaled to the whole image), reported where the pilot predicted more than "
        f"{sec(data['exact_budget_s']) if data.get('exact_budget_s') else 'the budget'}.",
        "",
    )
    rows = []
    for name, label in DEEP_CASES:
        goal = met_text(goals[name]) if name in goals else "reported"
        rows.append([label] + [deep_cell(paths[p][name]) for p in ("auto", "incremental", "direct")] + [goal])
    rows.append(["peak RSS"] + [size(paths[p]["peak_rss_bytes"]) for p in ("auto", "incremental", "direct")] + [""])
    r.add(*table(["case", f"auto ({l16['auto_took']})", "incremental", "direct", "goal (auto)"], rows))
    iw, ih = data["deep_image"]
    r.add(
        f"### Deeper: {iw}x{ih}, eps {num(data['eps'])}, auto",
        "",
        f"Each level in a child process of its own (peak RSS is its own; level {l16['level']}'s is the auto "
        "child above, which also rendered these frames). First frame: a fresh call, table included; second "
        "frame: its rays only, since a renderer keeps the table across frames.",
        "",
    )
    rows = [deep_row(l16["level"], auto, auto["deep_frames"])]
    rows += [deep_row(e["level"], e, e) for e in data["deep"]]
    r.add(*table(["level", "coefficients", "build", "peak RSS", "first frame", "second frame"], rows))
    if data["mode"] == "standard":
        r.add("Level 20 is measured by `bench_deep.py --full` only (its build alone takes many minutes).", "")
    r.add(deep_meaning(data), "")
    r.image("deep.png", "level 16 in units against the goals, and deeper levels")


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


def section_multihost(r, data):
    r.add(f"## {SECTIONS[7]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/multihost.json`, from `bench_multihost.py`; needs root)", "")
        return
    r.add(source_line(data, "multihost.json"), "")
    if "skipped" in data:
        r.add(f"Skipped, no test hosts (network namespaces) here: {data['skipped']}.", "")
        return
    c = data["config"]
    r.add(
        f"Test hosts on one machine: {data['network_here']}. Galaxy level {c['level']}, one thread per rank; "
        f"the machine has {data['machine']['cores']} cores, which {c['ranks']} ranks (and the client) share, so "
        "waits at the collectives are long. A link here is a memory copy between namespaces, not a wire: "
        "1 against 2 hosts shows the cost of the path through the TCP stack and the bridge, not of a "
        "network; the model below puts the bytes on real ones.",
        "",
    )
    section_multihost_phases(r, data)
    section_multihost_bytes(r, data)
    section_multihost_model(r, data["model"])
    r.image("multihost.png", "rendering across hosts")


def section_multihost_phases(r, data):
    c = data["config"]
    r.add(
        "### Where a pass goes",
        "",
        f"sgrender: the run of median total time of {c['repeat']}, its `--stats` divided by its passes: "
        "casting is the slowest rank's, gather is rank 0's gather seconds less its wait for the slowest rank "
        "(that wait is casting), display is rank 0 drawing the frame, other is the rest of the total "
        "(the render window, Python between passes). pvserver: the median of the client's timed Render() "
        f"calls, {c['passes']} passes a frame (the first of each frame, a restart, apart); the client cannot "
        "see the servers' casting, so it is estimated from the sgrender run's casting seconds per ray of "
        "its slowest rank times the rays per rank per pass, and the rest of the wall time is IceT "
        "compositing, the transfer to the client and display.",
        "",
    )
    r.add(
        *table(
            ["program", "ranks", "passes", "casting", "gather / compositing", "display", "other", "per pass"],
            [phase_row(t) for t in data["timing"]],
        )
    )
    restarts = [
        f"{slots_text(t['slots'])} {sec(t['restart_pass_s'])}" for t in data["timing"] if t["program"] == "pvserver"
    ]
    if restarts:
        r.add(f"pvserver's restart passes (the geometry AllReduce, a new ray caster): {', '.join(restarts)}.", "")


def section_multihost_bytes(r, data):
    r.add(
        "### Bytes per frame",
        "",
        "sgrender on 2 hosts, the bytes on the links (each host's veth) and on each host's loopback "
        f"(ranks on one host), less those of the same command at {'x'.join(map(str, data['baseline_size']))} "
        "beyond its own payload (start-up, MPI initialisation). The payload is the gather's: every rank but "
        "rank 0 sends 8 bytes per pixel it rendered (between hosts: the pixels of h2's ranks).",
        "",
    )
    rows = [
        [
            f"{e['image'][0]}x{e['image'][1]}",
            slots_text(e["slots"]),
            size(e["per_frame"]["inter_host"]),
            f"{e['per_pixel']['inter_host']:.2f} ({e['expected_per_pixel']['inter_host']:.2f})",
            size(e["per_frame"]["intra_host"]),
            f"{e['per_pixel']['intra_host']:.2f} ({e['expected_per_pixel']['intra_host']:.2f})",
        ]
        for e in data["bytes"]
    ]
    r.add(
        *table(
            [
                "image",
                "ranks",
                "between hosts per frame",
                "bytes per pixel (payload)",
                "within hosts per frame",
                "bytes per pixel (payload)",
            ],
            rows,
        )
    )
    for t in data["timing"]:
        if t["program"] == "pvserver":
            b = t["per_pass_bytes_per_pixel"]
            r.add(
                f"- pvserver {slots_text(t['slots'])}, per pass and image pixel: {b['inter_host']:.2f} bytes between "
                f"the server hosts, {b['intra_host']:.2f} within them, {b['to_client']:.2f} to the client; "
                f"{(b['inter_host'] + b['intra_host']) * t['passes_per_frame']:.1f} between ranks per frame of "
                f"{t['passes_per_frame']} passes (IceT composites the whole image every pass)."
            )
    r.add("")


def section_multihost_model(r, m):
    w, h = m["image"]
    cal = m["networks"]["calibrated here"]
    networks = ", ".join(
        f"{name}: {n['bytes_per_s'] / 1e9:.3g} GB/s, {n['latency_s'] * 1e6:.3g} us latency"
        for name, n in m["networks"].items()
        if name != "calibrated here"
    )
    b = m["bytes_per_pixel"]
    r.add(
        f"### Compositing modelled to {', '.join(map(str, m['ranks']))} ranks at {w}x{h}",
        "",
        f"Networks: {networks}; calibrated here: {cal['bytes_per_s'] / 1e6:.3g} MB/s, rank 0's gather seconds "
        f"per frame over the bytes it received per frame ({cal['from']}); it includes {cal['includes']}. "
        f"Gather: rank 0 "
        f"receives {b['gather']} bytes per pixel from every other rank's share, p - 1 messages in a row. "
        f"Binary swap: log2 p rounds exchanging RGBA8 + depth ({b['composite']} bytes per pixel, "
        f"8 N (1 - 1/p) bytes a rank), then the {b['display']}-byte colour collected on one rank. Geometry "
        f"AllReduce (MIN, {b['geometry']} bytes per pixel) at each restart: reduce-scatter + allgather.",
        "",
    )
    rows = [
        [scheme, network] + [sec(s[str(p)]) for p in m["ranks"]]
        for scheme, by_network in m["seconds"].items()
        for network, s in by_network.items()
    ]
    r.add(*table(["scheme", "network"] + [f"{p} ranks" for p in m["ranks"]], rows))
    check = m.get("check_against_pvserver")
    if check:
        r.add(
            f"Check: the calibrated binary swap at {check['setting']} predicts "
            f"{sec(check['binary_swap_calibrated_s'])}; pvserver's measured compositing + transfer + display was "
            f"{sec(check['measured_composite_transfer_display_s'])}.",
            "",
        )
    r.add("The model leaves out: " + "; ".join(m["leaves_out"]) + ".", "")


def psnr_text(stats_or_error):
    """PSNR of an image_errors dict, or the median (min) of bench_interaction's per-frame stats."""

    def one(db):
        return "identical" if db >= 999.0 else f"{db:.1f} dB"

    if "median" in stats_or_error:
        return f"{one(stats_or_error['median'])} ({one(stats_or_error['min'])})"
    return "identical" if stats_or_error.get("identical") else one(stats_or_error["psnr_db"])


def interaction_headline(data):
    """The orbit on the most ranks at the middle budget, and VTK's fixed-point mapper beside it."""
    if not data:
        return []
    c = data["config"]
    budget = c["budgets"][len(c["budgets"]) // 2]
    orbit = data["orbits"][-1]
    run = next(x for x in orbit["runs"] if x["budget_s"] == budget)
    fp = data["fixed_point"]
    fp_run = next(x for x in fp["runs"] if x["budget_s"] == budget)
    final = "bit-identical to the one-pass image" if run["final_identical_to_reference"] else "**not** identical"
    return [
        f"- **Interaction** ({c['scene']} level {c['level']}, {c['image'][0]}x{c['image'][1]}, {c['steps']}-step "
        f"orbit, {sec(budget)} budget, {orbit['ranks']} ranks): frames take {sec(run['frame_s']['median'])} "
        f"median ({sec(run['frame_s']['max'])} max) with {100 * run['fraction']['median']:.2g} % of the rays, "
        f"PSNR {psnr_text(run['psnr_db'])}; once the camera stops the final image ({final}) follows in "
        f"{sec(run['time_to_final_s'])}. VTK's fixed-point mapper on the {fp['n']}^3 expansion: "
        f"{sec(fp_run['frame_s']['median'])} frames at PSNR {psnr_text(fp_run['psnr_db'])}."
    ]


def section_interaction(r, data):
    r.add(f"## {SECTIONS[8]}", "")
    if data is None:
        r.add(NOT_MEASURED + " (`results/interaction.json`, from `bench_interaction.py`)", "")
        return
    c, refs, fp = data["config"], data["references"], data["fixed_point"]
    w, h = c["image"]
    r.add(
        source_line(data, "interaction.json"),
        "",
        f"A {c['steps']}-step camera orbit ({num(c['azimuth_step_deg'])} degrees of azimuth a step) of the "
        f"{c['scene']} scene at level {c['level']}, {w}x{h}; every step renders once and that render is the "
        "displayed frame. The project's mapper sizes each pass in time (`SetPassTime`, the budget). Frame: "
        "the wall time of the window's Render() on rank 0 (casting, gathering the pixels, drawing the frame and "
        "the outline). Rays: the fraction of the image's rays done. PSNR: the displayed frame (previews, "
        "background and outline included) against the full image of the project's mapper at that camera, "
        f"rendered in one pass ({sec(refs['render_s']['median'])} median on 1 rank x {refs['threads']} "
        "threads); median (min) over the orbit. Once the camera stops, budgeted passes go on until the image "
        "is complete: the time to the final image counts from the last step's Render() (that frame included). "
        f"Each configuration first renders one pass at the starting camera; ranks run under `{c['mpiexec']}` "
        f"and share the machine's {data['machine']['cores']} cores.",
        "",
    )
    rows = []
    for orbit in data["orbits"]:
        for run in orbit["runs"]:
            fraction = run["fraction"]
            rows.append(
                [
                    f"{orbit['ranks']} x {orbit['threads']}",
                    sec(run["budget_s"]),
                    sec(run["frame_s"]["median"]),
                    sec(run["frame_s"]["max"]),
                    f"{run['frames_over_budget']} of {len(run['frames'])}",
                    f"{100 * fraction['median']:.3g} % ({100 * fraction['min']:.3g}..{100 * fraction['max']:.3g})",
                    psnr_text(run["psnr_db"]),
                    f"{sec(run['time_to_final_s'])} ({run['passes_to_final']})",
                    "yes" if run["final_identical_to_reference"] else "**no**",
                ]
            )
    r.add(
        *table(
            [
                "ranks x threads",
                "budget",
                "frame (median)",
                "frame (max)",
                "frames over budget",
                "rays (median, min..max)",
                "PSNR median (min)",
                "to the final image (passes)",
                "final = reference",
            ],
            rows,
        )
    )
    share = statistics.median(run["allocated_share_of_budget"] for run in fp["runs"])
    checked = all(run["allocated_as_expected"] for run in fp["runs"])
    culler = "as the frustum coverage culler's multipliers say" if checked else "**not** as the culler's say"
    r.add(
        f"VTK's `vtkFixedPointVolumeRayCastMapper` ({fp['threads']} threads) on the grid expanded to {fp['n']}^3 "
        f"({fp['dtype']}, {size(fp['array_bytes'])}, {sec(fp['expand_s'])} to expand), `AutoAdjustSampleDistances` "
        "on, driven by the render window's DesiredUpdateRate = 1 / budget over the same orbit. The renderer "
        f"shares that time among the props by screen coverage: the volume gets {100 * share:.0f} % of it, the "
        f"outline's box the rest ({culler}). Interactive frames step {num(fp['interactive_sample_distance'])} "
        f"along the rays (twice the still step {num(fp['sample_distance'])}, the project's default, as VTK "
        "doubles it when it locks the step to the spacing) and cast one ray per ImageSampleDistance^2 pixels; "
        f"once the camera stops it renders still (DesiredUpdateRate {num(fp['still_update_rate'])}). Its errors "
        "are against the same references of the project's mapper, so they include the "
        f"{fp['n']}^3 discretisation of the grid: its full-quality still render ({sec(fp['still_render_s'])}; "
        f"the first, with its tables, {sec(fp['setup_render_s'])}) is at "
        f"{psnr_text(fp['still_error_vs_reference'])}.",
        "",
    )
    rows = [
        [
            sec(run["budget_s"]),
            sec(run["allocated_render_time_s"]["median"]),
            sec(run["frame_s"]["median"]),
            sec(run["frame_s"]["max"]),
            f"{run['image_sample_distance']['median']:.2f} ({run['image_sample_distance']['min']:.2f}.."
            f"{run['image_sample_distance']['max']:.2f})",
            psnr_text(run["psnr_db"]),
            sec(run["still_after_stop_s"]),
            psnr_text(run["still_error"]),
        ]
        for run in fp["runs"]
    ]
    r.add(
        *table(
            [
                "budget",
                "allotted to the volume",
                "frame (median)",
                "frame (max)",
                "image sample distance (median, min..max)",
                "PSNR median (min)",
                "still render once stopped",
                "its PSNR",
            ],
            rows,
        )
    )
    r.image("interaction.png", "camera orbit: frame time, PSNR and rays per step")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default=bu.RESULTS)
    parser.add_argument("--out", default=DEFAULT_OUT)
    args = parser.parse_args(argv)
    uniform, levels = load(args.results, "uniform.json"), load(args.results, "levels.json")
    pixel = load(args.results, "pixel_order.json")
    m = bu.machine()
    r = Report(args.results, args.out)
    r.add(
        "# Performance: speed against error",
        "",
        "Generated by `Testing/Performance/report.py` from `Testing/Performance/results/*.json` "
        "(`./sgvis bench` runs the benchmarks at their standard sizes, `./sgvis bench --full` at the "
        "larger sizes); do not edit by hand.",
        "",
        f"- report written {time.strftime('%Y-%m-%d %H:%M:%S')} at commit {bu.commit()} on "
        f"{machine_text(m)}, {size(m['mem_total_bytes'])} memory; each section names the run, commit, "
        "machine and build of its results.",
        "- level n: finest mesh width 2^-n (SG++ `regular(n)`, Tasmanian depth n-1); image errors are "
        "in 8-bit pixel units (0..255).",
        "",
    )
    speed, core = load(args.results, "speed.json"), load(args.results, "core.json")
    interaction, deep = load(args.results, "interaction.json"), load(args.results, "deep.json")
    top = headline(uniform, levels, speed, core, deep) + interaction_headline(interaction)
    if top:
        r.add("## Headline", "", *top, "")
    section_uniform(r, uniform)
    section_levels(r, levels)
    section_speed(r, speed)
    section_parallel(r, load(args.results, "parallel.json"), pixel)
    section_preview(r, pixel)
    section_core(r, core)
    section_interop(r, load(args.results, "interop.json"))
    section_multihost(r, load(args.results, "multihost.json"))
    section_interaction(r, interaction)
    section_adaptive(r, load(args.results, "adaptive.json"))
    section_walker(r, load(args.results, "walker.json"))
    section_deep(r, deep)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w") as f:
        f.write("\n".join(r.lines).rstrip() + "\n")
    print(f"report: wrote {args.out}", file=sys.stderr)
    if os.path.abspath(args.out) == os.path.abspath(DEFAULT_OUT):
        update_readme(top)
    return 0


README = os.path.join(bu.ROOT, "README.md")
DEFAULT_OUT = os.path.join(bu.ROOT, "docs", "PERFORMANCE.md")
BEGIN, END = "<!-- headline: written by Testing/Performance/report.py -->", "<!-- end of headline -->"


def update_readme(lines):
    """Puts the headline between the README's markers, so its numbers are the run's too."""
    with open(README) as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        return
    before, rest = text.split(BEGIN, 1)
    after = rest.split(END, 1)[1]
    with open(README + ".part", "w") as f:
        f.write(before + BEGIN + "\n" + "\n".join(lines) + "\n" + END + after)
    os.replace(README + ".part", README)


if __name__ == "__main__":
    sys.exit(main())
