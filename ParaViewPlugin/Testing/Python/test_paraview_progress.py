"""Progress and the refinement delay in the ParaView GUI, built in and against two pvserver ranks."""

# ctest labels: paraview mpi
import json
import os
import pathlib
import subprocess

import numpy as np

from sgtesting.images import read_png
from sgtesting.paraview_gui import gui_env, run_gui_script
from sgtesting.processes import MPI_ENV, pvserver

SCRIPTS = pathlib.Path(__file__).parent / "scripts"

# One GUI session (scripts/gui_progress.py) in three phases: a still render, six passes the GUI
# renders, and two drags within the refinement delay.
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
        tmp_path, SCRIPTS / "gui_progress.py", "progress.json", settings_env(tmp_path, env), server, timeout=180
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
# image (scripts/gui_screenshot.py).


def test_a_screenshot_in_client_server_mode_takes_the_whole_image(tmp_path):
    with pvserver(2, MPI_ENV) as (port, _):
        run_gui_script(
            tmp_path,
            SCRIPTS / "gui_screenshot.py",
            "screenshot.json",
            gui_env(tmp_path, MPI_ENV),
            f"cs://localhost:{port}",
        )
    first, later, partial = (read_png(tmp_path / f"{name}.png") for name in ("first", "later", "pass"))
    assert not np.array_equal(partial, first)  # the still render left the image incomplete
    assert np.array_equal(first, later)  # the screenshot completed it: refining added nothing
    assert first.std() > 5
