#!/usr/bin/env python3
"""Walker regression: the level-12 galaxy by incremental against direct evaluation as a user runs
it, with the default look and with the old one, and the walker's own speed before and after.

1. User command (issue #30). `sgrender.py --scene galaxy --level 12 --size 96 96 --mode dvr --step
   0.5 --evaluation incremental` against `--evaluation direct`, on 1 rank x all cores: sgrender.py
   itself in a child process, as a user runs it, with --stats; its ray seconds are the stats'
   "ranks"[0]["seconds"]. Once with the default look (sparsegrid.look: transparent up to the
   median of the nodal values), once with the old look of d4df335's rendering.py (opacity 0 below
   15 % of the range: (lo, 0), (lo + 0.15 (hi - lo), 0), (lo + 0.6 (hi - lo), 0.35), (hi, 0.9);
   the default look's colours), which a child process puts in place of
   sparsegrid.look.opacity_points before it runs sgrender.py unchanged. Runs alternate, medians of
   `repeat`. The goal: incremental at least 6 times faster than direct with the default look.
2. Walker. BenchWalker.cxx compiled with the same flags against the cores of d4df335 (BASE, by
   git archive) and of this tree, the two builds run alternately: the galaxy at level 12 and at
   level 14 (a smaller image, as bench_speed.py's per_ray), emission-absorption at 0.5 finest
   cells, direct and incremental, one thread, with bench_speed.py's TABLE over (0, 1) (unit distance
   0.05; the report's per-ray tables) and with the default look's table of that level's grid (256
   entries over the value range as the mapper samples it, unit distance box / 40), both computed
   here and passed to both builds on the command line. Medians of `repeat` runs: per-ray
   microseconds before and after, after / before, and whether the two builds' pixels agree bit for
   bit (a 64-bit hash of the RGBA floats).
Needs X for part 1 (run under Testing/with_xvfb.sh). Writes results/walker.json and walker.png.
Usage: bench_walker.py [--full | --tiny] [--out DIR] [--after COMMIT]
"""

import json
import os
import runpy
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "Python"))
import bench_util as bu  # noqa: E402
import report_util as ru  # noqa: E402

BENCHMARK = "walker regression"  # its results' "benchmark"
RESULTS_FILE = "walker.json"

SCRIPT = os.path.abspath(__file__)
SGRENDER = os.path.join(ROOT, "Python", "scripts", "sgrender.py")
BASE = "d4df335"  # the last commit where the command was more than 6x faster incremental
GOAL_RATIO = 6.0  # issue #30: direct / incremental ray seconds of the user command, default look
NO_SLOWER_TOLERANCE = 0.05  # after / before up to 1.05 counts as no slower (run-to-run noise)
EVALUATIONS = ("direct", "incremental")
LOOKS = ("default", "old")
TABLE_SIZE = 256  # as vtkSparseGridRayCastMapper samples a volume property
MODES = {
    "full": {
        "user": {"level": 12, "size": [96, 96], "step_cells": 0.5, "repeat": 5},
        "walker": {"frames": [[12, [64, 48]], [14, [32, 24]]], "step_cells": 0.5, "repeat": 5},
    },
    "standard": {
        "user": {"level": 12, "size": [96, 96], "step_cells": 0.5, "repeat": 3},
        "walker": {"frames": [[12, [24, 18]], [14, [12, 9]]], "step_cells": 0.5, "repeat": 3},
    },
    "tiny": {
        "user": {"level": 6, "size": [16, 16], "step_cells": 0.5, "repeat": 1},
        "walker": {"frames": [[6, [8, 6]], [7, [4, 3]]], "step_cells": 0.5, "repeat": 1},
    },
}


def old_opacity_points(lo, hi, start):
    """d4df335's opacity: zero up to 15 % of the range, 0.35 at 60 %, 0.9 at the maximum."""
    return [(lo, 0.0), (lo + 0.15 * (hi - lo), 0.0), (lo + 0.6 * (hi - lo), 0.35), (hi, 0.9)]


