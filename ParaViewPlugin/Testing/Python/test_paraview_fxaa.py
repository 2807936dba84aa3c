"""The Sparse Grid Volume turns the view's FXAA off while it is shown (FXAA would smooth the
composite on several ranks but not the volume on one, so images would depend on the rank count),
and only the last Sparse Grid Volume hidden in a view turns it back on."""

# ctest labels: paraview
import subprocess

import pytest

from sgtesting.processes import MPI_ENV

TWO_VOLUMES = """
from paraview.simple import *
view = CreateView("RenderView")
view.ViewSize = [80, 60]
view.UseFXAA = 1
volumes = {}
for name, scene in (("a", "galaxy"), ("b", "marschner-lobb")):
    volumes[name] = SparseGridSource(Scene=scene, Level=5)
    Show(volumes[name], view).SetRepresentationType("Sparse Grid Volume")
fxaa = lambda: int(view.GetClientSideObject().GetUseFXAA())
Render(view)
print("BOTH", fxaa())
for name in "{order}":
    Hide(volumes[name], view)
    hidden = fxaa()
    Render(view)
    print("HID", name, hidden, fxaa())
Show(volumes["a"], view)
Render(view)
print("SHOWN-AGAIN", fxaa())
"""


@pytest.mark.parametrize("order", ["ab", "ba"])
def test_fxaa_stays_off_until_the_last_sparse_grid_volume_is_hidden(order, tmp_path):
    script = tmp_path / "two_volumes.py"
    script.write_text(TWO_VOLUMES.replace("{order}", order))
    result = subprocess.run(["pvbatch", str(script)], capture_output=True, text=True, timeout=120, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = [line for line in result.stdout.splitlines() if line.split()[0] in ("BOTH", "HID", "SHOWN-AGAIN")]
    # After each Hide and after the render that follows it.
    assert lines == ["BOTH 0", f"HID {order[0]} 0 0", f"HID {order[1]} 1 1", "SHOWN-AGAIN 0"], result.stdout
