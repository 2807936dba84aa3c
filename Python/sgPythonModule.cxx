// sparsegrid._core: the numeric core for Python. Heavy work runs without the GIL.
#include "sgEmbedding.h"
#include "sgEvaluator.h"
#include "sgFormat.h"
#include "sgMemory.h"
#include "sgRefine.h"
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

/// An (N, 3) integer array as int64 rows; `what` names it in errors.
py::array_t<std::int64_t> IntegerRows(const py::handle& object, const char* what)
{
  const py::array array = py::array::ensure(object);
  if (!array || (array.dtype().kind() != 'i' && array.dtype().kind() != 'u') || array.ndim() != 2 ||
    array.shape(1) != 3)
  {
    throw py::value_error(std::string(what) + " must be an (N, 3) array of integers");
  }
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(array);
}

SparseGrid FromPoints(const py::handle& levels, const py::handle& indices,
  const py::array_t<double, py::array::c_style | py::array::forcecast>& surpluses,
  const BoundsPairs& bounds, bool boundary, const std::string& name)
{
  const auto l = IntegerRows(levels, "levels");
  const auto i = IntegerRows(indices, "indices");
  if (surpluses.ndim() != 1 || l.shape(0) != i.shape(0) || l.shape(0) != surpluses.shape(0))
  {
    throw py::value_error("levels (N, 3), indices (N, 3) and surpluses (N,) must have the same N");
  }
  std::vector<HierarchicalPoint> points(static_cast<std::size_t>(l.shape(0)));
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      const std::int64_t level = l.at(k, d);
      // Out-of-range levels keep their sign and an out-of-range size for the message.
      points[k].Level[d] = static_cast<int>(std::clamp<std::int64_t>(level, -1, MaxLevel + 1));
      if (level != points[k].Level[d])
      {
        throw py::value_error("point " + std::to_string(k) + ": level " + std::to_string(level) +
          " along " + "xyz"[d] + " is outside [0, " + std::to_string(MaxLevel) + "]");
      }
      points[k].Index[d] = i.at(k, d);
    }
  }
  std::vector<double> alpha(surpluses.data(), surpluses.data() + surpluses.shape(0));
  py::gil_scoped_release release;
  return SparseGrid::FromPoints(points, alpha, ToBounds(bounds), boundary, name);
}

/// Levels (or indices) of every point in storage order, (N, 3).
py::array_t<std::int64_t> PointRows(const SparseGrid& grid, bool levels)
{
  const Layout& layout = grid.GetLayout();
  RequireMemory(24.0 * static_cast<double>(grid.GetNumberOfPoints()), "the point table");
  py::array_t<std::int64_t> rows(
    { static_cast<py::ssize_t>(grid.GetNumberOfPoints()), py::ssize_t(3) });
  std::int64_t* out = rows.mutable_data();
  ForEachPoint(layout,
    [&](std::int64_t k, const HierarchicalPoint& p)
    {
      for (int d = 0; d < 3; ++d)
        out[3 * k + d] = levels ? p.Level[d] : p.Index[d];
    });
  return rows;
}

/// A buffer over a float64 array's memory that keeps the array alive; its deleter may run on any
/// thread.
std::shared_ptr<double> SharedBuffer(
  py::array_t<double, py::array::c_style | py::array::forcecast>& surpluses)
{
  auto* owner = new py::object(surpluses);
  return std::shared_ptr<double>(surpluses.mutable_data(),
    [owner](double*)
    {
      py::gil_scoped_acquire acquire;
      delete owner;
    });
}