def run_child(case):
    """sgrender.py with the old look's opacity in place of the default one's, otherwise unchanged."""
    import sparsegrid.look

    assert case["look"] == "old"
    sparsegrid.look.opacity_points = old_opacity_points
    sys.argv = [SGRENDER, *case["argv"]]
    try:
        runpy.run_path(SGRENDER, run_name="__main__")
    except SystemExit as end:
        if end.code not in (0, None):
            raise


def sgrender(look, evaluation, config, folder):
    """Ray seconds and stats of one run of the user command."""
    stats = os.path.join(folder, f"{look}_{evaluation}.json")
    argv = [
        "--scene",
        "galaxy",
        "--level",
        str(config["level"]),
        "--size",
        *map(str, config["size"]),
        "--mode",
        "dvr",
        "--step",
        str(config["step_cells"]),
        "--evaluation",
        evaluation,
        "--out",
        os.path.join(folder, f"{look}_{evaluation}"),
        "--stats",
        stats,
    ]
    if look == "default":
        command = [sys.executable, SGRENDER, *argv]
    else:
        command = [sys.executable, SCRIPT, "--case", json.dumps({"look": look, "argv": argv})]
    result = subprocess.run(command, capture_output=True, text=True, timeout=1800)
    if result.returncode != 0:
        raise RuntimeError(f"sgrender ({look} look, {evaluation}) failed:\n{result.stdout}\n{result.stderr}")
    with open(stats) as f:
        data = json.load(f)
    os.remove(stats)
    return data


def user_entry(config, folder):
    import sparsegrid
    from sparsegrid import look

    lo, hi, start = look.grid_levels(sparsegrid.scene("galaxy", config["level"]))
    runs = {k: {e: [] for e in EVALUATIONS} for k in LOOKS}
    for _ in range(config["repeat"]):  # alternating, so every case sees the same machine
        for name in LOOKS:
            for evaluation in EVALUATIONS:
                runs[name][evaluation].append(sgrender(name, evaluation, config, folder))
    entry = {
        "command": (
            f"sgrender.py --scene galaxy --level {config['level']} --size {config['size'][0]} "
            f"{config['size'][1]} --mode dvr --step {config['step_cells']:g} --evaluation incremental|direct"
        ),
        "ranks": 1,
        "threads": os.cpu_count() or 1,  # sgrender.py's default: all cores over the ranks
        "repeat": config["repeat"],
        "value_levels": {"lo": lo, "hi": hi, "start": start},
        "opacity_points": {"default": look.opacity_points(lo, hi, start), "old": old_opacity_points(lo, hi, start)},
        "looks": {},
    }
    for name in LOOKS:
        result = {}
        for evaluation in EVALUATIONS:
            seconds = [run["ranks"][0]["seconds"] for run in runs[name][evaluation]]
            result[evaluation] = {
                "ray_seconds": float(np.median(seconds)),
                "ray_seconds_runs": seconds,
                "rays": runs[name][evaluation][0]["ranks"][0]["rays"],
                "samples": runs[name][evaluation][0]["ranks"][0]["samples"],
            }
        result["direct_over_incremental"] = result["direct"]["ray_seconds"] / result["incremental"]["ray_seconds"]
        entry["looks"][name] = result
    ratio = entry["looks"]["default"]["direct_over_incremental"]
    entry["goal"] = {"direct_over_incremental_at_least": GOAL_RATIO, "ratio": ratio, "met": ratio >= GOAL_RATIO}
    print(
        "bench_walker: user command direct / incremental: "
        + ", ".join(f"{k} look {v['direct_over_incremental']:.2f}x" for k, v in entry["looks"].items())
        + f" (goal >= {GOAL_RATIO:g}x: {'met' if entry['goal']['met'] else 'not met'})",
        file=sys.stderr,
        flush=True,
    )
    return entry


