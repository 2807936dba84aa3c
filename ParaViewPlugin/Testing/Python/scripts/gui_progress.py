"""Progress and the refinement delay in the GUI (test_paraview_progress.py): one session in three
phases, each ending after a quiet second (the delay and a second in phase 3):
1. a still render with the default pass time: built in, the whole image in one pass, whose progress
   events reach ParaView's progress handler, which feeds the status bar; client-server (server ranks
   send none), passes of at most a second that the GUI renders, showing the fraction between them;
2. six passes of RaysPerPass rays, the GUI rendering the five after the first and showing the
   fraction done between them (pqSparseGridRefinement's view-proxy progress events);
3. a drag that ends, a second drag soon after its still render (well within the refinement delay),
   which cancels the passes, and its end, after which the passes resume no earlier than the delay.
Built in, the mapper's fraction is read at every event; client-server, it lives on the server.
Writes $SPARSEGRID_GUI_OUT/progress.json.

    SPARSEGRID_GUI_OUT=FOLDER paraview --script=gui_progress.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import os
import time
import traceback

# The GUI's own helpers (as in every GUI script of these tests): `out` is $SPARSEGRID_GUI_OUT, `builtin`
# says there is no server ($SPARSEGRID_GUI_SERVER), fail(code) writes the traceback to error.txt (the GUI
# shows it in a window of its own otherwise), finish(code, **result) writes the result to
# progress.json; both end the GUI, which would otherwise wait for its user.
out = os.environ["SPARSEGRID_GUI_OUT"]
builtin = os.environ.get("SPARSEGRID_GUI_SERVER") is None


def fail(code):
    with open(os.path.join(out, "error.txt"), "w") as f:
        f.write(traceback.format_exc())
    os._exit(code)


def finish(code, **result):
    with open(os.path.join(out, "progress.json"), "w") as f:
        json.dump(result, f)
    os._exit(code)


try:
    from paraview.simple import *
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_DOUBLE, VTK_INT
    import sparsegrid.SparseGridRepresentation  # noqa: F401  (typed access to the representation)

    settings = GetSettingsProxy("SparseGridSettings")
    delay_property = settings.GetProperty("RefinementDelay")
    state = {"phase": 0, "log": [], "quiet": None, "timers": {}}
    state["settings"] = {"default": delay_property.GetDefaultValue(0), "value": settings.RefinementDelay}
    src = SparseGridSource(Scene="galaxy", Level=7)
    view = GetActiveViewOrCreate("RenderView")
    rep = Show(src, view)
    rep.SetRepresentationType("Sparse Grid Volume")
    rep.ScalarOpacityUnitDistance = 0.05
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    width, height = 320, 240
    view.ViewSize = [width, height]
    view.OrientationAxesVisibility = 0
    ResetCamera(view)
    camera = view.GetActiveCamera()
    interactor = view.GetInteractor()

    def volume():  # the active representation exists once a render updated it
        return rep.GetClientSideObject().GetActiveRepresentation()

    def fraction_done():
        return volume().GetFractionDone() if builtin else None

    def log(kind, *values):
        state["log"].append([state["phase"], kind, *values, time.time()])

    handler = servermanager.ActiveConnection.Session.GetProgressHandler()

    def handler_event(caller, event):
        try:
            if event == "ProgressEvent":
                log("handler", caller.GetLastProgressText(), caller.GetLastProgress())
            else:
                log(event)
        except Exception:
            fail(4)

    for event in ("StartEvent", "ProgressEvent", "EndEvent"):
        handler.AddObserver(event, handler_event)

    @calldata_type(VTK_DOUBLE)
    def bar_event(caller, event, fraction):
        try:
            log("bar", fraction, fraction_done())
        except Exception:
            fail(4)

    view.SMProxy.AddObserver("ProgressEvent", bar_event)

    @calldata_type(VTK_DOUBLE)
    def representation_event(caller, event, fraction):
        log("representation", fraction, fraction_done())

    def rendered(caller, event):
        try:
            log("render", fraction_done())
            quiet_later()
            if state.pop("drag_again", False):  # the still render after the first drag
                after(100, drag_and_release)
        except Exception:
            fail(4)

    def quiet_later():
        if state["quiet"] is not None:
            interactor.DestroyTimer(state["quiet"])
        # In phase 3 the passes wait for the delay: quiet means a second more than that.
        wait = 1000 + (settings.RefinementDelay if state["phase"] == 3 else 0)
        state["quiet"] = interactor.CreateOneShotTimer(wait)

    def after(milliseconds, action):
        state["timers"][interactor.CreateOneShotTimer(milliseconds)] = action

    def drag():  # as ParaView's interactor helper sees a mouse drag: start, a move, a render
        log("start")
        interactor.InvokeEvent("StartInteractionEvent")
        camera.Azimuth(30)
        interactor.InvokeEvent("InteractionEvent")
        interactor.Render()

    def release():  # the helper renders once more (still), then the refinement delay runs
        log("end")
        interactor.InvokeEvent("EndInteractionEvent")

    def drag_and_release():
        drag()
        after(200, release)

    def release_and_drag_again():  # the second drag starts soon after the first one's still render
        state["drag_again"] = True
        release()

    def phase_done():
        state["quiet"] = None
        state["phase"] += 1
        if state["phase"] == 1:
            if builtin:
                volume().AddObserver("ProgressEvent", representation_event)
            if not builtin:
                # Client-server the still render comes in passes of a second: make the image take
                # several, so that ParaView's own renders after the camera change cannot finish it.
                rep.SparseGridEvaluation = "Direct"  # slower than the incremental walk
                rep.SparseGridSampleDistance = 0.002
            camera.Azimuth(10)  # restarts the complete image the GUI rendered on Show
            Render(view)  # the whole image in one still render (built in)
        elif state["phase"] == 2:
            rep.SparseGridEvaluation = "Automatic"  # fast again for the drags of phase 3
            rep.SparseGridSampleDistance = 0.0
            rep.SparseGridRaysPerPass = width * height // (6 * ranks)  # six passes
            camera.Azimuth(20)
            Render(view)  # the first pass; the GUI renders the others
        elif state["phase"] == 3:
            drag()
            after(200, release_and_drag_again)
        else:
            finish(0, log=state["log"], ranks=ranks, settings=state["settings"])

    @calldata_type(VTK_INT)
    def timer(caller, event, timer_id):
        try:
            if timer_id == state["watchdog"]:
                finish(3, log=state["log"][-40:], phase=state["phase"])
            elif timer_id == state["quiet"]:
                phase_done()
            elif timer_id in state["timers"]:
                state["timers"].pop(timer_id)()
        except Exception:
            fail(5)

    # Never leave a GUI behind (an event-loop timer: Python threads do not run while the GUI idles).
    state["watchdog"] = interactor.CreateOneShotTimer(90000)
    view.GetRenderWindow().AddObserver("EndEvent", rendered)
    interactor.AddObserver("TimerEvent", timer)
    # Phase 1 starts after a quiet second: a server rank forwards at most one progress event a second.
    quiet_later()
except Exception:
    fail(1)
