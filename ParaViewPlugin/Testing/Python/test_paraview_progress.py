"""Progress and the refinement delay in the ParaView GUI, built in and against two pvserver ranks."""

# ctest labels: paraview mpi
import json
import os
import subprocess

import numpy as np

from sgtesting.images import read_png
from sgtesting.paraview_gui import gui_env, gui_script, run_gui_script
from sgtesting.processes import MPI_ENV, pvserver

# One GUI session in three phases, each ending after a quiet second (the delay and a second in phase 3):
# 1. a still render with the default pass time: built in, the whole image in one pass, whose progress
#    events reach ParaView's progress handler, which feeds the status bar; client-server (server ranks
#    send none), passes of at most a second that the GUI renders, showing the fraction between them;
# 2. six passes of RaysPerPass rays, the GUI rendering the five after the first and showing the
#    fraction done between them (pqSparseGridRefinement's view-proxy progress events);
# 3. a drag that ends, a second drag soon after its still render (well within the refinement delay),
#    which cancels the passes, and its end, after which the passes resume no earlier than the delay.
# Built in, the mapper's fraction is read at every event; client-server, it lives on the server.
GUI_PROGRESS_SCRIPT = gui_script(
    "progress.json",
    """
import time

try:
    from paraview.simple import *
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_DOUBLE, VTK_INT
    import sparsegrid.SparseGridRepresentation  # typed access to the representation
    settings = GetSettingsProxy("SparseGridSettings")
    delay_property = settings.GetProperty("RefinementDelay")
    state = {"phase": 0, "log": [], "quiet": None, "timers": {}}
    state["settings"] = {"default": delay_property.GetDefaultValue(0),
                         "value": settings.RefinementDelay}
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
""",
)

DELAY_MS = 1500
TEXT = "Refining Sparse Grid Volume"


def settings_env(tmp_path, env):
    """The GUI's own settings (gui_env) with the refinement delay saved as a user's setting."""
    env = gui_env(tmp_path, env)
    user_settings = {"settings": {"SparseGridSettings": {"RefinementDelay": DELAY_MS}}}
    (tmp_path / "config" / "ParaView" / "ParaView-UserSettings.json").write_text(json.dumps(user_settings))
    return env


def run_gui(tmp_path, env, server=None):
    result, outcome = run_gui_script(
        tmp_path, GUI_PROGRESS_SCRIPT, "progress.json", settings_env(tmp_path, env), server, timeout=180
    )
    # A status bar repainted in the middle of a render breaks the view's OpenGL state, which VTK reports.
    assert "Error in cache state" not in result.stdout + result.stderr
    return outcome


def events(outcome, phase, kind):
    return [entry[2:] for entry in outcome["log"] if entry[0] == phase and entry[1] == kind]


def check_settings(outcome):
    # The Sparse Grid settings proxy exists, defaults to no delay, and holds the user's saved value.
    assert outcome["settings"] == {"default": 0, "value": DELAY_MS}


def check_still_render_progress(outcome, builtin):
    """Phase 1: what the status bar receives during one long render."""
    log = [entry[1:] for entry in outcome["log"] if entry[0] == 1]
    kinds = [entry[0] for entry in log]
    handler = events(outcome, 1, "handler")
    if not builtin:
        # Server ranks report no rays' progress: it would reach the GUI in the middle of its render.
        assert handler == [], log
        # Instead the GUI made the still render a sequence of passes of at most a second (the first
        # after a restart times a few rays) and showed the fraction done between them.
        bar = events(outcome, 1, "bar")
        shown = [fraction for fraction, _, _ in bar[:-1]]
        assert shown and shown == sorted(set(shown)) and 0.0 < shown[0] and shown[-1] < 1.0, log
        assert bar[-1][0] == -1.0
        return
    assert "bar" not in kinds  # the image was complete after the render: the GUI showed nothing
    assert handler, log
    percents = [percent for _, percent, _ in handler]
    assert {text for text, _, _ in handler} == {TEXT}
    assert percents == sorted(percents) and 0 <= percents[0] and percents[-1] < 100, percents
    # Reported between the render's start and end of progress.
    first, last = kinds.index("handler"), len(kinds) - 1 - kinds[::-1].index("handler")
    assert "StartEvent" in kinds[:first] and "EndEvent" in kinds[last:], kinds
    # The representation reports the mapper's fraction about every 1% of the rays, rising, below 1
    # while it renders; the handler passes some of them on, as whole percents.
    reported = events(outcome, 1, "representation")
    fractions = [fraction for fraction, _, _ in reported]
    assert [fraction for _, fraction, _ in reported] == fractions
    assert fractions == sorted(set(fractions)) and fractions[-1] < 1.0
    assert 90 <= len(fractions) <= 100, len(fractions)
    assert set(percents) <= {int(fraction * 100) for fraction in fractions}
    assert events(outcome, 1, "render")[-1][0] == 1.0


