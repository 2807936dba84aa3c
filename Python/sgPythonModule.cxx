// sparsegrid._core: the numeric core for Python. Heavy work runs without the GIL.
#include "sgEvaluator.h"
#include "sgFormat.h"
#include "sgMemory.h"
#include "sgScenes.h"
#include "sgSparseGrid.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <sstream>

namespace py = pybind11;
using namespace sparsegrid;

namespace
{
using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;
using BoundsPairs = std::array<std::array<double, 2>, 3>;

Bounds ToBounds(const BoundsPairs& pairs)
{
  return { pairs[0][0], pairs[0][1], pairs[1][0], pairs[1][1], pairs[2][0], pairs[2][1] };
}

BoundsPairs ToPairs(const Bounds& b)
{
  return { { { b[0], b[1] }, { b[2], b[3] }, { b[4], b[5] } } };
}

/// Number of points in an (N, 3) array; anything else is a ValueError.
std::int64_t CheckPoints(const Points& points)
{
  if (points.ndim() != 2 || points.shape(1) != 3)
  {
    std::ostringstream message;
    message << "points must be an (N, 3) array, got shape (";
    for (py::ssize_t d = 0; d < points.ndim(); ++d)
      message << (d ? ", " : "") << points.shape(d);
    message << ")";
    throw py::value_error(message.str());
  }
  return points.shape(0);
}

/// A numpy view of `count` doubles that keeps `owner` alive.
py::array_t<double> View(
  std::shared_ptr<double> owner, double* data, std::vector<py::ssize_t> shape)
{
  auto* keep = new std::shared_ptr<double>(std::move(owner));
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<double>*>(p); });
  return py::array_t<double>(shape, data, base);
}

py::array_t<double> Evaluate(const SparseGrid& grid, const Points& points, double eps, int threads)
{
  const std::int64_t count = CheckPoints(points);
  py::array_t<double> values(count);
  const double* xyz = points.data();
  double* out = values.mutable_data();
  {
    py::gil_scoped_release release;
    Evaluator(grid, eps, threads).Evaluate(xyz, count, out);
  }
  return values;
}

py::array_t<double> Gradient(const SparseGrid& grid, const Points& points, double eps, int threads)
{
  const std::int64_t count = CheckPoints(points);
  py::array_t<double> gradients({ static_cast<py::ssize_t>(count), py::ssize_t(3) });
  const double* xyz = points.data();
  double* out = gradients.mutable_data();
  {
    py::gil_scoped_release release;
    Evaluator(grid, eps, threads).Gradient(xyz, count, out);
  }
  return gradients;
}

py::array_t<double> WorldPoints(const SparseGrid& grid)
{
  const std::int64_t count = grid.GetNumberOfPoints();
  RequireMemory(24.0 * static_cast<double>(count), "the node coordinates");
  py::array_t<double> xyz({ static_cast<py::ssize_t>(count), py::ssize_t(3) });
  double* out = xyz.mutable_data();
  {
    py::gil_scoped_release release;
    grid.WorldPoints(0, count, out);
  }
  return xyz;
}

SparseGrid FromFunction(int level, py::function f, const BoundsPairs& bounds, bool boundary,
  const std::string& name, int threads, std::int64_t chunk)
{
  auto call = [&f](const double* xyz, std::int64_t count, double* values)
  {
    py::gil_scoped_acquire acquire;
    py::array_t<double> points({ static_cast<py::ssize_t>(count), py::ssize_t(3) });
    std::copy(xyz, xyz + 3 * count, points.mutable_data());
    py::object result = f(points);
    auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
    if (!array || array.ndim() != 1 || array.shape(0) != count)
    {
      throw py::value_error(
        "f must map an (N, 3) array to N values; for N = " + std::to_string(count) +
        " it returned " + std::string(py::str(result.attr("__repr__")())).substr(0, 80));
    }
    std::copy(array.data(), array.data() + count, values);
  };
  py::gil_scoped_release release;
  return SparseGrid::FromFunction(level, call, ToBounds(bounds), boundary, name, threads, chunk);
}

SparseGrid FromNodalValues(int level,
  const py::array_t<double, py::array::c_style | py::array::forcecast>& values,
  const BoundsPairs& bounds, bool boundary, const std::string& name, int threads)
{
  if (values.ndim() != 1)
  {
    throw py::value_error("nodal values must be a 1D array");
  }
  std::vector<double> copy(values.data(), values.data() + values.shape(0));
  py::gil_scoped_release release;
  return SparseGrid::FromNodalValues(level, copy, ToBounds(bounds), boundary, name, threads);
}
} // namespace

