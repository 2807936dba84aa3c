#!/usr/bin/env python3
"""Interaction: a camera orbit rendered in passes of a fixed time budget, on 1 and 2 MPI ranks.

The galaxy scene's camera turns in steps of 10 degrees azimuth; every step renders once with the
project's mapper sized in time (vtkSparseGridRayCastMapper.SetPassTime): that render is the
displayed frame (wall time of the window's Render(), the share of the image's rays it cast, the
fraction of the exact rays done, PSNR against the full image of the project's mapper at the same
camera). After the last step the camera stops and
budgeted passes go on until the image is complete: the time to the final image, which must equal
the reference bit for bit. 1 rank with all threads and 2 ranks with one thread each (the script
runs itself under mpiexec with the hidden --case option; rank 0 writes its measurements to a JSON
file this process reads). Beside it VTK's vtkFixedPointVolumeRayCastMapper renders the grid
expanded to N^3 (bench_uniform.expand) with AutoAdjustSampleDistances, driven by the render
window's DesiredUpdateRate = 1 / budget, over the same orbit and against the same references,
then its still render once the camera stops.

The references (one full image per camera, PassTime -1) are rendered once and shared by every
budget and rank count. Needs X (run under Testing/with_xvfb.sh).
Writes results/interaction.json and results/interaction.png.
Usage: bench_interaction.py [--full | --tiny] [--out DIR] [--references DIR]
"""

import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_uniform  # noqa: E402
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "interaction: camera orbit at a time budget"  # its results' "benchmark"
RESULTS_FILE = "interaction.json"

SCRIPT = os.path.abspath(__file__)
AZIMUTH_STEP = 10.0  # degrees per orbit step
RANKS = (1, 2)  # every rank count shares the machine's cores: threads per rank = cores // ranks
MPI_ENV = dict(
    os.environ,
    OMPI_ALLOW_RUN_AS_ROOT="1",
    OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
    OMPI_MCA_rmaps_base_oversubscribe="1",
)
# Open MPI binds each of up to 2 ranks to one core: a single rank's threads would then share one core.
MPIEXEC = ["mpiexec", "--bind-to", "none"]
STILL_UPDATE_RATE = 0.0001  # vtkRenderWindowInteractor's default StillUpdateRate: a render once the camera stops

MODES = {
    "full": {"scene": "galaxy", "level": 12, "image": [800, 600], "steps": 36, "budgets": [0.05, 0.1, 0.2], "n": 256},
    # The orbit, budgets and rank counts on a quarter of the pixels: the 36 references
    # (full level-12 images) take most of its time.
    "standard": {
        "scene": "galaxy",
        "level": 12,
        "image": [400, 300],
        "steps": 36,
        "budgets": [0.05, 0.1, 0.2],
        "n": 256,
    },
    # Budgets a tiny image does not fill in one pass, so that previews and the still passes run.
    "tiny": {"scene": "galaxy", "level": 5, "image": [48, 36], "steps": 3, "budgets": [0.002, 0.005, 0.01], "n": 24},
}


# ---------------------------------------------------------------------------------------------
# Child side
def build_scene(case, controller=None):
    """The scene of every measurement: the same source, look, outline, window size and camera."""
    import sparsegrid
    from sparsegrid.rendering import Scene
    from vtkmodules.vtkRenderingCore import vtkCamera

    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName(case["scene"])
    source.SetLevel(case["level"])
    start = time.perf_counter()
    source.Update()
    build_s = time.perf_counter() - start
    scene = Scene(source.GetOutputPort(), source.GetOutput(), tuple(case["image"]), "dvr", controller=controller)
    initial = vtkCamera()
    initial.DeepCopy(scene.renderer.GetActiveCamera())
    return source, scene, initial, build_s


def restore_camera(scene, initial, bounds):
    scene.renderer.GetActiveCamera().DeepCopy(initial)
    scene.renderer.ResetCameraClippingRange(bounds)