def speed_table():
    from bench_speed import TABLE

    return {"min": 0.0, "max": 1.0, "unit_distance": 0.05, "table": np.asarray(TABLE, dtype=float).tolist()}


def look_table(level):
    """The default look of the level's galaxy as the mapper samples it: TABLE_SIZE entries over
    [lo, hi], colours and opacity of sparsegrid.look, unit distance box / 40."""
    import sparsegrid
    from sparsegrid import look

    lo, hi, start = look.grid_levels(sparsegrid.scene("galaxy", level))
    colors = look.color_points(start, hi, "cool-to-warm")
    opacity = np.array(look.opacity_points(lo, hi, start))
    values = lo + (hi - lo) * np.arange(TABLE_SIZE) / (TABLE_SIZE - 1)
    alpha = np.interp(values, opacity[:, 0], opacity[:, 1])
    table = [[*look.color_at(v, colors), a] for v, a in zip(values, alpha)]
    return {"min": lo, "max": hi, "unit_distance": 2.0 / 40.0, "table": table, "start": start}


def walker_arguments(level, image, step_cells, tables):
    from sgtesting.rendering import camera_matrix

    args = [str(level), repr(float(step_cells)), str(image[0]), str(image[1])]
    args += [repr(float(x)) for x in camera_matrix(*image).ravel()]
    for name, t in tables.items():
        args += [name, repr(float(t["min"])), repr(float(t["max"])), repr(float(t["unit_distance"]))]
        args += [str(len(t["table"]))] + [repr(float(x)) for row in t["table"] for x in row]
    return args


def uncommitted_cores():
    """This tree's uncommitted changes to the cores (what "after" measures beyond its commit)."""
    result = subprocess.run(
        ["git", "-C", ROOT, "status", "--porcelain", "--", "Filters/Core", "Rendering/Core"],
        capture_output=True,
        text=True,
    )
    paths = [line[3:].split(" -> ")[-1] for line in result.stdout.splitlines()]
    return [p for p in paths if os.path.dirname(p) in ("Filters/Core", "Rendering/Core")]  # the compiled ones


def build_summary(results, tf):
    """One build's medians for one transfer function over its runs."""
    rays = results[0]["rays"]
    e = {}
    for evaluation in EVALUATIONS:
        cases = [r["transfers"][tf][evaluation] for r in results]
        e[f"{evaluation}_us_per_ray"] = 1e6 * float(np.median([c["seconds"] for c in cases])) / rays
        e[f"{evaluation}_us_per_ray_runs"] = [1e6 * c["seconds"] / rays for c in cases]
        e[f"{evaluation}_samples"] = cases[0]["samples"]
        e[f"{evaluation}_pixel_sum"] = cases[0]["pixel_sum"]
        e[f"{evaluation}_pixel_hash"] = cases[0]["pixel_hash"]
        e[f"{evaluation}_repeatable"] = len({c["pixel_hash"] for c in cases}) == 1  # the same pixels every run
    e["prepare_seconds"] = float(np.median([r["transfers"][tf]["incremental"]["prepare_seconds"] for r in results]))
    e["direct_over_incremental"] = e["direct_us_per_ray"] / e["incremental_us_per_ray"]
    return e


