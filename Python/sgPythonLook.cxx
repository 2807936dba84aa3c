// Bindings of the default look (sgLook.h), which sparsegrid.look presents in Python.
#include "sgLook.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace sparsegrid;

namespace
{
py::tuple LevelsTuple(const ValueLevels& levels)
{
  return py::make_tuple(levels.Lo, levels.Hi, levels.Start);
}

ValueLevels Levels(double lo, double hi, double start)
{
  return { lo, hi, start };
}
} // namespace

void BindLook(py::module_& m)
{
  m.def("look_colormaps",
    []
    {
      py::dict maps;
      for (const auto& [name, points] : ColorMaps())
      {
        py::list controls;
        for (const ColorMapPoint& p : points)
          controls.append(py::make_tuple(p.Position, py::make_tuple(p.Rgb[0], p.Rgb[1], p.Rgb[2])));
        maps[py::str(name)] = py::tuple(controls);
      }
      return maps;
    });
  m.attr("LOOK_MAX_OPACITY") = MaxOpacity;
  m.def(
    "look_levels_of_values",
    [](py::array_t<double, py::array::c_style | py::array::forcecast> values)
    {
      return LevelsTuple(
        LevelsOfValues(std::vector<double>(values.data(), values.data() + values.size())));
    },
    py::arg("values"));
  m.def(
    "look_levels_of_grid",
    [](const SparseGrid& grid)
    {
      ValueLevels levels;
      {
        py::gil_scoped_release release;
        levels = LevelsOfGrid(grid);
      }
      return LevelsTuple(levels);
    },
    py::arg("grid"));
  m.def("look_color_points", &ColorPoints, py::arg("start"), py::arg("hi"), py::arg("colormap"));
  m.def(
    "look_opacity_points",
    [](double lo, double hi, double start) { return OpacityPoints(Levels(lo, hi, start)); },
    py::arg("lo"), py::arg("hi"), py::arg("start"));
  m.def("look_color_at", &ColorAt, py::arg("value"), py::arg("points"));
  m.def(
    "look_iso_surfaces",
    [](double lo, double hi, double start, const std::string& colormap,
      const std::vector<std::array<double, 2>>& surfaces)
    {
      std::vector<py::tuple> result;
      for (const IsoSurface& s : IsoSurfaces(Levels(lo, hi, start), colormap, surfaces))
        result.push_back(py::make_tuple(s.Value, s.Color[0], s.Color[1], s.Color[2], s.Opacity));
      return result;
    },
    py::arg("lo"), py::arg("hi"), py::arg("start"), py::arg("colormap"), py::arg("surfaces"));
}
