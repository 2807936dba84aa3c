"""Client-server, a still render is one pass of about a second; a screenshot still takes the whole
image (test_paraview_progress.py). Grabs the client's window after a still render (the image so
far) as $SPARSEGRID_GUI_OUT/pass.png, saves a screenshot at once (first.png) and another once the GUI
has had time to refine (later.png); writes screenshot.json at the end.

    SPARSEGRID_GUI_OUT=FOLDER SPARSEGRID_GUI_SERVER=cs://localhost:PORT \\
        paraview --server-url=cs://localhost:PORT --script=gui_screenshot.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import os
import traceback

# The GUI's own helpers (as in every GUI script of these tests): `out` is $SPARSEGRID_GUI_OUT, `builtin`
# says there is no server ($SPARSEGRID_GUI_SERVER), fail(code) writes the traceback to error.txt (the GUI
# shows it in a window of its own otherwise), finish(code, **result) writes the result to
# screenshot.json; both end the GUI, which would otherwise wait for its user.
out = os.environ["SPARSEGRID_GUI_OUT"]
builtin = os.environ.get("SPARSEGRID_GUI_SERVER") is None


def fail(code):
    with open(os.path.join(out, "error.txt"), "w") as f:
        f.write(traceback.format_exc())
    os._exit(code)


def finish(code, **result):
    with open(os.path.join(out, "screenshot.json"), "w") as f:
        json.dump(result, f)
    os._exit(code)


try:
    from paraview.simple import *
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

    src = SparseGridSource(Scene="galaxy", Level=7)
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [320, 240]
    view.OrientationAxesVisibility = 0
    rep = Show(src, view)
    rep.SparseGridEvaluation = "Direct"  # a few seconds for the whole image
    rep.SparseGridSampleDistance = 0.002
    ResetCamera(view)
    Render(view)
    view.GetActiveCamera().Azimuth(15)
    Render(view)  # one pass after the restart: the image so far
    grab = vtkWindowToImageFilter()
    grab.SetInput(view.GetRenderWindow())
    grab.ShouldRerenderOff()
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtkPNGWriter()
    writer.SetInputData(grab.GetOutput())
    writer.SetFileName(os.path.join(out, "pass.png"))
    writer.Write()
    SaveScreenshot(os.path.join(out, "first.png"), view, ImageResolution=[320, 240])
    interactor = view.GetInteractor()

    def later(caller, event):
        try:
            SaveScreenshot(os.path.join(out, "later.png"), view, ImageResolution=[320, 240])
            finish(0)
        except Exception:
            fail(4)

    interactor.AddObserver("TimerEvent", later)
    interactor.CreateOneShotTimer(3000)
except Exception:
    fail(1)
