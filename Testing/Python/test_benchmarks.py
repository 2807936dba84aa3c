"""The benchmark scripts keep working: quick runs on tiny sizes write complete, finite results.
(Speeds are not asserted: they are measured by ./sgvis bench.)"""
import json
import math
import os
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
    result = subprocess.run([sys.executable, os.path.join(PERFORMANCE, script), "--out", str(out), *args],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr


def test_core_benchmark_writes_its_results(tmp_path):
    run("bench_core.py", tmp_path, "--quick")
    report = json.loads((tmp_path / "core.json").read_text())
    assert [r["level"] for r in report["results"]] == [4, 6]
    for entry in report["results"]:
        assert entry["points_per_s"]["1"] > 0 and entry["points_per_s"]["2"] > 0
        assert entry["tasmanian"]["points_per_s"] > 0
        assert entry["hierarchize_s"] >= 0
    assert finite_numbers(report)
    assert (tmp_path / "core_throughput.png").stat().st_size > 1000


def test_pixel_order_benchmark_writes_its_results(tmp_path):
    run("bench_pixel_order.py", tmp_path, "--quick")
    report = json.loads((tmp_path / "pixel_order.json").read_text())
    assert set(report["load_balance"]) == {"galaxy", "orbital", "ct-head"}
    for scene in report["load_balance"].values():
        for rows in scene["schemes"].values():
            assert all(1.0 <= r["max_over_mean"] and 0 < r["fastest_over_slowest"] <= 1.0 for r in rows)
    for scene in report["preview"].values():
        assert len(scene["sparsegrid order (block preview)"]) == 5
    assert report["spread"] and set(report["distribution_seconds"]["seconds"]) >= {"tiles", "golden"}
    assert report["distribution_seconds"]["render_first_preview_s"] > 0
    assert finite_numbers({k: v for k, v in report.items() if k != "spread"})
    for name in ("pixel_first_rays.png", "pixel_distributions.png", "pixel_balance_galaxy.png",
                 "pixel_preview_ct-head.png"):
        assert (tmp_path / name).stat().st_size > 1000