def walker_entry(config, folder, after=None):
    """`after`: a commit whose cores are "after" (default: this working tree's)."""
    sources = {
        "before": bu.cores_of(BASE, os.path.join(folder, "before")),
        "after": ROOT if after is None else bu.cores_of(after, os.path.join(folder, "after")),
    }
    binaries = {}
    for name, src in sources.items():
        out = os.path.join(folder, "build_" + name)
        os.makedirs(out)
        binaries[name] = bu.compile_against_cores(src, os.path.join(HERE, "BenchWalker.cxx"), out)
    step_cells = config["step_cells"]
    frames = []
    for level, image in config["frames"]:
        tables = {"speed": speed_table(), "look": look_table(level)}
        args = walker_arguments(level, image, step_cells, tables)
        runs = {"before": [], "after": []}
        for _ in range(config["repeat"]):  # alternating, so both see the same machine
            for name in runs:
                out = subprocess.run([binaries[name], *args], check=True, capture_output=True, text=True).stdout
                runs[name].append(json.loads(out))
        frame = {
            "level": level,
            "image": image,
            "step_cells": step_cells,
            "rays": runs["after"][0]["rays"],
            "coefficients": runs["after"][0]["coefficients"],
            "look_start": tables["look"]["start"],
            "transfers": {},
        }
        for tf in tables:
            entry = {name: build_summary(results, tf) for name, results in runs.items()}
            before, after_ = entry["before"], entry["after"]
            entry["after_over_before"] = {
                k: after_[k] / before[k] for k in ("direct_us_per_ray", "incremental_us_per_ray", "prepare_seconds")
            }
            entry["same_pixels"] = {e: after_[f"{e}_pixel_hash"] == before[f"{e}_pixel_hash"] for e in EVALUATIONS}
            entry["same_samples"] = {e: after_[f"{e}_samples"] == before[f"{e}_samples"] for e in EVALUATIONS}
            entry["no_slower"] = all(
                entry["after_over_before"][f"{e}_us_per_ray"] <= 1 + NO_SLOWER_TOLERANCE for e in EVALUATIONS
            )
            frame["transfers"][tf] = entry
            print(
                f"bench_walker: level {level} {image[0]}x{image[1]}, {tf} table: after / before direct "
                f"{entry['after_over_before']['direct_us_per_ray']:.3f}, incremental "
                f"{entry['after_over_before']['incremental_us_per_ray']:.3f}; same pixels {entry['same_pixels']}",
                file=sys.stderr,
                flush=True,
            )
        frames.append(frame)
    return {
        "base": BASE,
        "after": bu.commit() if after is None else after,  # plus after_uncommitted_core_files
        "after_uncommitted_core_files": uncommitted_cores() if after is None else [],
        "repeat": config["repeat"],
        "threads": 1,
        "no_slower_tolerance": NO_SLOWER_TOLERANCE,
        "frames": frames,
        # The goal: the report's per-ray tables (bench_speed.py's table) no slower at either level.
        "no_slower": all(f["transfers"]["speed"]["no_slower"] for f in frames),
        "same_pixels": all(all(t["same_pixels"].values()) for f in frames for t in f["transfers"].values()),
    }


