"""Regression images compared with baselines.

A test file's baselines are in the Data/Baseline folder beside its own folder,
<Module>/Testing/Data/Baseline/, named after the test file: <test file stem>_<image name>.png.
Rendering/Testing/Python/test_rendering.py's image "galaxy_dvr" is
Rendering/Testing/Data/Baseline/test_rendering_galaxy_dvr.png. (Test*.png there belong to the C++
regression tests, named after them.)

With SPARSEGRID_UPDATE_BASELINES=1 a comparison writes the baseline from the image instead and
fails the test, naming the file: a baseline compared with itself proves nothing, and a skip would
still let ctest count the file as passed. The failure ends the test, so each test compares one
image (a second one would never be written).
"""

import os
import pathlib

import numpy as np
import pytest


class Baselines:
    """The baselines of one test file; failures leave VTK's difference image in `work_dir`."""

    def __init__(self, test_file, work_dir):
        test_file = pathlib.Path(test_file)
        self.folder = test_file.parent.parent / "Data" / "Baseline"
        self.prefix = test_file.stem
        self.work_dir = work_dir

    def path(self, name):
        return self.folder / f"{self.prefix}_{name}.png"

    def assert_window_matches(self, window, name, threshold=10.0):
        """The render window's back buffer as it is (no render) against the baseline `name`."""
        from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

        grab = vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.ReadFrontBufferOff()
        grab.ShouldRerenderOff()
        grab.Update()
        self._assert_matches(grab, name, threshold)

    def assert_png_matches(self, png, name, threshold=10.0):
        """A PNG file against the baseline `name`."""
        from vtkmodules.vtkIOImage import vtkPNGReader

        reader = vtkPNGReader()
        reader.SetFileName(str(png))
        reader.Update()
        self._assert_matches(reader, name, threshold)

    def _assert_matches(self, image_source, name, threshold):
        """VTK's regression test (it writes the difference image) and, because VTK 9.2's comparison
        ignores per-channel differences up to 105, a strict one: at most 0.5 % of the pixels may
        differ by more than 2 levels (rounding of another CPU's arithmetic), none by more than 64."""
        from vtkmodules.util import numpy_support
        from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
        from vtkmodules.vtkTestingRendering import vtkTesting

        baseline = self.path(name)
        if os.environ.get("SPARSEGRID_UPDATE_BASELINES") == "1":
            writer = vtkPNGWriter()
            writer.SetInputConnection(image_source.GetOutputPort())
            writer.SetFileName(str(baseline))
            writer.Write()
            pytest.fail(f"baseline written: {baseline}; rerun without SPARSEGRID_UPDATE_BASELINES")
        assert baseline.exists(), f"missing baseline {baseline}"
        testing = vtkTesting()
        for argument in ("-V", str(baseline), "-T", str(self.work_dir)):
            testing.AddArgument(argument)
        assert testing.RegressionTest(image_source, threshold) == vtkTesting.PASSED, (
            f"{name} differs from its baseline {baseline}"
        )
        reader = vtkPNGReader()
        reader.SetFileName(str(baseline))
        reader.Update()
        image_source.Update()
        arrays = []
        for image in (image_source.GetOutput(), reader.GetOutput()):
            values = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).astype(int)
            arrays.append(values.reshape(values.shape[0], -1)[:, :3])
        assert arrays[0].shape == arrays[1].shape, f"{name}: size differs from its baseline"
        difference = np.abs(arrays[0] - arrays[1]).max(axis=1)
        assert (difference > 2).mean() <= 0.005 and difference.max() <= 64, (
            f"{name}: {(difference > 2).mean():.2%} of the pixels differ by more than 2, the most by {difference.max()}"
        )
