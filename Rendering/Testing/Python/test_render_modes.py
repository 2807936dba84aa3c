"""The one table of render modes (sgRayCaster.h's RenderModeTable) as every interface sees it: the
core's render, the mapper's names, constants and PrintSelf, sparsegrid.rendering.Scene and the
scripts' --mode take exactly its names, in its order, and refuse another name listing them all."""

# ctest labels: rendering
import pytest

import sparsegrid
from sgtesting.rendering import camera_matrix
from sgtesting.vtk_errors import VTKErrors
from sparsegrid import RENDER_MODE_LABELS, RENDER_MODES, cli
from sparsegrid.rendering import Scene

Mapper = sparsegrid.vtkSparseGridRayCastMapper
# The mapper's VTK-style constants, in the order the core's enum has them.
CONSTANTS = ("EMISSION_ABSORPTION", "XRAY", "MAXIMUM_INTENSITY", "ISO_SURFACES", "SLICE")


def assert_lists_every_mode(message):
    for name in RENDER_MODES:
        assert name in message, message


def test_the_table_holds_distinct_names_and_labels_in_the_constants_order():
    assert isinstance(RENDER_MODES, tuple) and isinstance(RENDER_MODE_LABELS, tuple)
    assert len(RENDER_MODES) == len(RENDER_MODE_LABELS) == len(set(RENDER_MODES)) == len(set(RENDER_MODE_LABELS))
    assert [getattr(Mapper, name) for name in CONSTANTS] == list(range(len(RENDER_MODES)))
    assert "RENDER_MODES" in sparsegrid.__all__ and "RENDER_MODE_LABELS" in sparsegrid.__all__


@pytest.mark.parametrize("index, name", enumerate(RENDER_MODES))
def test_every_name_round_trips_through_the_mapper(index, name):
    mapper = Mapper()
    mapper.SetRenderMode(len(RENDER_MODES) - 1 - index)  # away from the mode under test
    assert mapper.SetRenderModeByName(name)
    assert mapper.GetRenderMode() == index
    assert f"RenderMode: {name}\n" in str(mapper)  # PrintSelf names it from the table
    mapper.SetRenderMode(index)
    assert f"RenderMode: {name}\n" in str(mapper)


@pytest.mark.parametrize("name", RENDER_MODES)
def test_every_name_renders_in_the_core_and_parses_on_the_command_line(name):
    grid = sparsegrid.scene("marschner-lobb", 3)
    surfaces = [(0.5, (1.0, 1.0, 1.0), 1.0)]  # iso needs one; the other modes ignore it
    rgba, _, _ = sparsegrid.render(grid, camera_matrix(8, 6), 8, 6, mode=name, iso=surfaces)
    assert rgba.shape == (6, 8, 4)
    assert cli.parse(["--mode", name]).mode == name


def test_an_unknown_name_is_refused_listing_every_mode(capsys):
    grid = sparsegrid.scene("marschner-lobb", 3)
    with pytest.raises(ValueError, match="unknown render mode 'volume'") as error:
        sparsegrid.render(grid, camera_matrix(8, 6), 8, 6, mode="volume")
    assert_lists_every_mode(str(error.value))

    mapper = Mapper()
    mapper.SetRenderModeByName("mip")
    errors = VTKErrors(mapper)
    assert not mapper.SetRenderModeByName("volume")
    assert mapper.GetRenderMode() == RENDER_MODES.index("mip")  # unchanged
    assert "unknown render mode 'volume'" in errors.text()
    assert_lists_every_mode(errors.text())

    with pytest.raises(ValueError, match="unknown mode 'volume'") as error:
        Scene(None, None, mode="volume")
    assert_lists_every_mode(str(error.value))

    with pytest.raises(SystemExit) as status:
        cli.parse(["--mode", "volume"])
    assert status.value.code == 2
    assert_lists_every_mode(capsys.readouterr().err)