/// The grid of a layout given as subspace records (S, 4) and hat numbers (H, 3) over surpluses.
SparseGrid FromRecords(
  const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& records,
  const py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>& hats,
  py::array_t<double, py::array::c_style | py::array::forcecast> surpluses,
  const BoundsPairs& bounds, bool boundary, const std::string& name)
{
  if (records.ndim() != 2 || records.shape(1) != 4 || hats.ndim() != 2 || hats.shape(1) != 3 ||
    surpluses.ndim() != 1)
    throw py::value_error("records must be (S, 4), hats (H, 3) and surpluses (N,)");
  std::vector<SubspaceRecord> list(static_cast<std::size_t>(records.shape(0)));
  for (std::size_t r = 0; r < list.size(); ++r)
  {
    for (int d = 0; d < 3; ++d)
    {
      if (records.at(r, d) < 0 || records.at(r, d) > MaxLevel)
        throw py::value_error("subspace " + std::to_string(r) + " has a level outside [0, 30]");
      list[r].Level[d] = static_cast<int>(records.at(r, d));
    }
    list[r].Count = records.at(r, 3);
  }
  std::vector<HatNumbers> numbers(static_cast<std::size_t>(hats.shape(0)));
  std::copy_n(hats.data(), 3 * numbers.size(), &numbers.data()->front());
  auto layout = std::make_shared<const Layout>(Layout::FromRecords(list, numbers, boundary));
  if (surpluses.shape(0) != layout->GetNumberOfPoints())
    throw py::value_error("the layout holds " + std::to_string(layout->GetNumberOfPoints()) +
      " points, the surpluses " + std::to_string(surpluses.shape(0)));
  return SparseGrid(std::move(layout), ToBounds(bounds), name, SharedBuffer(surpluses));
}

/// A Python function of (N, 3) world points to N values as a FieldFunction; it takes the GIL.
FieldFunction PythonField(const py::function& f)
{
  return [&f](const double* xyz, std::int64_t count, double* values)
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
}

