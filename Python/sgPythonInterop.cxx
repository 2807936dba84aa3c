// sparsegrid._core: SG++ and Tasmanian files and in-memory grids (see sparsegrid/interop.py).
#include "sgSGpp.h"
#include "sgTasmanian.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace sparsegrid;

void BindInterop(py::module_& m)
{
  m.def(
    "read_sgpp",
    [](const std::string& gridPath, const std::string& surplusPath, const std::string& name)
    {
      py::gil_scoped_release release;
      return ReadSGpp(gridPath, surplusPath, name);
    },
    py::arg("grid_path"), py::arg("surplus_path"), py::arg("name") = "value",
    "An SG++ grid file (Grid.serialize()) and its surplus file (DataVector.toFile) as a grid.");
  m.def(
    "from_sgpp_text",
    [](const std::string& gridText,
      const py::array_t<double, py::array::c_style | py::array::forcecast>& surpluses,
      const std::string& name)
    {
      if (surpluses.ndim() != 1)
        throw py::value_error("SG++ surpluses must be a 1D array");
      std::vector<double> alpha(surpluses.data(), surpluses.data() + surpluses.shape(0));
      py::gil_scoped_release release;
      return FromSGpp(gridText, alpha, name, "SG++ grid: ");
    },
    py::arg("grid_text"), py::arg("surpluses"), py::arg("name") = "value",
    "An SG++ grid from its serialization and surpluses (in its point order).");
  m.def("sgpp_surplus_path", &DefaultSurplusPath, py::arg("grid_path"),
    "The surplus file that goes with an SG++ grid file: its extension replaced by .alpha.");
  m.def("sgpp_grid_text", &SGppGridText, py::arg("grid"), py::call_guard<py::gil_scoped_release>(),
    "The grid as SG++'s Grid.serialize() text.");
  m.def(
    "write_sgpp",
    [](const SparseGrid& grid, const std::string& gridPath, const std::string& surplusPath)
    {
      py::gil_scoped_release release;
      WriteSGpp(grid, gridPath, surplusPath);
    },
    py::arg("grid"), py::arg("grid_path"), py::arg("surplus_path"),
    "Writes an SG++ grid file and surplus file (each atomically).");
  m.def(
    "read_tasmanian",
    [](const std::string& path, const std::string& name)
    {
      py::gil_scoped_release release;
      return ReadTasmanian(path, name);
    },
    py::arg("path"), py::arg("name") = "value",
    "A Tasmanian local polynomial grid file (ASCII or binary) as a grid.");
  m.def(
    "write_tasmanian",
    [](const SparseGrid& grid, const std::string& path, bool binary)
    {
      py::gil_scoped_release release;
      WriteTasmanian(grid, path, binary);
    },
    py::arg("grid"), py::arg("path"), py::arg("binary") = false,
    "Writes the grid as a Tasmanian file (atomically).");
}