def step_camera(scene, bounds):
    """One orbit step; the clipping range follows, as an interactor's would."""
    scene.renderer.GetActiveCamera().Azimuth(AZIMUTH_STEP)
    scene.renderer.ResetCameraClippingRange(bounds)


def reference_path(images, step):
    return os.path.join(images, f"reference_{step}.npy")


def run_references(case):
    """The full image of the project's mapper (PassTime -1) at every camera of the orbit."""
    source, scene, initial, build_s = build_scene(case)
    bounds = source.GetOutput().GetBounds()
    mapper = scene.mapper
    mapper.SetNumberOfThreads(case["threads"])
    mapper.SetPassTime(-1)
    restore_camera(scene, initial, bounds)
    times = []
    for step in range(1, case["steps"] + 1):
        step_camera(scene, bounds)
        start = time.perf_counter()
        scene.window.Render()
        times.append(time.perf_counter() - start)
        if mapper.IsRefining() or mapper.GetFractionDone() != 1.0:
            raise RuntimeError(f"reference {step}: one pass left {mapper.GetFractionDone()} of the rays done")
        np.save(reference_path(case["images"], step), scene.screenshot())
    bu.emit_case({"build_s": build_s, "threads": case["threads"], "render_times_s": times})


def stats(values):
    return {"median": statistics.median(values), "max": max(values), "min": min(values)}


def run_orbit(case):
    """Under mpiexec: every budget's orbit and still phase on this many ranks; rank 0 measures."""
    from mpi4py import MPI  # noqa: F401  (initializes MPI before VTK's controller)
    from vtkmodules.vtkParallelMPI import vtkMPIController

    controller = vtkMPIController()
    controller.Initialize()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    pixels = case["image"][0] * case["image"][1]
    source, scene, initial, build_s = build_scene(case, controller)
    bounds = source.GetOutput().GetBounds()
    mapper, window = scene.mapper, scene.window
    mapper.SetNumberOfThreads(case["threads"])
    references = [None] + [np.load(reference_path(case["images"], s)) for s in range(1, case["steps"] + 1)]
    runs = []
    for budget in case["budgets"]:
        mapper.SetPassTime(budget)
        restore_camera(scene, initial, bounds)
        # One pass at the starting camera first: the first Render() of a scene sets it up, and the
        # user's view is on the screen before the orbit starts.
        controller.Barrier()
        start = time.perf_counter()
        window.Render()
        warmup_s = time.perf_counter() - start
        frames = []
        for step in range(1, case["steps"] + 1):
            step_camera(scene, bounds)
            controller.Barrier()  # rank 0's screenshot of the last frame is not in the next one
            start = time.perf_counter()
            window.Render()
            frame = {
                "step": step,
                "frame_s": time.perf_counter() - start,
                "fraction": mapper.GetFractionDone(),
                # Of the image's rays, this frame cast (the proxy's in interactive passes).
                "rays_share": min(1.0, mapper.GetLastPassRays() * ranks / pixels),
                "pass_budget_s": mapper.GetLastPassBudget(),
                "pass_rays_per_rank": mapper.GetLastPassRays(),
                "refining": bool(mapper.IsRefining()),
            }
            if rank == 0:
                frame["error"] = bu.image_errors(scene.screenshot(), references[step])
            frames.append(frame)
        # The camera stops: budgeted passes until the image is complete (the last step's frame was
        # the first of them).
        controller.Barrier()
        still = []
        while mapper.IsRefining():
            start = time.perf_counter()
            window.Render()
            still.append(time.perf_counter() - start)
            if mapper.GetLastPassRays() == 0:  # identical on every rank: all stop together
                raise RuntimeError(f"budget {budget}: a still pass added no rays ({mapper.GetFractionDone()} done)")
        run = {
            "budget_s": budget,
            "warmup_s": warmup_s,
            "frames": frames,
            "still_passes_s": still,
            "time_to_final_s": frames[-1]["frame_s"] + sum(still),
            "passes_to_final": 1 + len(still),
            "final_fraction": mapper.GetFractionDone(),
        }
        if rank == 0:
            final = scene.screenshot()
            run["final_identical_to_reference"] = bool(np.array_equal(final, references[-1]))
            run["final_error"] = bu.image_errors(final, references[-1])
            run["load_balance"] = mapper.GetLoadBalance()
        runs.append(run)
    if rank == 0:
        import sparsegrid

        result = {"ranks": ranks, "threads": case["threads"], "build_s": build_s, "runs": runs}
        # What the mapper keeps for previews, against the grid's own coefficients.
        result["proxy_bytes"] = mapper.GetInteractiveProxyBytes()
        coefficients = sparsegrid.vtkSparseGridImage.GetNumberOfCoefficients(source.GetOutput())
        result["coefficient_bytes"] = 8 * coefficients
        with open(case["result"] + ".part", "w") as f:
            json.dump(result, f)
        os.replace(case["result"] + ".part", case["result"])
    controller.Barrier()