SparseGrid FromFunction(int level, py::function f, const BoundsPairs& bounds, bool boundary,
  const std::string& name, int threads, std::int64_t chunk)
{
  const FieldFunction call = PythonField(f);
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
    "A built-in scene (marschner-lobb, galaxy, orbital, step-sphere, hdr, point-source) on "
    "[-1, 1]^3 as a level-n sparse grid; the same grid vtkSparseGridSource makes.");
  m.def(
    "adaptive_scene",
    [](const std::string& name, int level, double threshold, std::int64_t maxPoints, bool boundary,
      int threads, double width)
    {
      SceneParameters p;
      p.Width = width;
      const Scene which = SceneFromName(name);
      py::gil_scoped_release release;
      return MakeAdaptiveScene(which, level, threshold, maxPoints, p, boundary, threads);
    },
    py::arg("name"), py::arg("level"), py::arg("threshold"), py::arg("max_points"),
    py::arg("boundary") = true, py::arg("threads") = 0, py::arg("width") = defaults.Width,
    "A built-in scene's level-n grid refined (SparseGrid.refine) round after round until no "
    "surplus exceeds `threshold` or the next round would pass max_points; the grid "
    "vtkSparseGridSource makes with Adaptive on.");

  const BoundsPairs unit = { { { 0.0, 1.0 }, { 0.0, 1.0 }, { 0.0, 1.0 } } };
  py::class_<SparseGrid>(m, "SparseGrid",
    "A 3D sparse grid, regular (a level) or adaptive (any set of hats); copies share "
    "coefficients.")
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
        return SparseGrid(level, ToBounds(bounds), boundary, name, SharedBuffer(surpluses));
      },
      py::arg("level"), py::arg("surpluses"), py::arg("bounds") = unit, py::arg("boundary") = false,
      py::arg("name") = "value",
      "A grid over existing surpluses (shared with the array when it is contiguous float64).")
    .def_static("from_points", &FromPoints, py::arg("levels"), py::arg("indices"),
      py::arg("surpluses"), py::arg("bounds") = unit, py::arg("boundary") = false,
      py::arg("name") = "value",
      "A grid of any set of hats: row k of levels and indices (N, 3) is one hat (level 0: the "
      "boundary hats, index 0 is 1 - x and 1 is x; level l >= 1: odd index below 2^l), "
      "surpluses[k] its surplus. The grid keeps its own point order (levels, indices); a set "
      "that is a whole regular grid becomes that regular grid. Pass nodal values and call "
      "hierarchize() to interpolate them.")
    .def_static("_from_records", &FromRecords, py::arg("records"), py::arg("hats"),
      py::arg("surpluses"), py::arg("bounds"), py::arg("boundary"), py::arg("name"),
      "An adaptive grid over existing surpluses, its layout as subspace records (S, 4: levels, hat "
      "count) and the incomplete subspaces' hat numbers (H, 3), as sparse grid images hold it.")
    .def(
      "_records",
      [](const SparseGrid& g)
      {
        const auto records = g.GetLayout().GetRecords();
        py::array_t<std::int64_t> out({ static_cast<py::ssize_t>(records.size()), py::ssize_t(4) });
        for (std::size_t r = 0; r < records.size(); ++r)
        {
          for (int d = 0; d < 3; ++d)
            out.mutable_at(r, d) = records[r].Level[d];
          out.mutable_at(r, 3) = records[r].Count;
        }
        return out;
      },
      "Subspace records (S, 4): levels and hat count, in storage order.")
    .def(
      "_hats",
      [](const SparseGrid& g)
      {
        const auto hats = g.GetLayout().GetIncompleteHats();
        py::array_t<std::uint32_t> out({ static_cast<py::ssize_t>(hats.size()), py::ssize_t(3) });
        if (!hats.empty())
          std::copy_n(&hats.data()->front(), 3 * hats.size(), out.mutable_data());
        return out;
      },
      "Hat numbers (H, 3) of the incomplete subspaces' hats, in storage order.")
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
    .def_property_readonly(
      "level",
      [](const SparseGrid& g)
      { return g.IsRegular() ? py::object(py::int_(g.GetLevel())) : py::none(); },
      "The regular grid's level; None for an adaptive grid (see max_level).")
    .def_property_readonly("is_regular", &SparseGrid::IsRegular,
      "True for the grid of a level, False for an adaptive point set.")
    .def_property_readonly(
      "is_closed", [](const SparseGrid& g) { return g.GetLayout().IsClosed(); },
      "True when every hat's hierarchical parents are in the grid.")
    .def_property_readonly(
      "max_level", [](const SparseGrid& g) { return g.GetLayout().GetFinestLevel(); },
      "The largest 1D level of any hat.")
    .def_property_readonly(
      "memory_bytes",
      [](const SparseGrid& g)
      { return 8.0 * static_cast<double>(g.GetNumberOfPoints()) + g.GetLayout().GetIndexBytes(); },
      "Bytes held by the surpluses and, for an adaptive grid, the index of its hats.")
    .def_property_readonly(
      "max_levels", [](const SparseGrid& g) { return g.GetLayout().GetMaxLevels(); },
      "The largest level along x, y and z.")
    .def_property_readonly(
      "levels", [](const SparseGrid& g) { return PointRows(g, true); },
      "Level triple of every point, (N, 3), in surplus order.")
    .def_property_readonly(
      "indices", [](const SparseGrid& g) { return PointRows(g, false); },
      "Index triple of every point, (N, 3), in surplus order (node = index / 2^level).")
    .def(
      "refine",
      [](const SparseGrid& g, py::function f, double threshold, std::int64_t maxPoints, int threads)
      {
        const FieldFunction call = PythonField(f);
        py::gil_scoped_release release;
        return Refine(g, call, threshold, maxPoints, threads);
      },
      py::arg("f"), py::arg("threshold"), py::arg("max_points"), py::arg("threads") = 0,
      "One round of surplus-based refinement (as SG++ refines): the hats with |surplus| > "
      "threshold, largest first, add their children along every axis and any parents these "
      "lack, while the grid holds at most max_points points; f maps the new nodes, an (N, 3) "
      "array of world points, to their N values and is called once, on them only. Returns the "
      "refined grid (this grid itself when nothing was added).")
    .def(
      "to_regular",
      [](const SparseGrid& g)
      {
        py::gil_scoped_release release;
        return EmbedGrid(g, "");
      },
      "The regular grid of the smallest level that holds every point (the same interpolant); "
      "raises MemoryError before allocating when it does not fit.")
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
        text << "<sparsegrid.SparseGrid ";
        if (g.IsRegular())
          text << "level=" << g.GetLevel();
        else
          text << "adaptive" << (g.GetLayout().IsClosed() ? "" : " (not closed)");
        text << (g.HasBoundary() ? " boundary" : "") << " points=" << g.GetNumberOfPoints()
             << " name='" << g.GetValueName() << "'>";
        return text.str();
      });
  BindInterop(m); // after SparseGrid, so its signatures name the Python class
  BindLook(m);
}
