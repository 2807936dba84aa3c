"""The stock representations that would expand a sparse grid image are refused with a message."""

# ctest labels: paraview large
import pathlib
import re
import subprocess

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.processes import MPI_ENV

SCRIPTS = pathlib.Path(__file__).parent / "scripts"

EXPANDING = [
    "Surface",
    "Surface With Edges",
    "Points",
    "Wireframe",
    "Feature Edges",
    "Volume",
    "Slice",
    "3D Glyphs",
    "Point Gaussian",
]


def test_expanding_representations_are_refused_on_a_level_20_grid(tmp_path):
    """A level-20 grid's full grid would hold (2^20 + 1)^3 = 1.2e18 points. Choosing any stock type
    that reads the image's points reports why in the output messages, shows the Outline instead
    and allocates nothing: the process stays within twice the coefficients (1.6 GB) it must hold
    (the source's hierarchization needs a second copy)."""
    result = subprocess.run(
        ["pvpython", str(SCRIPTS / "expanding.py"), str(tmp_path)] + EXPANDING,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=300,
        env=MPI_ENV,
    )
    output = result.stdout
    assert result.returncode == 0, output
    shown = next(line for line in output.splitlines() if line.startswith("SHOWN"))
    assert shown == "SHOWN SparseGridImageRepresentation 'Sparse Grid Volume' Outline|Sparse Grid Volume"
    # Nothing is reported before a type is asked for; each refused type is reported once.
    assert "ERR" not in re.split(r"^SET .*$", output, flags=re.M)[0]
    parts = re.split(r"^SET .*$", output, flags=re.M)[1:]
    assert len(parts) == len(EXPANDING)
    for name, part in zip(EXPANDING, parts):
        assert part.count("ERR") == 1, part
        assert (
            f"The '{name}' representation would expand the level-20 sparse grid image to its equivalent "
            "full grid of 1.15292e+18 points; refused, the Outline is shown instead." in part
        ), part
        assert "Sparse Grid Volume's Slice mode" in part and "Sparse Grid Slice filter" in part
    outline = read_png(tmp_path / "Outline.png")
    assert outline[:, :3].std() > 5  # the outline is drawn
    for name in EXPANDING:
        assert np.array_equal(read_png(tmp_path / f"{name.replace(' ', '_')}.png"), outline), name
    rss = int(output.split("RSS ")[1].split()[0])
    coefficients = 8 * sparsegrid.point_count(20, False)
    assert rss < 2 * coefficients + 600e6, f"peak {rss / 1e9:.2f} GB"