def run_fixed_point(case):
    """VTK's fixed-point mapper on the expanded grid, interactive at each budget, then still."""
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (the ray cast image display helper)
    from vtkmodules.vtkRenderingCore import vtkVolume
    from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper

    source, scene, initial, build_s = build_scene(case)
    image = source.GetOutput()
    bounds = image.GetBounds()
    volume_data, expand_s, nbytes, dtype = bench_uniform.expand(source, case["n"], bounds)
    step = bench_uniform.default_step(image)
    mapper = vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(volume_data)
    mapper.SetLockSampleDistanceToInputSpacing(0)
    mapper.SetSampleDistance(step)  # the project's mapper's default step
    # Interactive renders use this instead; VTK doubles the step itself when it locks the distance
    # to the input spacing, so the same factor here (its default, 2.0 world units, would be the box).
    mapper.SetInteractiveSampleDistance(2 * step)
    mapper.SetAutoAdjustSampleDistances(1)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(scene.volume.GetProperty())
    renderer, window = scene.renderer, scene.window
    renderer.RemoveVolume(scene.volume)
    renderer.AddVolume(volume)
    still_rate = STILL_UPDATE_RATE
    references = [None] + [np.load(reference_path(case["images"], s)) for s in range(1, case["steps"] + 1)]

    def render():
        start = time.perf_counter()
        window.Render()
        return time.perf_counter() - start

    def multipliers():
        props = renderer.GetViewProps()
        return [props.GetItemAsObject(i).GetRenderTimeMultiplier() for i in range(props.GetNumberOfItems())]

    # Still renders at the starting camera: the first converts the volume and builds its tables.
    restore_camera(scene, initial, bounds)
    window.SetDesiredUpdateRate(still_rate)
    setup_render_s = render()
    still_render_s = render()
    runs = []
    for budget in case["budgets"]:
        restore_camera(scene, initial, bounds)
        window.SetDesiredUpdateRate(1.0 / budget)
        warmup_s = render()  # one interactive frame at the starting camera: its time seeds the adjustment
        frames = []
        for s in range(1, case["steps"] + 1):
            step_camera(scene, bounds)
            frame_s = render()
            # The renderer shares its time among the props by their screen coverage (the frustum
            # coverage culler's multipliers): the outline's box takes its share.
            shares = multipliers()
            frames.append(
                {
                    "step": s,
                    "frame_s": frame_s,
                    "allocated_render_time_s": volume.GetAllocatedRenderTime(),
                    "expected_allocated_s": budget * volume.GetRenderTimeMultiplier() / sum(shares),
                    "image_sample_distance": mapper.GetImageSampleDistance(),
                    "time_to_draw_s": mapper.GetTimeToDraw(),
                    "error": bu.image_errors(scene.screenshot(), references[s]),
                }
            )
        # The camera stops: an interactor asks for a still render (StillUpdateRate).
        window.SetDesiredUpdateRate(still_rate)
        final_s = render()
        runs.append(
            {
                "budget_s": budget,
                "warmup_s": warmup_s,
                "frames": frames,
                "still_after_stop_s": final_s,
                "still_image_sample_distance": mapper.GetImageSampleDistance(),
                "still_allocated_render_time_s": volume.GetAllocatedRenderTime(),
                "still_error": bu.image_errors(scene.screenshot(), references[-1]),
            }
        )
    bu.emit_case(
        {
            "n": case["n"],
            "array_bytes": nbytes,
            "dtype": dtype,
            "expand_s": expand_s,
            "threads": mapper.GetNumberOfThreads(),
            "sample_distance": step,
            "interactive_sample_distance": mapper.GetInteractiveSampleDistance(),
            "image_sample_distance_range": [
                mapper.GetMinimumImageSampleDistance(),
                mapper.GetMaximumImageSampleDistance(),
            ],
            "still_update_rate": still_rate,
            "setup_render_s": setup_render_s,
            "still_render_s": still_render_s,
            "runs": runs,
        }
    )


