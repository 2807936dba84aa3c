"""The sparsegrid package in ParaView's pvbatch (after `source build/env.sh`)."""

# ctest labels: paraview
import os
import pathlib
import subprocess


def test_pvbatch_imports_and_runs_the_filters():
    script = pathlib.Path(__file__).parent / "scripts" / "package_in_pvbatch.py"
    result = subprocess.run(["pvbatch", str(script)], capture_output=True, text=True, timeout=120, env=dict(os.environ))
    assert result.returncode == 0, result.stdout + result.stderr
    import sparsegrid

    expected = sparsegrid.scene("orbital", 6)
    line = [text for text in result.stdout.splitlines() if text.startswith("coefficients")][0].split()
    assert int(line[1]) == expected.num_points
    assert float(line[3]) == expected.evaluate([[0.0, 0.0, 0.3]])[0]