void BindRendering(py::module_& m);
void BindInterop(py::module_& m);
void BindLook(py::module_& m);

PYBIND11_MODULE(_core, m)
{
  BindRendering(m);
  m.doc() = "Regular 3D sparse grids of piecewise linear hats: construction, hierarchization, "
            "evaluation, file I/O.";
  static py::exception<FormatError> formatError(m, "FormatError", PyExc_ValueError);
  py::register_exception_translator(
    [](std::exception_ptr p)
    {
      try
      {
        if (p)
          std::rethrow_exception(p);
      }
      catch (const FormatError& e)
      {
        formatError(e.what());
      }
      catch (const OutOfMemory& e)
      {
        PyErr_SetString(PyExc_MemoryError, e.what());
      }
    });

  m.attr("MIN_LEVEL") = MinLevel;
  m.attr("MAX_LEVEL") = MaxLevel;
  m.def("point_count", &Layout::CountPoints, py::arg("level"), py::arg("boundary") = false,
    "Number of nodes of a level-n grid (SG++ regular(n), Tasmanian depth n-1), without building "
    "it.");

  const SceneParameters defaults;
  m.def("scene_names", &SceneNames, "Names of the built-in scenes.");
  m.def(
    "scene",
    [](const std::string& name, int level, bool boundary, int threads, double frequency,
      double alpha, unsigned seed, int blobs, double scale, double radius, double decades)
    {
      SceneParameters p;
      p.Frequency = frequency;
      p.Alpha = alpha;
      p.Seed = seed;
      p.Blobs = blobs;
      p.Scale = scale;
      p.Radius = radius;
      p.Decades = decades;
      const Scene which = SceneFromName(name);
      py::gil_scoped_release release;
      return MakeScene(which, level, p, boundary, threads);
    },
    py::arg("name"), py::arg("level"), py::arg("boundary") = true, py::arg("threads") = 0,
    py::arg("frequency") = defaults.Frequency, py::arg("alpha") = defaults.Alpha,
    py::arg("seed") = defaults.Seed, py::arg("blobs") = defaults.Blobs,
    py::arg("scale") = defaults.Scale, py::arg("radius") = defaults.Radius,
    py::arg("decades") = defaults.Decades,
    "A built-in scene (marschner-lobb, galaxy, orbital, step-sphere, hdr) on [-1, 1]^3 as a "
    "level-n sparse grid; the same grid vtkSparseGridSource makes.");

  const BoundsPairs unit = { { { 0.0, 1.0 }, { 0.0, 1.0 }, { 0.0, 1.0 } } };
  py::class_<SparseGrid>(m, "SparseGrid", "A regular 3D sparse grid; copies share coefficients.")
    .def(py::init([](int level, const BoundsPairs& bounds, bool boundary, const std::string& name)
           { return SparseGrid(level, ToBounds(bounds), boundary, name); }),
      py::arg("level"), py::arg("bounds") = unit, py::arg("boundary") = false,
      py::arg("name") = "value", "A grid with all surpluses zero.")
    .def_static("from_function", &FromFunction, py::arg("level"), py::arg("f"),
      py::arg("bounds") = unit, py::arg("boundary") = false, py::arg("name") = "value",
      py::arg("threads") = 0, py::arg("chunk") = 1 << 16,
      "Interpolant of f, which maps an (N, 3) array of world points to N values; f is called on "
      "chunks of at most `chunk` nodes, in node order.")
    .def_static("from_nodal_values", &FromNodalValues, py::arg("level"), py::arg("values"),
      py::arg("bounds") = unit, py::arg("boundary") = false, py::arg("name") = "value",
      py::arg("threads") = 0, "Interpolant of values at the nodes, in the order of points().")
    .def_static(
      "from_surpluses",
      [](int level, py::array_t<double, py::array::c_style | py::array::forcecast> surpluses,
        const BoundsPairs& bounds, bool boundary, const std::string& name)
      {
        if (surpluses.ndim() != 1)
          throw py::value_error("surpluses must be a 1D float64 array");
        const std::int64_t expected = Layout::CountPoints(level, boundary);
        if (surpluses.shape(0) != expected)
          throw py::value_error("a level " + std::to_string(level) + " grid has " +
            std::to_string(expected) + " surpluses, got " + std::to_string(surpluses.shape(0)));
        // Share the array's memory; the deleter keeps the array alive and may run on any thread.
        auto* owner = new py::object(surpluses);
        std::shared_ptr<double> buffer(surpluses.mutable_data(),
          [owner](double*)
          {
            py::gil_scoped_acquire acquire;
            delete owner;
          });
        return SparseGrid(level, ToBounds(bounds), boundary, name, std::move(buffer));
      },
      py::arg("level"), py::arg("surpluses"), py::arg("bounds") = unit, py::arg("boundary") = false,
      py::arg("name") = "value",
      "A grid over existing surpluses (shared with the array when it is contiguous float64).")
    .def_static(
      "load",
      [](const std::string& path)
      {
        py::gil_scoped_release release;
        return ReadGrid(path);
      },
      py::arg("path"), "Reads a .sgrid file; raises FormatError naming any defect.")
    .def(
      "save",
      [](const SparseGrid& grid, const std::string& path)
      {
        py::gil_scoped_release release;
        WriteGrid(grid, path);
      },
      py::arg("path"), "Writes a .sgrid file atomically (temporary file + rename).")
    .def_property_readonly("level", &SparseGrid::GetLevel)
    .def_property_readonly("boundary", &SparseGrid::HasBoundary)
    .def_property_readonly("num_points", &SparseGrid::GetNumberOfPoints)
    .def_property_readonly("bounds", [](const SparseGrid& g) { return ToPairs(g.GetBounds()); })
    .def_property("name", &SparseGrid::GetValueName, &SparseGrid::SetValueName)
    .def_property_readonly(
      "surpluses",
      [](SparseGrid& g)
      {
        return View(g.GetCoefficientBuffer(), g.GetCoefficients(),
          { static_cast<py::ssize_t>(g.GetNumberOfPoints()) });
      },
      "The hierarchical surpluses (float64, writable, no copy), in the order of points().")
    .def("points", &WorldPoints, "World coordinates of the nodes, (N, 3), in surplus order.")
    .def("evaluate", &Evaluate, py::arg("points"), py::arg("eps") = 0.0, py::arg("threads") = 0,
      "Interpolant at (N, 3) world points: 0 outside the bounds, NaN for non-finite coordinates; "
      "eps > 0 drops subspaces so that the result is within eps of the full interpolant.")
    .def("gradient", &Gradient, py::arg("points"), py::arg("eps") = 0.0, py::arg("threads") = 0,
      "Gradient at (N, 3) world points, one-sided from above on the planes where it jumps.")
    .def("hierarchize", &SparseGrid::Hierarchize, py::arg("threads") = 0,
      py::call_guard<py::gil_scoped_release>(),
      "In place: treat the surpluses array as nodal values and turn it into surpluses.")
    .def("dehierarchize", &SparseGrid::Dehierarchize, py::arg("threads") = 0,
      py::call_guard<py::gil_scoped_release>(), "In place: surpluses back to nodal values.")
    .def(
      "nodal_values",
      [](const SparseGrid& g, int threads)
      {
        std::optional<SparseGrid> nodal;
        {
          py::gil_scoped_release release;
          nodal = g.NodalGrid(threads);
        }
        SparseGrid& copy = *nodal;
        return View(copy.GetCoefficientBuffer(), copy.GetCoefficients(),
          { static_cast<py::ssize_t>(copy.GetNumberOfPoints()) });
      },
      py::arg("threads") = 0, "The interpolant's values at the nodes (dehierarchized copy).")
    .def(
      "subspace_levels",
      [](const SparseGrid& g)
      {
        const auto& subspaces = g.GetLayout().GetSubspaces();
        py::array_t<int> levels({ static_cast<py::ssize_t>(subspaces.size()), py::ssize_t(3) });
        for (std::size_t s = 0; s < subspaces.size(); ++s)
          for (int d = 0; d < 3; ++d)
            levels.mutable_at(s, d) = subspaces[s].Level[d];
        return levels;
      },
      "Level triple of every subspace, (S, 3), in storage order.")
    .def("subspace_max_abs", &SparseGrid::SubspaceMaxAbs, py::arg("threads") = 0,
      py::call_guard<py::gil_scoped_release>(),
      "max |surplus| of every subspace, in storage order.")
    .def(
      "truncation",
      [](const SparseGrid& g, double eps)
      {
        const Evaluator e(g, eps);
        return py::make_tuple(e.GetDroppedBound(), e.GetNumberOfKeptSubspaces());
      },
      py::arg("eps"), "(guaranteed error bound, kept subspaces) of evaluate(..., eps).")
    .def("__repr__",
      [](const SparseGrid& g)
      {
        std::ostringstream text;
        text << "<sparsegrid.SparseGrid level=" << g.GetLevel()
             << (g.HasBoundary() ? " boundary" : "") << " points=" << g.GetNumberOfPoints()
             << " name='" << g.GetValueName() << "'>";
        return text.str();
      });
  BindInterop(m); // after SparseGrid, so its signatures name the Python class
  BindLook(m);
}