def check_pass_progress(outcome, builtin):
    """Phase 2: the bar between the passes the GUI renders."""
    bar = events(outcome, 2, "bar")
    shown = [fraction for fraction, _, _ in bar[:-1]]
    # Before each of the five passes the GUI renders, the fraction done so far; released at the end.
    assert len(shown) == 5 and shown == sorted(set(shown)) and 0.0 < shown[0] and shown[-1] < 1.0, bar
    assert bar[-1][0] == -1.0
    if builtin:
        assert [done for _, done, _ in bar[:-1]] == shown  # the mapper's fraction
        assert bar[-1][1] == 1.0  # released once the image is complete
        renders = [done for done, _ in events(outcome, 2, "render")]
        assert shown == renders[:-1] and renders[-1] == 1.0


def check_delay(outcome, builtin):
    """Phase 3: no refinement pass starts before the delay after an interaction's end has passed."""
    starts = [when for (when,) in events(outcome, 3, "start")]
    ends = [when for (when,) in events(outcome, 3, "end")]
    bar = events(outcome, 3, "bar")
    shown = [when for fraction, _, when in bar if fraction >= 0]
    # The second drag began within the delay of the first one's end: nothing refined in between.
    assert len(starts) == len(ends) == 2 and starts[1] - ends[0] < DELAY_MS / 1000
    assert not [when for when in shown if ends[0] <= when < starts[1]], bar
    # After the second end the passes resumed, none before the delay, and completed.
    assert shown and min(shown) - ends[1] >= DELAY_MS / 1000, (ends, bar)
    assert bar[-1][0] == -1.0
    if builtin:
        assert bar[-1][1] == 1.0


def check_refining_percents(outcome, builtin):
    # Built in, every progress of the rays lies strictly between 0 and 100%: the pipeline's own 0 and 1
    # of an update are not refinement. Client-server, the server reports none.
    percents = [entry[3] for entry in outcome["log"] if entry[1] == "handler" and entry[2] == TEXT]
    assert all(0 < percent < 100 for percent in percents) and bool(percents) == builtin, percents


def check_all(outcome, builtin):
    check_settings(outcome)
    check_refining_percents(outcome, builtin)
    check_still_render_progress(outcome, builtin)
    check_pass_progress(outcome, builtin)
    check_delay(outcome, builtin)


def test_gui_shows_refinement_progress_and_honours_the_delay(tmp_path):
    outcome = run_gui(tmp_path, os.environ)
    assert outcome["ranks"] == 1
    check_all(outcome, builtin=True)


def test_gui_shows_refinement_progress_and_honours_the_delay_in_client_server_mode(tmp_path):
    with pvserver(2, MPI_ENV) as (port, _):
        outcome = run_gui(tmp_path, MPI_ENV, f"cs://localhost:{port}")
    assert outcome["ranks"] == 2
    check_all(outcome, builtin=False)


# Edit > Settings > Sparse Grid, played by ParaView's own GUI test player: the tab and its Refinement Delay
# field exist (a missing widget fails the playback), and OK saves the value with the user's settings.
SETTINGS_PLAYBACK = """<?xml version="1.0" ?>
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_Edit" command="activate" arguments="actionEditSettings" />
  <pqevent object="pqClientMainWindow/ApplicationSettings/tabBar" command="set_tab_with_text"
           arguments="Sparse Grid" />
  <pqevent object="{settings}/ProxyWidget/RefinementDelay/IntRangeWidget/LineEdit" command="set_string"
           arguments="250" />
  <pqevent object="pqClientMainWindow/ApplicationSettings/buttonBox/1QPushButton2" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/ApplicationSettings/buttonBox/1QPushButton0" command="activate" arguments="" />
</pqevents>
""".replace(
    "{settings}",
    "pqClientMainWindow/ApplicationSettings/stackedWidget/ScrollAreaSparseGridSettings/qt_scrollarea_viewport/Container",
)


def test_the_refinement_delay_is_set_in_the_settings_dialog_and_saved(tmp_path):
    playback = tmp_path / "settings.xml"
    playback.write_text(SETTINGS_PLAYBACK)
    env = settings_env(tmp_path, os.environ)
    result = subprocess.run(
        ["paraview", f"--test-script={playback}", "--exit"], capture_output=True, text=True, timeout=120, env=env
    )
    assert result.returncode == 0, result.stdout + result.stderr
    saved = json.loads((tmp_path / "config" / "ParaView" / "ParaView-UserSettings.json").read_text())
    assert saved["settings"]["SparseGridSettings"] == {"RefinementDelay": 250}


# Client-server, a still render is one pass of about a second; a screenshot still takes the whole
# image. The script grabs the client's window after a still render (the image so far), saves a
# screenshot at once, and another once the GUI has had time to refine.
SCREENSHOT_SCRIPT = gui_script(
    "screenshot.json",
    """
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
""",
)


def test_a_screenshot_in_client_server_mode_takes_the_whole_image(tmp_path):
    with pvserver(2, MPI_ENV) as (port, _):
        run_gui_script(
            tmp_path, SCREENSHOT_SCRIPT, "screenshot.json", gui_env(tmp_path, MPI_ENV), f"cs://localhost:{port}"
        )
    first, later, partial = (read_png(tmp_path / f"{name}.png") for name in ("first", "later", "pass"))
    assert not np.array_equal(partial, first)  # the still render left the image incomplete
    assert np.array_equal(first, later)  # the screenshot completed it: refining added nothing
    assert first.std() > 5