def run_child(case):
    {"references": run_references, "orbit": run_orbit, "fixed_point": run_fixed_point}[case["kind"]](case)


# ---------------------------------------------------------------------------------------------
# Parent side
def run_orbit_case(base, ranks, threads, workdir):
    result = os.path.join(workdir, f"orbit_{ranks}.json")
    case = dict(base, kind="orbit", threads=threads, result=result)
    command = MPIEXEC + ["-n", str(ranks), sys.executable, SCRIPT, "--case", json.dumps(case)]
    done = subprocess.run(command, capture_output=True, text=True, env=MPI_ENV, timeout=6 * 3600)
    if done.returncode != 0 or not os.path.exists(result):
        raise RuntimeError(
            f"{ranks} ranks failed (exit {done.returncode}):\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
        )
    with open(result) as f:
        return json.load(f)


def summarize_orbit(run):
    """Medians and maxima of one budget's displayed frames."""
    frames = run["frames"]
    times = [f["frame_s"] for f in frames]
    budget = run["budget_s"]
    run["frame_s"] = stats(times)
    run["frames_over_budget"] = sum(t > budget for t in times)
    run["frame_over_budget_max"] = max(times) / budget
    run["fraction"] = stats([f["fraction"] for f in frames])
    run["rays_share"] = stats([f["rays_share"] for f in frames])
    run["psnr_db"] = stats([f["error"]["psnr_db"] for f in frames])
    run["rms"] = stats([f["error"]["rms"] for f in frames])
    run["identical_frames"] = sum(f["error"]["identical"] for f in frames)


def summarize_fixed_point(run):
    frames = run["frames"]
    times = [f["frame_s"] for f in frames]
    run["frame_s"] = stats(times)
    run["frames_over_budget"] = sum(t > run["budget_s"] for t in times)
    run["psnr_db"] = stats([f["error"]["psnr_db"] for f in frames])
    run["rms"] = stats([f["error"]["rms"] for f in frames])
    run["image_sample_distance"] = stats([f["image_sample_distance"] for f in frames])
    run["allocated_render_time_s"] = stats([f["allocated_render_time_s"] for f in frames])
    run["allocated_as_expected"] = all(
        abs(f["allocated_render_time_s"] - f["expected_allocated_s"]) <= 1e-6 * f["expected_allocated_s"]
        for f in frames
    )
    run["allocated_share_of_budget"] = run["allocated_render_time_s"]["median"] / run["budget_s"]


