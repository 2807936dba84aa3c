"""vtkSparseGridRayCastMapper's progress events: a pass without a time limit (or allowed more than a
second) reports the fraction done about every 1% of the image's rays, from the thread that called
Render(); a short pass reports nothing; the steps change no pixel."""

# ctest labels: rendering
import math
import threading

import numpy as np
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_DOUBLE

from sgtesting.rendering import last_image, scene_source
from sparsegrid.rendering import Scene

SIZE = (160, 120)


def galaxy_scene():
    source = scene_source("galaxy", 5)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), SIZE, "dvr")
    scene.source = source  # keeps the pipeline alive
    return scene


def observe_progress(mapper):
    reported = []

    @calldata_type(VTK_DOUBLE)
    def progress(caller, event, fraction):
        if 0.0 < fraction < 1.0:  # the pipeline reports 0 and 1 around the mapper's own update
            reported.append((fraction, caller.GetFractionDone(), threading.get_ident()))

    mapper.AddObserver("ProgressEvent", progress)
    return reported


def test_a_pass_without_a_time_limit_reports_every_percent_from_the_calling_thread():
    scene = galaxy_scene()
    scene.mapper.SetPassTime(-1.0)  # the whole image in one pass
    reported = observe_progress(scene.mapper)
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == 1.0
    # One process: a slot is a ray; steps of a hundredth of them, reported after each step but the last.
    rays = SIZE[0] * SIZE[1]
    step = rays // 100
    expected = [k * step / rays for k in range(1, math.ceil(rays / step))]
    assert [fraction for fraction, _, _ in reported] == expected
    assert all(fraction == done for fraction, done, _ in reported)  # the mapper's fraction at the time
    assert {thread for _, _, thread in reported} == {threading.get_ident()}


def test_short_passes_report_nothing_and_the_steps_change_no_pixel():
    stepped = galaxy_scene()
    stepped.mapper.SetPassTime(-1.0)
    stepped.window.Render()
    short = galaxy_scene()
    short.mapper.SetPassTime(0.01)  # interactive-length passes
    reported = observe_progress(short.mapper)
    short.window.Render()
    while short.mapper.IsRefining():
        short.window.Render()
    assert reported == []
    assert np.array_equal(last_image(stepped.mapper, *SIZE), last_image(short.mapper, *SIZE))
