#!/usr/bin/env python3
"""Interaction: a camera orbit rendered in passes of a fixed time budget, on 1 and 2 MPI ranks.

The galaxy scene's camera turns in steps of 10 degrees azimuth; every step renders once with the
project's mapper sized in time (vtkSparseGridRayCastMapper.SetPassTime): that render is the
displayed frame (wall time of the window's Render(), fraction of the rays done, PSNR against the
full image of the project's mapper at the same camera). After the last step the camera stops and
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
            before = mapper.GetFractionDone()
            start = time.perf_counter()
            window.Render()
            still.append(time.perf_counter() - start)
            if not mapper.GetFractionDone() > before:  # identical on every rank: all stop together
                raise RuntimeError(f"budget {budget}: a still pass added no rays ({before} of them done)")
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
        result = {"ranks": ranks, "threads": case["threads"], "build_s": build_s, "runs": runs}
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
            if "fraction" in run["frames"][0]:
                rays = [100 * f["fraction"] for f in run["frames"]]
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
    report = bu.header("interaction: camera orbit at a time budget", mode)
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
    bu.write_results(report, args.out, "interaction.json")
    plot(report, os.path.join(args.out, "interaction.png"))
    log(f"done in {report['seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
