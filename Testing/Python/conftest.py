"""Shared helpers for the pytest suite."""
import os

import numpy as np
import pytest


def smooth_bump(p):
    """SPEC §5 test function: prod 4 x (1 - x) * exp(x1 x2 + x3), zero on the unit cube's boundary."""
    return np.prod(4.0 * p * (1.0 - p), axis=1) * np.exp(p[:, 0] * p[:, 1] + p[:, 2])


def wavy(p):
    """A field that does not vanish on the boundary."""
    return 1.0 + np.sin(3.0 * p[:, 0]) * np.cos(2.0 * p[:, 1]) + 0.5 * p[:, 2] ** 2


def ridge(p):
    """Anisotropic, oscillating, zero on the boundary."""
    return np.sin(np.pi * p[:, 0]) * np.sin(2 * np.pi * p[:, 1]) ** 2 * p[:, 2] * (1 - p[:, 2]) * 4


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


# Open MPI refuses to run as root without these (CI runs as root); oversubscribe: more ranks than cores.
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")

def show_galaxy_script(level, size):
    """Lines of a paraview.simple script: the galaxy scene of `level` in a new render view of `size`,
    shown as a Sparse Grid Volume with the "sparsegrid" colour map and opacity (names src, view, rep)."""
    return f"""
src = SparseGridSource(Scene="galaxy", Level={level})
view = CreateView("RenderView")
view.ViewSize = [{size[0]}, {size[1]}]
rep = Show(src, view)
rep.SetRepresentationType("Sparse Grid Volume")
rep.LookupTable = GetColorTransferFunction("sparsegrid")
rep.ScalarOpacityFunction = GetOpacityTransferFunction("sparsegrid")
"""


def shared_data(name):
    """Path of a real volume in the project's shared data (../shared/data beside the checkout)."""
    import os
    root = os.environ.get("SPARSEGRID_SHARED_DATA") or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data")
    path = os.path.join(root, name)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path} is missing: the shared data sits beside the checkout "
                                "(or set SPARSEGRID_SHARED_DATA)")
    return path


class VTKErrors:
    """Collects the error messages an algorithm reports while it updates."""

    def __init__(self, *algorithms):
        from vtkmodules.util.misc import calldata_type
        from vtkmodules.util.vtkConstants import VTK_STRING

        self.messages = []

        @calldata_type(VTK_STRING)
        def collect(_obj, _event, message):
            self.messages.append(message)

        self._callback = collect
        for algorithm in algorithms:
            algorithm.AddObserver("ErrorEvent", collect)
            algorithm.GetExecutive().AddObserver("ErrorEvent", collect)

    def text(self):
        return "\n".join(self.messages)
