"""sparsegrid.look: the default look that sgrender.py, pvsgrender.py and the tests share."""

# ctest labels: rendering
import numpy as np
import pytest

from sparsegrid import look


def test_levels_are_the_range_and_the_median():
    assert look.value_levels([3.0, 0.0, 0.0, 1.0, 2.0]) == (0.0, 3.0, 1.0)
    # A constant field gets a unit range; a median at the maximum starts opacity at the minimum.
    assert look.value_levels([2.0, 2.0]) == (2.0, 3.0, 2.0)
    assert look.value_levels([0.0, 5.0, 5.0]) == (0.0, 5.0, 0.0)


def test_galaxy_scene_starts_opacity_near_zero():
    import sparsegrid

    values = sparsegrid.scene("galaxy", 6).nodal_values()
    lo, hi, start = look.value_levels(values)
    assert lo == values.min() and hi == values.max()
    assert (values <= start).mean() >= 0.5 and (values < start).mean() <= 0.5


def test_colour_points_spread_the_map_over_start_to_max():
    points = look.color_points(1.0, 3.0, "inferno")
    assert [p[0] for p in points] == [1.0 + 2.0 * t for t, _ in look.COLORMAPS["inferno"]]
    assert [p[1:] for p in points] == [rgb for _, rgb in look.COLORMAPS["inferno"]]
    assert look.color_at(1.0, points) == points[0][1:]
    assert look.color_at(99.0, points) == points[-1][1:]  # clamped
    # Halfway between the first two control points: their mean, channel by channel.
    middle = look.color_at((points[0][0] + points[1][0]) / 2, points)
    assert np.allclose(middle, np.add(points[0][1:], points[1][1:]) / 2)
    with pytest.raises(ValueError, match="unknown colour map 'jet'"):
        look.color_points(0.0, 1.0, "jet")


def test_opacity_and_iso_surfaces():
    assert look.opacity_points(-1.0, 3.0, 0.5) == [(-1.0, 0.0), (0.5, 0.0), (3.0, look.MAX_OPACITY)]
    default = look.iso_surfaces(0.0, 10.0, 2.0, "cool-to-warm")
    assert [(s[0], s[4]) for s in default] == [(3.0, 0.35), (6.0, 1.0)]
    given = look.iso_surfaces(0.0, 10.0, 2.0, "cool-to-warm", [(5.0, 0.5)])
    assert given == [(5.0, 0.87, 0.87, 0.87, 0.5)]  # the map's middle, over the whole range
