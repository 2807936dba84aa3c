"""The benchmark scripts keep working: runs at their tiny sizes (--tiny) write complete, finite results,
as each benchmark's own check_results says, and report.py reports them.
(Speeds are not asserted: they are measured by ./sgvis bench.)"""

# ctest labels: benchmarks
import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PERFORMANCE = os.path.join(HERE, "..", "Performance")

# pytest explains a failed assert of a benchmark's check_results as it does the tests' own.
BENCH_MODULES = [f[:-3] for f in os.listdir(PERFORMANCE) if f.startswith("bench_") and f.endswith(".py")]
pytest.register_assert_rewrite(*BENCH_MODULES)
sys.path.insert(0, PERFORMANCE)
import bench_adaptive  # noqa: E402
import bench_core  # noqa: E402
import bench_deep  # noqa: E402
import bench_interaction  # noqa: E402
import bench_interop  # noqa: E402
import bench_levels  # noqa: E402
import bench_multihost  # noqa: E402
import bench_parallel  # noqa: E402
import bench_pixel_order  # noqa: E402
import bench_speed  # noqa: E402
import bench_uniform  # noqa: E402
import bench_walker  # noqa: E402


def run(script, out, *args):
    result = subprocess.run(
        [sys.executable, os.path.join(PERFORMANCE, script), "--out", str(out), *args],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def tiny_results(bench, out):
    """Runs `bench` at its tiny sizes into `out` and returns its results, checked: complete and
    consistent (its check_results), of a tiny run, on this machine's CPU."""
    run(f"{bench.__name__}.py", out, "--tiny")
    report = json.loads((out / bench.RESULTS_FILE).read_text())
    bench.check_results(report)
    assert report["mode"] == "tiny"
    assert set(report["machine"]["vector_flags"]) <= set(open("/proc/cpuinfo").read().split())
    return report


def test_core_benchmark_writes_its_results(tmp_path):
    report = tiny_results(bench_core, tmp_path)
    assert [r["level"] for r in report["results"]] == [4, 6]
    assert all("hierarchize_times_s" in r for r in report["results"])  # check_results checked them
    sets = report["instruction_sets"]
    assert [e["level"] for e in sets["results"]] == [6]
    assert sets["results"][0]["grid_points"] == report["results"][1]["grid_points"]  # both at level 6
    assert (tmp_path / "core_throughput.png").stat().st_size > 1000


def test_interop_benchmark_writes_its_results(tmp_path):
    tiny_results(bench_interop, tmp_path)
    assert (tmp_path / "interop.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 7. SG++ and Tasmanian grids" in text and "| tasmanian binary |" in text


def test_multihost_benchmark_writes_its_results(tmp_path):
    report = tiny_results(bench_multihost, tmp_path)
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 8. Across hosts" in text
    if "skipped" in report:  # no test hosts (not root): the report says why
        assert f"Skipped, no test hosts (network namespaces) here: {report['skipped']}" in text
        return
    assert [(t["program"], t["hosts"]) for t in report["timing"]] == [("sgrender", 1), ("sgrender", 2)]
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
    report = tiny_results(bench_pixel_order, tmp_path)
    for scene in report["load_balance"].values():  # up to 16 ranks: every rank gets pixels
        assert all(r["fastest_over_slowest"] > 0 for rows in scene["schemes"].values() for r in rows)
    for name in (
        "pixel_first_rays.png",
        "pixel_distributions.png",
        "pixel_balance_galaxy.png",
        "pixel_preview_ct-head.png",
    ):
        assert (tmp_path / name).stat().st_size > 1000
    # report.py writes both reports: the pixel order's sections of one, the whole of the other.
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "### Load balance simulated to many ranks" in text and "## 5. Preview quality" in text
    document = (tmp_path / "PIXEL_ORDER.md").read_text()
    assert document.startswith("# The progressive pixel order: measurements")
    assert "### ct-head (128x128)" in document and "](./pixel_preview_ct-head.png)" in document


# The rendering benchmarks and the report (they need X: ctest runs under Xvfb).
def test_uniform_benchmark_writes_its_results(tmp_path):
    tiny_results(bench_uniform, tmp_path)
    for name in ("uniform_speed_error.png", "uniform_images_galaxy.png", "uniform_images_ct_head.png"):
        assert (tmp_path / name).stat().st_size > 1000


def test_levels_benchmark_writes_its_results(tmp_path):
    report = tiny_results(bench_levels, tmp_path)
    assert [r["level"] for r in report["levels"]] == [4, 5, 6]
    assert all(row["uniform_fits_in_memory"] for row in report["levels"])
    assert (tmp_path / "levels.png").stat().st_size > 1000


def test_parallel_benchmark_writes_its_results(tmp_path):
    tiny_results(bench_parallel, tmp_path)
    assert (tmp_path / "parallel.png").stat().st_size > 1000


def test_interaction_benchmark_writes_its_results(tmp_path):
    report = tiny_results(bench_interaction, tmp_path)
    assert report["config"]["steps"] == 3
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
    tiny_results(bench_adaptive, tmp_path)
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
    report = tiny_results(bench_speed, tmp_path)
    assert {(r["level"], r["step_cells"]) for r in report["per_ray"]} >= {(5, 0.5), (6, 4.0)}
    assert (tmp_path / "speed.png").stat().st_size > 1000


def test_walker_benchmark_writes_its_results(tmp_path):
    report = tiny_results(bench_walker, tmp_path)
    assert report["user"]["repeat"] == 1
    assert (tmp_path / "walker.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 11. Walker before and after" in text and "| default (transparent up to the median) |" in text
    assert "compiled against the cores of d4df335" in text


def test_deep_benchmark_writes_its_results(tmp_path):
    import sparsegrid

    report = tiny_results(bench_deep, tmp_path)
    l16 = report["level16"]
    paths = l16["paths"]
    for evaluation, entry in paths.items():
        # The tiny budget is 0: the explicit paths' exact frames are the pilots' estimates.
        assert entry["exact"]["estimated"] == (evaluation != "auto")
    assert [e["level"] for e in report["deep"]] == [8, sparsegrid.MAX_LEVEL]
    measured, skipped = report["deep"]
    assert "first" in measured  # so check_results checked its build and frames
    # The memory check comes before building: the deepest level's coefficients never fit.
    assert "first" not in skipped and skipped["expected_coefficient_bytes"] > skipped["mem_total_bytes"]
    assert skipped["skipped"].startswith("its coefficients need")
    assert (tmp_path / "deep.png").stat().st_size > 1000
    text = report_text(tmp_path, tmp_path / "report.md")
    assert "## 12. Deep grids" in text and "| (a) first 6.25 % of the rays, table included |" in text
    assert f"`auto` took the **{l16['auto_took']}** path" in text
    assert f"| {sparsegrid.MAX_LEVEL} | " in text and "| skipped: its coefficients need" in text
    assert f"- **Level {l16['level']}** (galaxy, {paths['auto']['points']} coefficients" in text
