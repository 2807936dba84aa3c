"""Continuous refinement in the GUI (test_paraview.py): after the script's one Render() the GUI's
event loop renders pass after pass until the image is complete, then stops (a phase ends after a
second without a render); a simulated mouse drag pauses it and restarts the sequence, which
completes again. Built in, the passes are read from the mapper, and a one-pass render of the first
camera equals the refined image; client-server, the mapper is on the server, so only the renders
are counted. Writes $SPARSEGRID_GUI_OUT/refinement.json.

    SPARSEGRID_GUI_OUT=FOLDER paraview --script=gui_refinement.py
    SPARSEGRID_GUI_OUT=FOLDER SPARSEGRID_GUI_SERVER=cs://localhost:PORT \\
        paraview --server-url=cs://localhost:PORT --script=gui_refinement.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import hashlib
import json
import os
import time
import traceback

# The GUI's own helpers (as in every GUI script of these tests): `out` is $SPARSEGRID_GUI_OUT, `builtin`
# says there is no server ($SPARSEGRID_GUI_SERVER), fail(code) writes the traceback to error.txt (the GUI
# shows it in a window of its own otherwise), finish(code, **result) writes the result to
# refinement.json; both end the GUI, which would otherwise wait for its user.
out = os.environ["SPARSEGRID_GUI_OUT"]
builtin = os.environ.get("SPARSEGRID_GUI_SERVER") is None


def fail(code):
    with open(os.path.join(out, "error.txt"), "w") as f:
        f.write(traceback.format_exc())
    os._exit(code)


def finish(code, **result):
    with open(os.path.join(out, "refinement.json"), "w") as f:
        json.dump(result, f)
    os._exit(code)


try:
    from paraview.simple import *
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_INT
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
    import sparsegrid.SparseGridRepresentation  # noqa: F401  (typed access to the mapper)

    src = SparseGridSource(Scene="galaxy", Level=6)
    view = GetActiveViewOrCreate("RenderView")
    rep = Show(src, view)
    rep.SetRepresentationType("Sparse Grid Volume")
    rep.ScalarOpacityUnitDistance = 0.05
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    rays_per_pass = 160 * 120 // (6 * ranks)  # six passes
    rep.SparseGridRaysPerPass = rays_per_pass
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    ResetCamera(view)
    camera = view.GetActiveCamera()
    camera.Azimuth(20)  # restarts whatever the GUI rendered on Show
    interactor = view.GetInteractor()
    state = {
        "phase": 1,
        "log": [],
        "images": {},
        "camera": None,
        "quiet": None,
        "dragging": False,
        "release": None,
        "drag_renders": None,
    }

    def sparse_grid_mapper():  # the active representation exists once a render updated it
        return rep.GetClientSideObject().GetActiveRepresentation().GetMapper()

    def image():
        size, rgba = [0, 0], vtkUnsignedCharArray()
        sparse_grid_mapper().GetLastImage(size, rgba)
        return size, hashlib.sha256(bytes(memoryview(rgba))).hexdigest()

    def rendered(caller, event):
        try:
            mapper = sparse_grid_mapper()
            passes = mapper.GetNumberOfPassesDone() if builtin else None
            fraction = mapper.GetFractionDone() if builtin else None
            state["log"].append([state["phase"], passes, fraction, time.time()])
            if state["quiet"] is not None:
                interactor.DestroyTimer(state["quiet"])
                state["quiet"] = None
            if not state["dragging"]:
                state["quiet"] = interactor.CreateOneShotTimer(1000)
        except Exception:
            fail(4)

    def phase_done():
        phase = state["phase"]
        if builtin:
            state["images"][phase] = image()
        if phase == 1:
            # A mouse drag as ParaView's interactor helper sees it: an interactive render, the
            # button held for 1.5 s (nothing may render meanwhile), then released, which makes the
            # helper render once more (still).
            state["camera"] = [camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp()]
            state["phase"] = 2
            state["dragging"] = True
            interactor.InvokeEvent("StartInteractionEvent")
            camera.Azimuth(40)
            interactor.InvokeEvent("InteractionEvent")
            interactor.Render()
            state["release"] = interactor.CreateOneShotTimer(1500)
        elif phase == 2 and builtin:
            state["phase"] = 3
            rep.SparseGridRaysPerPass = 0
            position, focal, up = state["camera"]
            camera.SetPosition(position)
            camera.SetFocalPoint(focal)
            camera.SetViewUp(up)
            Render(view)
        else:
            finish(
                0, log=state["log"], images=state["images"], passes=6, ranks=ranks, drag_renders=state["drag_renders"]
            )

    @calldata_type(VTK_INT)
    def timer(caller, event, timer_id):
        try:
            if timer_id == state["watchdog"]:
                finish(3, log=state["log"][-20:], phase=state["phase"])
            if timer_id == state["quiet"]:
                state["quiet"] = None
                phase_done()
            if timer_id == state["release"]:
                state["dragging"] = False
                state["drag_renders"] = len([e for e in state["log"] if e[0] == 2])
                interactor.InvokeEvent("EndInteractionEvent")
        except Exception:
            fail(5)

    # Never leave a GUI behind (an event-loop timer: Python threads do not run while the GUI idles);
    # what happened so far goes to the test.
    state["watchdog"] = interactor.CreateOneShotTimer(60000)
    view.GetRenderWindow().AddObserver("EndEvent", rendered)
    interactor.AddObserver("TimerEvent", timer)
    Render(view)  # the first pass; the GUI renders the others
except Exception:
    fail(1)
