"""The sparsegrid package in ParaView's pvbatch (after `source build/env.sh`)."""

# ctest labels: paraview
import os
import subprocess

SCRIPT = """
import sparsegrid
source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("orbital")
source.SetLevel(6)
source.Update()
grid = sparsegrid.from_image(source.GetOutput())
print("coefficients", grid.num_points, "value", grid.evaluate([[0.0, 0.0, 0.3]])[0])
"""


def test_pvbatch_imports_and_runs_the_filters(tmp_path):
    script = tmp_path / "pv.py"
    script.write_text(SCRIPT)
    result = subprocess.run(["pvbatch", str(script)], capture_output=True, text=True, timeout=120, env=dict(os.environ))
    assert result.returncode == 0, result.stdout + result.stderr
    import sparsegrid

    expected = sparsegrid.scene("orbital", 6)
    line = [text for text in result.stdout.splitlines() if text.startswith("coefficients")][0].split()
    assert int(line[1]) == expected.num_points
    assert float(line[3]) == expected.evaluate([[0.0, 0.0, 0.3]])[0]
