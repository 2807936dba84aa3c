"""The benchmark scripts keep working: runs at their tiny sizes (--tiny) write complete, finite results.
(Speeds are not asserted: they are measured by ./sgvis bench.)"""

# ctest labels: benchmarks
import json
import math
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PERFORMANCE = os.path.join(HERE, "..", "Performance")


def finite_numbers(value):
    if isinstance(value, dict):
        return all(finite_numbers(v) for v in value.values())
    if isinstance(value, list):
        return all(finite_numbers(v) for v in value)
    if isinstance(value, float):
        return math.isfinite(value)
    return True


def run(script, out, *args):
    result = subprocess.run(
        [sys.executable, os.path.join(PERFORMANCE, script), "--out", str(out), *args],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def check_header(report, benchmark):
    """Every results file says what ran where: the CPU, its vector extensions and the build."""
    assert report["benchmark"] == benchmark and report["mode"] == "tiny" and report["commit"]
    m = report["machine"]
    assert m["cpu"] and "model name" not in m["cpu"] and m["cores"] >= m["usable_cores"] >= 1
    for field in ("family", "model", "stepping"):
        assert isinstance(m[field], int) and m[field] >= 0, field
    assert m["vendor"] and isinstance(m["vector_flags"], list)
    assert set(m["vector_flags"]) <= set(open("/proc/cpuinfo").read().split())
    b = report["build"]
    assert b["compiler"]["id"] and b["compiler"]["version"][0].isdigit() and b["build_type"]
    assert b["arch"] in ("auto", "x86-64-v3", "native", "none")
    assert set(b["arch_flags"]) <= set(b["kernel_flags"]) and isinstance(b["sanitize"], bool)
    assert len(b["arch_flags"]) <= 1 and all(f.startswith("-march=") for f in b["arch_flags"])


def test_core_benchmark_writes_its_results(tmp_path):
    run("bench_core.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "core.json").read_text())
    check_header(report, "core evaluation")
    assert [r["level"] for r in report["results"]] == [4, 6]
    threads = [str(t) for t in report["threads"]]
    assert threads[:2] == ["1", "2"]
    for entry in report["results"]:
        assert all(entry["points_per_s"][t] > 0 for t in threads)
        # Tasmanian thread for thread (one child process per count), SG++ on one thread.
        assert sorted(entry["tasmanian"]["points_per_s"]) == sorted(threads)
        assert all(entry["tasmanian"]["points_per_s"][t] > 0 for t in threads)
        assert sorted(entry["speedup_vs_tasmanian"]) == sorted(threads)
        assert list(entry["sgpp"]["points_per_s"]) == ["1"] and entry["sgpp"]["points_per_s"]["1"] > 0
        assert entry["sgpp"]["max_error"] < 1 and entry["tasmanian"]["max_error"] < 1
        times = entry["hierarchize_times_s"]  # the reported time is the median of the timed runs
        assert len(times) == report["repeat"] and min(times) > 0 and entry["hierarchize_s"] == statistics.median(times)
    sets = report["instruction_sets"]
    assert [e["level"] for e in sets["results"]] == [6]
    for entry in sets["results"]:
        built = [v for v in ("x86-64-v3", "native") if v not in sets["not_built"]]
        assert sorted(entry["variants"]) == sorted(built)
        assert entry["grid_points"] == report["results"][1]["grid_points"]  # both at level 6
        for name, variant in entry["variants"].items():
            assert variant["points_per_s"] > 0, name
            assert variant["points_per_s_range"][0] <= variant["points_per_s"] <= variant["points_per_s_range"][1]
        if len(built) == 2:
            assert entry["native_over_x86_64_v3"] > 0 and entry["native_over_x86_64_v3_best"] > 0
            assert len(entry["native_over_x86_64_v3_per_round"]) == sets["rounds"] and entry["checksums_agree"]
        if {"avx2", "fma", "bmi2"} <= set(report["machine"]["vector_flags"]):  # GCC 12 builds it here
            assert "x86-64-v3" in built and {"avx2", "fma"} <= set(entry["variants"]["x86-64-v3"]["extensions"])
    assert finite_numbers(report)
    assert (tmp_path / "core_throughput.png").stat().st_size > 1000


def test_interop_benchmark_writes_its_results(tmp_path):
    run("bench_interop.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "interop.json").read_text())
    check_header(report, "SG++ and Tasmanian grids")
    assert finite_numbers(report)
    threads = [str(t) for t in report["threads"]]
    ladders, cases = report["reading"]["ladders"], report["reading"]["cases"]
    assert [(c["library"], c["format"]) for c in cases] == [
        ("sgpp", "ascii"),
        ("tasmanian", "ascii"),
        ("tasmanian", "binary"),
    ]
    for library, ladder in ladders.items():
        levels = [e["level"] for e in ladder]
        assert levels == list(range(4, levels[-1] + 1))
        assert all(a["points"] < b["points"] for a, b in zip(ladder, ladder[1:]))
    for c in cases:
        top = ladders[c["library"]][-1]
        assert c["level"] == top["level"] and c["points_in_file"] == top["points"] > 0
        # The library and we read back as many points as it wrote (SG++'s regular grids are ours).
        assert c["library_read"]["points"] == c["points_in_file"] == c["points_read"]
        assert c["library_read"].get("surpluses", c["points_in_file"]) == c["points_in_file"]
        assert c["read_as_regular"] == (c["library"] == "sgpp")
        assert c["file_bytes"] > 0 and c["library_write_s"] > 0 and c["read_s"] > 0
        assert c["library_read"]["seconds"] > 0 and len(c["read_times_s"]) == report["config"]["repeat"]
    grids = report["evaluation"]["grids"]
    assert [g["library"] for g in grids] == ["sgpp", "tasmanian"]
    for g in grids:
        assert 0 < g["points_in_file"] == g["points_read"] <= g["embedding_points"]
        assert g["points"] == report["evaluation"]["points"]
        assert sorted(g["points_per_s"]) == sorted(threads) and all(v > 0 for v in g["points_per_s"].values())
        assert sorted(g["embedding_points_per_s"]) == sorted(threads)
        expected = ["1"] if g["library"] == "sgpp" else threads  # SG++ single-threaded, Tasmanian thread for thread
        assert sorted(g["library_points_per_s"]) == sorted(expected) == sorted(g["speedup"])
        assert all(v > 0 for v in g["library_points_per_s"].values())
        assert g["max_relative_difference"] <= 1e-12
    for f, g in zip(report["rendering"], grids):
        assert f["library"] == g["library"] and 0 < f["rays"] <= f["samples"]
        assert sorted(f["frame_s"]) == sorted(threads) and all(v > 0 for v in f["frame_s"].values())
        assert sorted(f["library_samples_s"]) == sorted(g["library_points_per_s"])
    assert (tmp_path / "interop.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 7. SG++ and Tasmanian grids" in text and "| tasmanian binary |" in text


def test_multihost_benchmark_writes_its_results(tmp_path):
    run("bench_multihost.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "multihost.json").read_text())
    check_header(report, "rendering across hosts")
    assert finite_numbers(report)
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 8. Across hosts" in text
    if "skipped" in report:  # no test hosts (not root): the report says why
        assert f"Skipped, no test hosts (network namespaces) here: {report['skipped']}" in text
        return
    assert [(t["program"], t["hosts"]) for t in report["timing"]] == [("sgrender", 1), ("sgrender", 2)]
    for t in report["timing"]:
        phases = t["per_pass_s"]  # intervals on rank 0's clock: together its total
        assert t["passes"] >= 1
        assert math.isclose(sum(phases.values()), t["total_s"] / t["passes"], rel_tol=1e-9), phases
    for e in report["bytes"]:
        # The counters include start-up and headers: at least the gather's payload crossed each way.
        assert e["slots"]["h2"] >= 1 and e["measured"]["inter_host"] >= e["expected_payload"]["inter_host"] > 0
        assert e["measured"]["intra_host"] >= e["expected_payload"]["intra_host"] >= 0
        assert e["expected_per_pixel"]["inter_host"] == 8 * e["slots"]["h2"] / e["ranks"]
    for scheme in report["model"]["seconds"].values():
        for seconds in scheme.values():
            modelled = [seconds[str(p)] for p in report["model"]["ranks"]]
            assert all(0 < a < b for a, b in zip(modelled, modelled[1:])), modelled
    assert "| sgrender | 1 on h1 + 1 on h2 |" in text
    assert (tmp_path / "multihost.png").stat().st_size > 1000


def test_build_info_describes_this_build():
    import sparsegrid

    info = sparsegrid.build_info()
    assert info["build_type"] and info["compiler"]["id"] and set(info["arch_flags"]) <= set(info["kernel_flags"])
    expected = {
        "auto": (["-march=x86-64-v3"], []),
        "x86-64-v3": (["-march=x86-64-v3"],),
        "native": (["-march=native"],),
        "none": ([],),
    }
    assert info["arch_flags"] in expected[info["arch"]]


def test_pixel_order_benchmark_writes_its_results(tmp_path):
    run("bench_pixel_order.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "pixel_order.json").read_text())
    check_header(report, "pixel order")
    assert set(report["load_balance"]) == {"galaxy", "orbital", "ct-head"}
    for scene in report["load_balance"].values():
        for rows in scene["schemes"].values():
            assert all(1.0 <= r["max_over_mean"] and 0 < r["fastest_over_slowest"] <= 1.0 for r in rows)
    for scene in report["preview"].values():
        assert len(scene["series"]) == 9 and all(len(rows) == 6 for rows in scene["series"].values())
        assert set(scene["goal"]) == {"interpolated", "nearest fill"}
        # Interpolated, our order beats its own old block fill at every fraction.
        ours, block = scene["series"]["sparsegrid order, interpolated"], scene["series"]["sparsegrid order, block fill"]
        assert all(a["psnr"] > b["psnr"] for a, b in zip(ours, block))
    assert report["spread"] and set(report["distribution_seconds"]["seconds"]) >= {"tiles", "golden"}
    assert report["distribution_seconds"]["render_first_preview_s"] > 0
    assert finite_numbers({k: v for k, v in report.items() if k != "spread"})
    for name in (
        "pixel_first_rays.png",
        "pixel_distributions.png",
        "pixel_balance_galaxy.png",
        "pixel_preview_ct-head.png",
    ):
        assert (tmp_path / name).stat().st_size > 1000


# The rendering benchmarks and the report (they need X: ctest runs under Xvfb).
def test_uniform_benchmark_writes_its_results(tmp_path):
    run("bench_uniform.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "uniform.json").read_text())
    check_header(report, "sparse grid against uniform grids in VTK")
    assert report["machine"]["mem_total_bytes"] > 0
    for entry in report["scenes"]:
        for name in ("reference", "reference_check", "sparse"):
            assert entry[name]["render"]["render_s"] > 0 and entry[name]["coefficient_bytes"] > 0
        # The reference has converged: its check (twice its step) is closer to it than the sparse render.
        assert entry["reference_check"]["error"]["rms"] < entry["sparse"]["error"]["rms"]
        measured = [u for u in entry["uniform"] if "skipped" not in u]
        assert measured
        for u in measured:
            assert u["expand_s"] > 0 and u["array_bytes"] == u["n"] ** 3 * 8
            assert u["peak_rss_expand_bytes"] > 0
            for mapper in ("fixed_point", "smart"):
                m = u[mapper]
                assert m["render_s"] > 0 and m["first_render_s"] > 0 and m["peak_rss_bytes"] > 0
                assert set(m["error"]) >= {"max_abs", "rms", "psnr_db"}
            assert u["smart"]["render_mode"]
    ct = report["ct_head"]
    assert ct["voxels"]["array_bytes"] > 0 and ct["voxels"]["fixed_point"]["render_s"] > 0
    # The three CT errors are distances between the same three images: the triangle inequality holds.
    vtk_mappers = ct["voxels"]["smart"]["error_vs_fixed_point"]
    for e in ct["sparse"]:
        for measure in ("rms", "max_abs"):
            to_fixed_point, to_smart = e["error_vs_fixed_point"][measure], e["error_vs_smart"][measure]
            assert abs(to_fixed_point - to_smart) - 1e-9 <= vtk_mappers[measure] <= to_fixed_point + to_smart + 1e-9
    for e in ct["sparse"]:
        assert e["render"]["render_s"] > 0 and e["error_vs_fixed_point"]["rms"] > 0 and e["error_vs_smart"]
    assert finite_numbers(report)
    for name in ("uniform_speed_error.png", "uniform_images_galaxy.png", "uniform_images_ct_head.png"):
        assert (tmp_path / name).stat().st_size > 1000


def test_levels_benchmark_writes_its_results(tmp_path):
    run("bench_levels.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "levels.json").read_text())
    check_header(report, "level scaling")
    assert [r["level"] for r in report["levels"]] == [4, 5, 6]
    for row in report["levels"]:
        assert row["coefficient_bytes"] == row["points"] * 8
        assert row["build_s"] > 0 and row["frame_s"] > 0 and row["peak_rss_bytes"] > 0
        assert row["uniform_bytes"] == (2 ** row["level"] + 1) ** 3 * 4 and row["uniform_fits_in_memory"]
    level = report["uniform_stops_fitting_at_level"]
    assert (2**level + 1) ** 3 * 4 > report["mem_total_bytes"] >= (2 ** (level - 1) + 1) ** 3 * 4
    assert finite_numbers(report)
    assert (tmp_path / "levels.png").stat().st_size > 1000


def test_parallel_benchmark_writes_its_results(tmp_path):
    run("bench_parallel.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "parallel.json").read_text())
    check_header(report, "parallel rendering: ranks and threads")
    assert [(r["ranks"], r["threads"]) for r in report["runs"]] == [(1, 1), (2, 1), (1, 2)]
    for r in report["runs"]:
        assert r["total_s"] > 0 and 0 < r["load_balance"] <= 1 and len(r["rank_seconds"]) == r["ranks"]
    assert finite_numbers(report)
    assert (tmp_path / "parallel.png").stat().st_size > 1000


def test_interaction_benchmark_writes_its_results(tmp_path):
    run("bench_interaction.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "interaction.json").read_text())
    check_header(report, "interaction: camera orbit at a time budget")
    c = report["config"]
    steps, budgets = c["steps"], c["budgets"]
    assert steps == 3 and len(budgets) == 3 and [ranks for ranks, _ in c["rank_cases"]] == [1, 2]
    assert len(report["references"]["render_times_s"]) == steps and min(report["references"]["render_times_s"]) > 0
    assert [[o["ranks"], o["threads"]] for o in report["orbits"]] == c["rank_cases"]
    for orbit in report["orbits"]:
        assert [entry["budget_s"] for entry in orbit["runs"]] == budgets
        for entry in orbit["runs"]:
            frames = entry["frames"]
            assert [f["step"] for f in frames] == list(range(1, steps + 1))
            for f in frames:
                # Every camera step restarts: the frame is one pass of that budget, partial or complete.
                assert 0 < f["fraction"] <= 1 and f["frame_s"] > 0 and f["pass_rays_per_rank"] >= 1
                assert f["pass_budget_s"] == entry["budget_s"] and f["refining"] == (f["fraction"] < 1)
                e = f["error"]
                assert e["identical"] == (e["rms"] == 0)
                if f["fraction"] == 1:  # a complete image is the one-pass reference bit for bit
                    assert e["identical"]
                if not e["identical"]:
                    assert 0 < e["psnr_db"] < 999 and e["max_abs"] > 0
            times = [f["frame_s"] for f in frames]
            assert entry["frame_s"]["median"] == statistics.median(times) and entry["frame_s"]["max"] == max(times)
            assert entry["fraction"]["min"] == min(f["fraction"] for f in frames)
            # Once the camera stops, passes go on to the complete image, identical to the reference.
            assert entry["final_identical_to_reference"] and entry["final_error"]["identical"]
            assert entry["final_fraction"] == 1 and entry["passes_to_final"] == 1 + len(entry["still_passes_s"])
            assert math.isclose(entry["time_to_final_s"], frames[-1]["frame_s"] + sum(entry["still_passes_s"]))
            assert (entry["passes_to_final"] == 1) == (frames[-1]["fraction"] == 1)
    fp = report["fixed_point"]
    assert fp["array_bytes"] == fp["n"] ** 3 * 8 and fp["expand_s"] > 0 and fp["still_render_s"] > 0
    assert fp["interactive_sample_distance"] == 2 * fp["sample_distance"]
    assert [entry["budget_s"] for entry in fp["runs"]] == budgets
    lowest, highest = fp["image_sample_distance_range"]
    for entry in fp["runs"]:
        # The volume gets its share of the window's budget; the outline takes the rest.
        assert entry["allocated_as_expected"] and 0 < entry["allocated_share_of_budget"] < 1
        assert [f["step"] for f in entry["frames"]] == list(range(1, steps + 1))
        for f in entry["frames"]:
            assert 0 < f["allocated_render_time_s"] < entry["budget_s"] and f["frame_s"] > 0
            assert lowest <= f["image_sample_distance"] <= highest and 0 < f["error"]["psnr_db"]
        # Still once the camera stops: every pixel's ray, as the full-quality still render.
        assert entry["still_image_sample_distance"] == lowest and entry["still_allocated_render_time_s"] > 1
        assert entry["still_error"] == fp["still_error_vs_reference"]
    assert finite_numbers(report)
    assert (tmp_path / "interaction.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 9. Interaction" in text and "| 2 x 1 |" in text and "interaction.png" in text
    assert "- **Interaction** (galaxy level 5" in text


def report_text(results, out):
    result = subprocess.run(
        [sys.executable, os.path.join(PERFORMANCE, "report.py"), "--results", str(results), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return out.read_text()


SECTION_HEADINGS = [
    "## 1. Against uniform grids",
    "## 2. Level scaling",
    "## 3. Speed against error",
    "## 4. Parallel rendering",
    "## 5. Preview quality",
    "## 6. Sparse grid evaluation",
    "## 11. Walker before and after",
    "## 12. Deep grids",
]


def test_adaptive_benchmark_writes_its_results(tmp_path):
    run("bench_adaptive.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "adaptive.json").read_text())
    check_header(report, "adaptive grids")
    assert finite_numbers(report)
    depths = report["depths"]
    assert [d["depth"] for d in depths] == report["config"]["depths"]
    assert all(a["points"] < b["points"] for a, b in zip(depths, depths[1:]))
    for d in depths:
        assert d["closed"] and 8 < d["bytes_per_point"] < 64
        for where in ("near", "uniform"):
            assert all(v <= 1e-12 for v in d[where]["max_relative_difference"].values())
            assert d[where]["ours_points_per_s"] > 0 and d[where]["tasmanian_points_per_s"] > 0
    scene = report["scene"]
    assert scene["closed"] and scene["points"] <= scene["max_points"] and scene["embedding_bytes"] > 8 * scene["points"]
    for evaluation in ("direct", "incremental"):
        assert sorted(scene["frame_s"][evaluation]) == sorted(map(str, report["threads"]))
        assert scene["half_step_errors"][evaluation]["max_abs"] <= 255
    assert scene["incremental_vs_direct"]["max_abs"] <= 1  # both exact at the same samples
    assert set(scene["previews"]) == {"1/64", "1/16"}
    regular = report["regular_path"]
    assert regular["same_results"] and sorted(regular["after_over_before"]) == [
        "direct_us_per_ray",
        "evaluate_ns_per_point",
        "incremental_us_per_ray",
    ]
    assert all(v > 0 for v in regular["after_over_before"].values())
    assert (tmp_path / "adaptive.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 10. Adaptive grids" in text and "The regular path before (commit 355e38d)" in text


def test_report_has_every_section_with_or_without_results(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    text = report_text(empty, tmp_path / "empty.md")
    assert all(h in text for h in SECTION_HEADINGS)
    assert text.count("Not measured yet: run `./sgvis bench`") >= 6
    results = tmp_path / "results"
    run("bench_levels.py", results, "--tiny")
    run("bench_core.py", results, "--tiny")
    text = report_text(results, tmp_path / "report.md")
    assert all(h in text for h in SECTION_HEADINGS)
    assert "| 6 | 3713 |" in text and "levels.png" in text and "model name" not in text
    core = json.loads((results / "core.json").read_text())
    assert f"measured on {core['machine']['cpu']} (" in text and "Tasmanian points/s, 2 threads" in text
    assert "### Instruction set: x86-64-v3 against native" in text and "| native / x86-64-v3 |" in text


def test_speed_benchmark_writes_its_results(tmp_path):
    run("bench_speed.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "speed.json").read_text())
    check_header(report, "speed against error")
    assert finite_numbers(report)
    assert {(r["level"], r["step_cells"]) for r in report["per_ray"]} >= {(5, 0.5), (6, 4.0)}
    # Direct and incremental sample the same points: the images agree.
    assert all(r["max_difference_255"] <= 1.0 for r in report["per_ray"])
    assert set(report["equal_error"]) == {"xray", "dvr", "iso"}
    for entry in report["equal_error"].values():
        assert entry["best"]["incremental"] is not None  # the exact path always reaches 1/255
    assert {r["lod"] for r in report["lod"]["galaxy"]["rows"]} == {"global", "blockwise"}
    assert report["footprint"]["rows"]
    assert (tmp_path / "speed.png").stat().st_size > 1000


def test_walker_benchmark_writes_its_results(tmp_path):
    run("bench_walker.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "walker.json").read_text())
    check_header(report, "walker regression")
    assert finite_numbers(report)
    config = report["config"]
    user = report["user"]
    assert user["ranks"] == 1 and user["repeat"] == config["user"]["repeat"] == 1
    size = config["user"]["size"]
    for name in ("default", "old"):
        look = user["looks"][name]
        for evaluation in ("direct", "incremental"):
            e = look[evaluation]
            assert e["rays"] == size[0] * size[1] and e["samples"] > 0
            assert len(e["ray_seconds_runs"]) == user["repeat"] and e["ray_seconds"] > 0
            assert e["ray_seconds"] == statistics.median(e["ray_seconds_runs"])
        assert look["direct_over_incremental"] == look["direct"]["ray_seconds"] / look["incremental"]["ray_seconds"]
    levels = user["value_levels"]
    assert levels["lo"] <= levels["start"] < levels["hi"]
    old = user["opacity_points"]["old"]
    assert [p[1] for p in old] == [0.0, 0.0, 0.35, 0.9] and old[0][0] == levels["lo"] and old[-1][0] == levels["hi"]
    goal = user["goal"]
    assert goal["ratio"] == user["looks"]["default"]["direct_over_incremental"]
    assert goal["met"] == (goal["ratio"] >= goal["direct_over_incremental_at_least"] == 6.0)
    walker = report["walker"]
    assert walker["base"] == "d4df335" and walker["threads"] == 1 and walker["repeat"] == config["walker"]["repeat"]
    assert [[f["level"], f["image"]] for f in walker["frames"]] == config["walker"]["frames"]
    for frame in walker["frames"]:
        assert frame["rays"] == frame["image"][0] * frame["image"][1] and frame["coefficients"] > 0
        assert sorted(frame["transfers"]) == ["look", "speed"]
        for entry in frame["transfers"].values():
            for build in ("before", "after"):
                b = entry[build]
                for evaluation in ("direct", "incremental"):
                    runs = b[f"{evaluation}_us_per_ray_runs"]
                    assert len(runs) == walker["repeat"] and min(runs) > 0
                    assert b[f"{evaluation}_us_per_ray"] == statistics.median(runs)
                    assert b[f"{evaluation}_samples"] > 0 and b[f"{evaluation}_repeatable"]
                    assert len(b[f"{evaluation}_pixel_hash"]) == 16
                assert b["direct_over_incremental"] == b["direct_us_per_ray"] / b["incremental_us_per_ray"]
                assert b["prepare_seconds"] > 0
            for key, ratio in entry["after_over_before"].items():
                assert ratio == entry["after"][key] / entry["before"][key]
            # The same commit-independent settings: both builds render the same pixels bit for bit.
            for evaluation in ("direct", "incremental"):
                same = entry["after"][f"{evaluation}_pixel_hash"] == entry["before"][f"{evaluation}_pixel_hash"]
                assert entry["same_pixels"][evaluation] == same
                assert same, (frame["level"], evaluation)
                assert entry["after"][f"{evaluation}_pixel_sum"] == entry["before"][f"{evaluation}_pixel_sum"]
            assert entry["no_slower"] == all(
                entry["after_over_before"][f"{e}_us_per_ray"] <= 1 + walker["no_slower_tolerance"]
                for e in ("direct", "incremental")
            )
    assert walker["no_slower"] == all(f["transfers"]["speed"]["no_slower"] for f in walker["frames"])
    assert walker["same_pixels"]
    assert (tmp_path / "walker.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 11. Walker before and after" in text and "| default (transparent up to the median) |" in text
    assert "compiled against the cores of d4df335" in text


def test_deep_benchmark_writes_its_results(tmp_path):
    import sparsegrid

    run("bench_deep.py", tmp_path, "--tiny")
    report = json.loads((tmp_path / "deep.json").read_text())
    check_header(report, "deep grids")
    assert finite_numbers(report)
    assert report["ranks"] == 1 and report["threads"] == 0 and report["eps"] == 0.03
    assert report["transfer"]["unit_distance"] == 0.05 and report["transfer"]["range"] == [0.0, 1.0]
    unit = report["unit"]
    assert unit["repeat"] == 3 and len(unit["render_times_s"]) == 3 and unit["first_render_s"] > 0
    assert unit["render_s"] == statistics.median(unit["render_times_s"]) > 0
    assert unit["dtype"] == "float" and unit["array_bytes"] == unit["n"] ** 3 * 4
    assert unit["sample_distance"] == unit["step"] > 0 and unit["peak_rss_bytes"] > 0
    assert 0 < unit["error_vs_auto_whole"]["rms"] < 255  # the same view: both images show the scene
    l16 = report["level16"]
    paths, (w, h) = l16["paths"], l16["image"]
    assert sorted(paths) == ["auto", "direct", "incremental"] and l16["auto_took"] in ("incremental", "direct")
    rays = {"preview": w * h // 16, "whole": w * h, "exact": w * h}
    for evaluation, entry in paths.items():
        assert entry["coefficient_bytes"] == entry["points"] * 8 and entry["build_seconds"] > 0
        assert entry["peak_rss_bytes"] >= entry["peak_rss_after_build_bytes"] > 0
        for name, count in rays.items():
            e = entry[name]
            # auto takes one path for every case (it depends on the step, not on eps or the rays).
            assert e["evaluation"] == (l16["auto_took"] if evaluation == "auto" else evaluation), (evaluation, name)
            assert e["rays"] == count and e["samples"] > 0 and e["ray_seconds"] > 0 and e["table_seconds"] >= 0
            assert e["units"] == e["seconds"] / unit["render_s"]
            assert e["ray_units"] == e["ray_seconds"] / unit["render_s"]
            if e["estimated"]:
                assert name == "exact" and evaluation != "auto" and e["pilot_rays"] == max(1, w * h // 256)
                assert e["seconds"] >= e["pilot_seconds"] > 0
            else:
                assert e["seconds"] >= e["ray_seconds"] + e["table_seconds"]
        # The tiny budget is 0: the explicit paths' exact frames are the pilots' estimates.
        assert entry["exact"]["estimated"] == (evaluation != "auto")
    goals = l16["goals"]
    assert {name: g["at_most_units"] for name, g in goals.items()} == {"preview": 4.0, "whole": 45.0}
    for name, g in goals.items():
        assert g["units"] == paths["auto"][name]["units"] and g["met"] == (g["units"] <= g["at_most_units"])
    frames = [paths["auto"]["deep_frames"]] + [e for e in report["deep"] if "first" in e]
    assert [e["level"] for e in report["deep"]] == [8, sparsegrid.MAX_LEVEL]
    measured, skipped = report["deep"]
    assert measured["coefficient_bytes"] == measured["points"] * 8 == measured["expected_coefficient_bytes"]
    assert measured["peak_rss_bytes"] >= measured["peak_rss_after_build_bytes"] > 0 and measured["build_seconds"] > 0
    for f in frames:
        assert f["image"] == report["deep_image"] and f["eps"] == report["eps"]
        for name in ("first", "second"):
            e = f[name]
            assert e["rays"] == f["image"][0] * f["image"][1] and not e["estimated"]
            assert e["evaluation"] in ("incremental", "direct") and e["seconds"] >= e["ray_seconds"] > 0
            assert e["units"] == e["seconds"] / unit["render_s"]
    # The memory check comes before building: the deepest level's coefficients never fit.
    assert "first" not in skipped and skipped["expected_coefficient_bytes"] > skipped["mem_total_bytes"]
    assert skipped["skipped"].startswith("its coefficients need")
    assert (tmp_path / "deep.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 12. Deep grids" in text and "| (a) first 6.25 % of the rays, table included |" in text
    assert f"`auto` took the **{l16['auto_took']}** path" in text
    assert f"| {sparsegrid.MAX_LEVEL} | " in text and "| skipped: its coefficients need" in text
    assert f"- **Level {l16['level']}** (galaxy, {paths['auto']['points']} coefficients" in text