def plot(report, path):
    plt = bu.pyplot()
    fig, (user_ax, walker_ax) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [1, 2]})
    user = report["user"]
    ratios = [user["looks"][k]["direct_over_incremental"] for k in LOOKS]
    user_ax.bar(["default look", "old look\n(d4df335)"], ratios, color=["tab:red", "tab:blue"])
    user_ax.axhline(GOAL_RATIO, color="k", ls="--", lw=0.8, label=f"goal {GOAL_RATIO:g}x")
    user_ax.set_ylabel("direct / incremental ray seconds")
    user_ax.set_title(
        f"sgrender.py, galaxy level {report['config']['user']['level']}, 1 x {user['threads']}", fontsize=10
    )
    user_ax.legend(fontsize=8)
    labels, values, colors = [], [], []
    for frame in report["walker"]["frames"]:
        for tf, entry in frame["transfers"].items():
            for evaluation, color in (("direct", "tab:gray"), ("incremental", "tab:green")):
                labels.append(f"n={frame['level']}\n{tf}\n{evaluation}")
                values.append(entry["after_over_before"][f"{evaluation}_us_per_ray"])
                colors.append(color)
    walker_ax.bar(range(len(values)), values, color=colors)
    walker_ax.set_xticks(range(len(values)), labels, fontsize=7)
    walker_ax.axhline(1.0, color="k", lw=0.8)
    walker_ax.set_ylabel("per-ray time after / before")
    w = report["walker"]
    walker_ax.set_title(f"cores of {w['after']} against {w['base']} (1 thread)", fontsize=10)
    m = report["machine"]
    fig.suptitle(f"Walker regression ({report['mode']} mode) on {m['cpu']}, {m['usable_cores']} cores", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# The report: its section of docs/PERFORMANCE.md, and the check of its results
def section(r, data):
    """The user's command by look, then the walker itself before and after."""
    r.heading("Walker before and after")
    if data is None:
        r.add(ru.NOT_MEASURED + " (`results/walker.json`, from `bench_walker.py`)", "")
        return
    u, w = data["user"], data["walker"]
    r.add(ru.source_line(data, RESULTS_FILE), "")
    looks_table(r, u)
    walker_table(r, u, w)
    r.image("walker.png", "walker regression: direct / incremental by look, and after / before")


def looks_table(r, u):
    rows = []
    for name, label in (
        ("default", "default (transparent up to the median)"),
        ("old", "old (up to 15 % of the range)"),
    ):
        e = u["looks"][name]
        rows.append(
            [
                label,
                ru.sec(e["direct"]["ray_seconds"]),
                ru.sec(e["incremental"]["ray_seconds"]),
                e["incremental"]["samples"],
                f"{e['direct_over_incremental']:.1f}x",
            ]
        )
    r.add(
        f"`{u['command']}` on {u['ranks']} rank x {u['threads']} threads, ray seconds, median of {u['repeat']}:",
        "",
        *ru.table(["look", "direct", "incremental", "incremental pieces", "direct / incremental"], rows),
    )


def walker_table(r, u, w):
    """The walker's rays before -> after, and what the goals say."""
    rows = walker_rows(w)
    goal = u["goal"]
    dirty = w.get("after_uncommitted_core_files")
    after = w["after"] + (f" (uncommitted changes to {', '.join(dirty)})" if dirty else "")
    r.add(
        f"The walker itself (`BenchWalker.cxx` compiled against the cores of {w['base']} and of {after}, run "
        f"alternately, 1 thread, step {w['frames'][0]['step_cells']:g} cells, median of {w['repeat']}): us per ray "
        "before -> after (after / before).",
        "",
        *ru.table(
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


def walker_rows(w):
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
    return rows


def check_results(data):
    """What walker.json holds in every mode: a KeyError or an AssertionError names what is wrong."""
    bu.check_header(data, BENCHMARK)
    assert bu.finite(data), "a number is not finite"
    config = data["config"]
    check_user(data["user"], config["user"])
    walker = data["walker"]
    assert walker["base"] == BASE and walker["threads"] == 1, "walker.base, threads"
    assert walker["repeat"] == config["walker"]["repeat"], "walker.repeat"
    assert [[f["level"], f["image"]] for f in walker["frames"]] == config["walker"]["frames"], "walker.frames"
    for frame in walker["frames"]:
        check_frame(frame, walker)
    assert walker["no_slower"] == all(f["transfers"]["speed"]["no_slower"] for f in walker["frames"]), "no_slower"
    assert walker["same_pixels"], "walker.same_pixels"


def check_user(user, config):
    assert user["ranks"] == 1 and user["repeat"] == config["repeat"], "user.ranks, repeat"
    size = config["size"]
    for name in LOOKS:
        look = user["looks"][name]
        for evaluation in EVALUATIONS:
            e, where = look[evaluation], ("user.looks", name, evaluation)
            assert e["rays"] == size[0] * size[1] and e["samples"] > 0, (where, "rays, samples")
            assert len(e["ray_seconds_runs"]) == user["repeat"] and e["ray_seconds"] > 0, (where, "ray_seconds")
            assert e["ray_seconds"] == statistics.median(e["ray_seconds_runs"]), (where, "ray_seconds")
        ratio = look["direct"]["ray_seconds"] / look["incremental"]["ray_seconds"]
        assert look["direct_over_incremental"] == ratio, ("user.looks", name, "direct_over_incremental")
    levels = user["value_levels"]
    assert levels["lo"] <= levels["start"] < levels["hi"], "user.value_levels"
    old = user["opacity_points"]["old"]
    assert [p[1] for p in old] == [0.0, 0.0, 0.35, 0.9], "user.opacity_points.old"
    assert old[0][0] == levels["lo"] and old[-1][0] == levels["hi"], "user.opacity_points.old"
    goal = user["goal"]
    assert goal["ratio"] == user["looks"]["default"]["direct_over_incremental"], "user.goal.ratio"
    assert goal["met"] == (goal["ratio"] >= goal["direct_over_incremental_at_least"] == 6.0), "user.goal.met"


def check_frame(frame, walker):
    level = frame["level"]
    assert frame["rays"] == frame["image"][0] * frame["image"][1] and frame["coefficients"] > 0, (level, "rays")
    assert sorted(frame["transfers"]) == ["look", "speed"], (level, "transfers")
    for tf, entry in frame["transfers"].items():
        for build in ("before", "after"):
            b, where = entry[build], (level, tf, build)
            for evaluation in EVALUATIONS:
                runs = b[f"{evaluation}_us_per_ray_runs"]
                assert len(runs) == walker["repeat"] and min(runs) > 0, (where, evaluation, "runs")
                assert b[f"{evaluation}_us_per_ray"] == statistics.median(runs), (where, evaluation, "median")
                assert b[f"{evaluation}_samples"] > 0 and b[f"{evaluation}_repeatable"], (where, evaluation)
                assert len(b[f"{evaluation}_pixel_hash"]) == 16, (where, evaluation, "pixel_hash")
            ratio = b["direct_us_per_ray"] / b["incremental_us_per_ray"]
            assert b["direct_over_incremental"] == ratio, (where, "direct_over_incremental")
            assert b["prepare_seconds"] > 0, (where, "prepare_seconds")
        for key, ratio in entry["after_over_before"].items():
            assert ratio == entry["after"][key] / entry["before"][key], (level, tf, key)
        # The same commit-independent settings: both builds render the same pixels bit for bit.
        for evaluation in EVALUATIONS:
            same = entry["after"][f"{evaluation}_pixel_hash"] == entry["before"][f"{evaluation}_pixel_hash"]
            assert entry["same_pixels"][evaluation] == same, (level, tf, evaluation, "same_pixels")
            assert same, (level, evaluation)
            sums = entry["after"][f"{evaluation}_pixel_sum"], entry["before"][f"{evaluation}_pixel_sum"]
            assert sums[0] == sums[1], (level, tf, evaluation, "pixel_sum")
        assert entry["no_slower"] == all(
            entry["after_over_before"][f"{e}_us_per_ray"] <= 1 + walker["no_slower_tolerance"] for e in EVALUATIONS
        ), (level, tf, "no_slower")


def main(argv=None):
    args, mode = bu.parse_mode(
        __doc__.splitlines()[0],
        "larger walker images, 5 runs each",
        argv,
        child_cases=True,
        options=lambda parser: parser.add_argument(
            "--after", help="a commit whose cores the walker part measures as after (default: this working tree)"
        ),
    )
    if args.case:
        run_child(json.loads(args.case))
        return 0
    config = MODES[mode]
    os.makedirs(args.out, exist_ok=True)
    report = bu.header(BENCHMARK, mode)
    report["config"] = config
    start, cpu_start = time.perf_counter(), bu.cpu_snapshot()
    with tempfile.TemporaryDirectory(prefix="bench_walker_") as folder:
        report["user"] = user_entry(config["user"], folder)
        report["walker"] = walker_entry(config["walker"], folder, args.after)
    report["other_processes_cpu_share"] = bu.other_cpu_share(cpu_start)
    report["seconds"] = time.perf_counter() - start
    bu.write_results(report, args.out, RESULTS_FILE)
    plot(report, os.path.join(args.out, "walker.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
