"""Pass time in ParaView (SparseGridPassTime): by default a still render draws the whole image (as
pvbatch scripts and screenshots expect) and an interactive render gets ParaView's interactive share
of a second, after which the next still render continues the same sequence; with a pass time every
render is a pass of about that length. ParaView's interactive image reduction is held off while a
Sparse Grid Volume is shown (its passes are the reduction). The final picture is the same in every case and on 1 and 2
pvbatch ranks (IceT), so the ranks agreed on every pass's rays."""

# ctest labels: paraview mpi
import json
import subprocess

import numpy as np
import pytest

from sgtesting.images import read_png
from sgtesting.processes import MPI_ENV

SCRIPT = """
import json, sys
from paraview.simple import *
import sparsegrid.SparseGridRepresentation  # typed access to the mapper
pass_time, out = float(sys.argv[1]), sys.argv[2]
src = SparseGridSource(Scene="galaxy", Level=7)
view = CreateView("RenderView")
view.ViewSize = [160, 120]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
rep.SparseGridPassTime = pass_time
ResetCamera(view)
view.GetActiveCamera().Azimuth(30)
Render(view)
mapper = rep.GetClientSideObject().GetActiveRepresentation().GetMapper()
facts = {"first": [mapper.GetLastPassBudget(), mapper.GetFractionDone()], "renders": 1}
while mapper.IsRefining():
    Render(view)
    facts["renders"] += 1
SaveScreenshot(out, view, ImageResolution=[160, 120])
view.GetActiveCamera().Azimuth(20)
view.SMProxy.InteractiveRender()
facts["interactive"] = [mapper.GetLastPassBudget(), mapper.GetFractionDone(), mapper.GetNumberOfPassesDone()]
Render(view)
facts["still"] = [mapper.GetLastPassBudget(), mapper.GetFractionDone(), mapper.GetNumberOfPassesDone()]
reduction = lambda: view.GetClientSideObject().GetInteractiveRenderImageReductionFactor()
facts["reduction"] = [reduction()]
Hide(src, view)
Render(view)
facts["reduction"].append(reduction())
print("FACTS", json.dumps(facts))
"""


def run(tmp_path, ranks, pass_time):
    script = tmp_path / "pass_time.py"
    script.write_text(SCRIPT)
    out = tmp_path / f"r{ranks}_{pass_time}.png"
    command = ["mpiexec", "-n", str(ranks), "pvbatch", str(script), str(pass_time), str(out)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    line = next(line for line in result.stdout.splitlines() if line.startswith("FACTS "))
    return json.loads(line[len("FACTS ") :]), read_png(out)


@pytest.mark.parametrize("ranks", [1, 2])
def test_interactive_renders_are_previews_and_still_renders_continue(tmp_path, ranks):
    facts, automatic = run(tmp_path, ranks, 0)
    # Still: the time ParaView allots a still render (minutes), the whole image at once.
    assert facts["first"][0] > 10 and facts["first"][1] == 1.0 and facts["renders"] == 1
    # Interactive: a fraction of a second, a preview; the still render then continues it.
    budget, fraction, passes = facts["interactive"]
    assert 0 < budget < 1 and 0 < fraction < 1 and passes == 1
    budget, fraction, passes = facts["still"]
    assert budget > 10 and fraction == 1.0 and passes == 2
    # ParaView's own interactive image reduction is held off while the volume is shown: reduced
    # interactive renders changed the projection, so every still render started over.
    assert facts["reduction"] == [1, 2]

    facts, timed = run(tmp_path, ranks, 0.01)
    assert facts["first"][0] == 0.01 and facts["first"][1] < 1 and facts["renders"] > 2
    assert facts["interactive"][0] == 0.01 and facts["still"][0] == 0.01
    assert np.array_equal(automatic, timed)


def test_pass_time_does_not_depend_on_the_rank_count(tmp_path):
    images = [run(tmp_path, ranks, 0.01)[1] for ranks in (1, 2)]
    assert np.array_equal(images[0], images[1])
    assert images[0].max() > 50