def plot(report, path):
    plt = bu.pyplot()
    budgets = report["config"]["budgets"]
    fig, axes = plt.subplots(3, len(budgets), figsize=(4.6 * len(budgets), 9), squeeze=False)
    fp = report["fixed_point"]
    for column, budget in enumerate(budgets):
        series = [
            (f"sparse grid, {o['ranks']} rank(s) x {o['threads']} thread(s)", run, "o-")
            for o in report["orbits"]
            for run in o["runs"]
            if run["budget_s"] == budget
        ]
        fp_run = next(run for run in fp["runs"] if run["budget_s"] == budget)
        series.append((f"VTK fixed point {fp['n']}^3", fp_run, "s--"))
        top, middle, bottom = axes[0][column], axes[1][column], axes[2][column]
        for label, run, style in series:
            steps = [f["step"] for f in run["frames"]]
            top.plot(steps, [1000 * f["frame_s"] for f in run["frames"]], style, markersize=3, label=label)
            psnr = [np.nan if f["error"]["identical"] else f["error"]["psnr_db"] for f in run["frames"]]
            middle.plot(steps, psnr, style, markersize=3, label=label)
            if "rays_share" in run["frames"][0]:
                rays = [100 * f["rays_share"] for f in run["frames"]]
            else:  # the rays VTK casts: one every ImageSampleDistance pixels in x and y
                rays = [100 / f["image_sample_distance"] ** 2 for f in run["frames"]]
            bottom.plot(steps, rays, style, markersize=3, label=label)
        top.axhline(1000 * budget, color="k", lw=0.8, ls=":", label="budget")
        top.set_title(f"budget {1000 * budget:g} ms", fontsize=9)
        top.set_ylabel("displayed frame (ms)")
        middle.set_ylabel("PSNR against the full image (dB)")
        bottom.set_ylabel("rays cast (% of pixels)")
        bottom.set_yscale("log")
        bottom.set_xlabel("orbit step (10 degrees each)")
        for ax in (top, middle, bottom):
            ax.grid(True, alpha=0.3)
        top.legend(fontsize=6)
    c = report["config"]
    fig.suptitle(f"{c['scene']} level {c['level']}, {c['image'][0]}x{c['image'][1]}: camera orbit", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def add_options(parser):
    parser.add_argument(
        "--references",
        help="keep the reference images in this folder and reuse them when its set was made for the same "
        "settings (they take most of the time and do not depend on the machine's load)",
    )


def kept_references(folder, config):
    """The references a --references folder holds for `config`, or None."""
    path = os.path.join(folder, "references.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        kept = json.load(f)
    steps = range(1, config["steps"] + 1)
    if kept["config"] != config or not all(os.path.exists(reference_path(folder, k)) for k in steps):
        return None
    return kept["references"]


# ---------------------------------------------------------------------------------------------
# The report: its lines of the headline, its section of docs/PERFORMANCE.md, and the check of its results
def headline(data):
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
        f"orbit, {ru.sec(budget)} budget, {orbit['ranks']} ranks): frames take {ru.sec(run['frame_s']['median'])} "
        f"median ({ru.sec(run['frame_s']['max'])} max) casting {100 * run['rays_share']['median']:.2g} % of "
        "the rays (the proxy's), "
        f"PSNR {psnr_text(run['psnr_db'])}; once the camera stops the final image ({final}) follows in "
        f"{ru.sec(run['time_to_final_s'])}. VTK's fixed-point mapper on the {fp['n']}^3 expansion: "
        f"{ru.sec(fp_run['frame_s']['median'])} frames at PSNR {psnr_text(fp_run['psnr_db'])}."
    ]


def psnr_text(stats_or_error):
    """PSNR of an image_errors dict, or the median (min) of bench_interaction's per-frame stats."""

    def one(db):
        return "identical" if db >= 999.0 else f"{db:.1f} dB"

    if "median" in stats_or_error:
        return f"{one(stats_or_error['median'])} ({one(stats_or_error['min'])})"
    return "identical" if stats_or_error.get("identical") else one(stats_or_error["psnr_db"])


def section(r, data):
    """The orbit at each budget and rank count, and VTK's fixed-point mapper on the same orbit."""
    r.heading("Interaction")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/interaction.json`, from `bench_interaction.py`)", "")
        return
    c, refs = data["config"], data["references"]
    w, h = c["image"]
    r.add(
        ru.source_line(data, RESULTS_FILE),
        "",
        f"A {c['steps']}-step camera orbit ({ru.num(c['azimuth_step_deg'])} degrees of azimuth a step) of the "
        f"{c['scene']} scene at level {c['level']}, {w}x{h}; every step renders once and that render is the "
        "displayed frame. The project's mapper sizes each pass in time (`SetPassTime`, the budget). Frame: "
        "the wall time of the window's Render() on rank 0 (casting, gathering the pixels, drawing the frame and "
        "the outline). Rays: the share of the image's rays a frame casts (interactive passes cast the proxy's "
        "first: docs/METHOD.md, Interactive passes). PSNR: the displayed frame (previews, "
        "background and outline included) against the full image of the project's mapper at that camera, "
        f"rendered in one pass ({ru.sec(refs['render_s']['median'])} median on 1 rank x {refs['threads']} "
        "threads); median (min) over the orbit. Once the camera stops, budgeted passes go on until the image "
        "is complete: the time to the final image counts from the last step's Render() (that frame included). "
        f"Each configuration first renders one pass at the starting camera; ranks run under `{c['mpiexec']}` "
        f"and share the machine's {data['machine']['cores']} cores.",
        "",
    )
    orbits_table(r, data["orbits"])
    orbit = data["orbits"][0]
    r.add(
        f"What the mapper keeps for the interactive passes: the proxy, {ru.size(orbit['proxy_bytes'])} on each "
        f"rank ({orbit['proxy_bytes'] / orbit['coefficient_bytes']:.3g}x the grid's "
        f"{ru.size(orbit['coefficient_bytes'])} of coefficients), built once per data set.",
        "",
    )
    fixed_point_section(r, data["fixed_point"])
    r.image("interaction.png", "camera orbit: frame time, PSNR and rays per step")


def orbits_table(r, orbits):
    rows = []
    for orbit in orbits:
        for run in orbit["runs"]:
            fraction = run["rays_share"]
            rows.append(
                [
                    f"{orbit['ranks']} x {orbit['threads']}",
                    ru.sec(run["budget_s"]),
                    ru.sec(run["frame_s"]["median"]),
                    ru.sec(run["frame_s"]["max"]),
                    f"{run['frames_over_budget']} of {len(run['frames'])}",
                    f"{100 * fraction['median']:.3g} % ({100 * fraction['min']:.3g}..{100 * fraction['max']:.3g})",
                    psnr_text(run["psnr_db"]),
                    f"{ru.sec(run['time_to_final_s'])} ({run['passes_to_final']})",
                    "yes" if run["final_identical_to_reference"] else "**no**",
                ]
            )
    r.add(
        *ru.table(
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


def fixed_point_section(r, fp):
    share = statistics.median(run["allocated_share_of_budget"] for run in fp["runs"])
    checked = all(run["allocated_as_expected"] for run in fp["runs"])
    culler = "as the frustum coverage culler's multipliers say" if checked else "**not** as the culler's say"
    r.add(
        f"VTK's `vtkFixedPointVolumeRayCastMapper` ({fp['threads']} threads) on the grid expanded to {fp['n']}^3 "
        f"({fp['dtype']}, {ru.size(fp['array_bytes'])}, {ru.sec(fp['expand_s'])} to expand), "
        "`AutoAdjustSampleDistances` "
        "on, driven by the render window's DesiredUpdateRate = 1 / budget over the same orbit. The renderer "
        f"shares that time among the props by screen coverage: the volume gets {100 * share:.0f} % of it, the "
        f"outline's box the rest ({culler}). Interactive frames step {ru.num(fp['interactive_sample_distance'])} "
        f"along the rays (twice the still step {ru.num(fp['sample_distance'])}, the project's default, as VTK "
        "doubles it when it locks the step to the spacing) and cast one ray per ImageSampleDistance^2 pixels; "
        f"once the camera stops it renders still (DesiredUpdateRate {ru.num(fp['still_update_rate'])}). Its errors "
        "are against the same references of the project's mapper, so they include the "
        f"{fp['n']}^3 discretisation of the grid: its full-quality still render ({ru.sec(fp['still_render_s'])}; "
        f"the first, with its tables, {ru.sec(fp['setup_render_s'])}) is at "
        f"{psnr_text(fp['still_error_vs_reference'])}.",
        "",
    )
    rows = [
        [
            ru.sec(run["budget_s"]),
            ru.sec(run["allocated_render_time_s"]["median"]),
            ru.sec(run["frame_s"]["median"]),
            ru.sec(run["frame_s"]["max"]),
            f"{run['image_sample_distance']['median']:.2f} ({run['image_sample_distance']['min']:.2f}.."
            f"{run['image_sample_distance']['max']:.2f})",
            psnr_text(run["psnr_db"]),
            ru.sec(run["still_after_stop_s"]),
            psnr_text(run["still_error"]),
        ]
        for run in fp["runs"]
    ]
    r.add(
        *ru.table(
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


def check_results(data):
    """What interaction.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    c = data["config"]
    steps, budgets = c["steps"], c["budgets"]
    assert len(budgets) == 3 and [ranks for ranks, _ in c["rank_cases"]] == list(RANKS), "config"
    times = data["references"]["render_times_s"]
    assert len(times) == steps and min(times) > 0, "references.render_times_s"
    assert [[o["ranks"], o["threads"]] for o in data["orbits"]] == c["rank_cases"], "orbits"
    for orbit in data["orbits"]:
        assert [entry["budget_s"] for entry in orbit["runs"]] == budgets, (orbit["ranks"], "runs")
        for entry in orbit["runs"]:
            check_orbit_run(entry, steps, (orbit["ranks"], entry["budget_s"]))
        # Interactive passes built the proxy: at least its nodes, 4 bytes each.
        assert orbit["proxy_bytes"] >= 4 * 2**3 and orbit["coefficient_bytes"] > 0, (orbit["ranks"], "memory")
    check_fixed_point(data["fixed_point"], steps, budgets)
    assert bu.finite(data), "a number is not finite"


def check_orbit_run(entry, steps, where):
    frames = entry["frames"]
    assert [f["step"] for f in frames] == list(range(1, steps + 1)), (where, "frames")
    for f in frames:
        at = (where, f["step"])
        # Every camera step restarts: the frame is one pass of that budget, partial or complete.
        assert 0 <= f["fraction"] <= 1 and f["frame_s"] > 0 and f["pass_rays_per_rank"] >= 1, at
        assert 0 < f["rays_share"] <= 1, at
        assert f["pass_budget_s"] == entry["budget_s"] and f["refining"] == (f["fraction"] < 1), at
        e = f["error"]
        assert e["identical"] == (e["rms"] == 0), (at, "error")
        if f["fraction"] == 1:  # a complete image is the one-pass reference bit for bit
            assert e["identical"], (at, "a complete image unlike the reference")
        if not e["identical"]:
            assert 0 < e["psnr_db"] < 999 and e["max_abs"] > 0, (at, "error")
    times = [f["frame_s"] for f in frames]
    assert entry["frame_s"]["median"] == statistics.median(times), (where, "frame_s.median")
    assert entry["frame_s"]["max"] == max(times), (where, "frame_s.max")
    assert entry["fraction"]["min"] == min(f["fraction"] for f in frames), (where, "fraction.min")
    # Once the camera stops, passes go on to the complete image, identical to the reference.
    assert entry["final_identical_to_reference"] and entry["final_error"]["identical"], (where, "final image")
    assert entry["final_fraction"] == 1, (where, "final_fraction")
    assert entry["passes_to_final"] == 1 + len(entry["still_passes_s"]), (where, "passes_to_final")
    assert math.isclose(entry["time_to_final_s"], frames[-1]["frame_s"] + sum(entry["still_passes_s"])), (
        where,
        "time_to_final_s",
    )
    assert (entry["passes_to_final"] == 1) == (frames[-1]["fraction"] == 1), (where, "passes_to_final")


def check_fixed_point(fp, steps, budgets):
    assert fp["array_bytes"] == fp["n"] ** 3 * 8, "fixed_point.array_bytes"
    assert fp["expand_s"] > 0 and fp["still_render_s"] > 0, "fixed_point.expand_s, still_render_s"
    assert fp["interactive_sample_distance"] == 2 * fp["sample_distance"], "fixed_point.interactive_sample_distance"
    assert [entry["budget_s"] for entry in fp["runs"]] == budgets, "fixed_point.runs"
    lowest, highest = fp["image_sample_distance_range"]
    for entry in fp["runs"]:
        where = ("fixed_point", entry["budget_s"])
        # The volume gets its share of the window's budget; the outline takes the rest.
        assert entry["allocated_as_expected"] and 0 < entry["allocated_share_of_budget"] < 1, (where, "allocated")
        assert [f["step"] for f in entry["frames"]] == list(range(1, steps + 1)), (where, "frames")
        for f in entry["frames"]:
            at = (where, f["step"])
            assert 0 < f["allocated_render_time_s"] < entry["budget_s"] and f["frame_s"] > 0, at
            assert lowest <= f["image_sample_distance"] <= highest and 0 < f["error"]["psnr_db"], at
        # Still once the camera stops: every pixel's ray, as the full-quality still render.
        assert entry["still_image_sample_distance"] == lowest, (where, "still_image_sample_distance")
        assert entry["still_allocated_render_time_s"] > 1, (where, "still_allocated_render_time_s")
        assert entry["still_error"] == fp["still_error_vs_reference"], (where, "still_error")


def main(argv=None):
    args, mode = bu.parse_mode(
        __doc__.splitlines()[0],
        "800x600, level 12, 36 steps, VTK on 256^3",
        argv,
        child_cases=True,
        options=add_options,
    )
    if args.references:
        os.makedirs(args.references, exist_ok=True)
    if args.case:
        run_child(json.loads(args.case))
        return 0
    config = MODES[mode]
    os.makedirs(args.out, exist_ok=True)

    def log(message):
        print(f"bench_interaction: {message}", file=sys.stderr, flush=True)

    cores = len(os.sched_getaffinity(0))
    report = bu.header(BENCHMARK, mode)
    report["config"] = dict(
        config,
        azimuth_step_deg=AZIMUTH_STEP,
        rank_cases=[[ranks, max(1, cores // ranks)] for ranks in RANKS],
        mpiexec=" ".join(MPIEXEC),
    )
    start = time.perf_counter()
    cpu_start = bu.cpu_snapshot()
    with tempfile.TemporaryDirectory() as scratch:
        images = args.references or scratch
        base = dict(config, images=images)
        references = kept_references(images, config) or bu.run_case(
            SCRIPT, dict(base, kind="references", threads=cores), timeout=6 * 3600
        )
        if args.references:
            with open(os.path.join(images, "references.json"), "w") as f:
                json.dump({"config": config, "references": references}, f)
        references["render_s"] = stats(references["render_times_s"])
        report["references"] = references
        log(f"{config['steps']} references in {sum(references['render_times_s']):.1f} s")
        report["orbits"] = []
        for ranks, threads in report["config"]["rank_cases"]:
            orbit = run_orbit_case(base, ranks, threads, images)
            for run in orbit["runs"]:
                summarize_orbit(run)
                log(
                    f"{ranks} rank(s) x {threads} thread(s), budget {run['budget_s']:g} s: frame median "
                    f"{run['frame_s']['median']:.3f} s (max {run['frame_s']['max']:.3f}), fraction median "
                    f"{run['fraction']['median']:.3f}, PSNR median {run['psnr_db']['median']:.1f} dB, final after "
                    f"{run['time_to_final_s']:.2f} s (identical: {run['final_identical_to_reference']})"
                )
            report["orbits"].append(orbit)
        fp = bu.run_case(SCRIPT, dict(base, kind="fixed_point"), timeout=6 * 3600)
        for run in fp["runs"]:
            summarize_fixed_point(run)
            log(
                f"VTK fixed point {fp['n']}^3, budget {run['budget_s']:g} s: frame median "
                f"{run['frame_s']['median']:.3f} s (allocated {run['allocated_render_time_s']['median']:.3f} s), "
                f"PSNR median {run['psnr_db']['median']:.1f} dB; still {run['still_after_stop_s']:.3f} s"
            )
        fp["still_error_vs_reference"] = fp["runs"][-1]["still_error"]
        report["fixed_point"] = fp
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "interaction.png"))
    log(f"done in {report['seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
