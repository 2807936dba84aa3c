#include "sgLook.h"

#include <algorithm>
#include <stdexcept>

namespace sparsegrid
{

namespace
{
/// LevelsOfValues on [first, last), which it reorders.
ValueLevels LevelsInPlace(double* first, double* last)
{
  if (first == last)
    throw std::invalid_argument("the default look needs at least one value");
  const auto [lo, hi] = std::minmax_element(first, last);
  ValueLevels levels{ *lo, *hi, 0.0 };
  if (!(levels.Hi > levels.Lo))
    levels.Hi = levels.Lo + 1.0;
  // The median, as numpy's: the mean of the two middle values of an even count.
  const std::ptrdiff_t count = last - first, half = count / 2;
  std::nth_element(first, first + half, last);
  double median = first[half];
  if (count % 2 == 0)
    median = 0.5 * (median + *std::max_element(first, first + half));
  const double start = std::min(std::max(median, levels.Lo), levels.Hi);
  levels.Start = start < levels.Hi ? start : levels.Lo;
  return levels;
}
} // namespace

//------------------------------------------------------------------------------
const std::vector<std::pair<std::string, std::vector<ColorMapPoint>>>& ColorMaps()
{
  static const std::vector<std::pair<std::string, std::vector<ColorMapPoint>>> maps = {
    { "cool-to-warm",
      { { 0.0, { 0.23, 0.30, 0.75 } }, { 0.35, { 0.40, 0.60, 0.98 } },
        { 0.5, { 0.87, 0.87, 0.87 } }, { 0.75, { 0.96, 0.60, 0.48 } },
        { 1.0, { 0.71, 0.02, 0.15 } } } },
    { "inferno",
      { { 0.0, { 0.0, 0.0, 0.02 } }, { 0.1, { 0.34, 0.06, 0.43 } }, { 0.25, { 0.73, 0.21, 0.33 } },
        { 0.5, { 0.98, 0.55, 0.04 } }, { 1.0, { 0.99, 1.0, 0.64 } } } },
  };
  return maps;
}

//------------------------------------------------------------------------------
const std::vector<ColorMapPoint>& ColorMap(const std::string& name)
{
  std::string names;
  for (const auto& map : ColorMaps())
  {
    if (map.first == name)
      return map.second;
    names += (names.empty() ? "" : ", ") + map.first;
  }
  throw std::invalid_argument("unknown colour map '" + name + "'; choose one of " + names);
}

//------------------------------------------------------------------------------
ValueLevels LevelsOfValues(std::vector<double> values)
{
  return LevelsInPlace(values.data(), values.data() + values.size());
}

//------------------------------------------------------------------------------
ValueLevels LevelsOfGrid(const SparseGrid& grid, int threads)
{
  // The dehierarchized copy is scratch already: the median reorders it, no second copy.
  SparseGrid nodal = grid.NodalGrid(threads);
  double* values = nodal.GetCoefficients();
  return LevelsInPlace(values, values + nodal.GetNumberOfPoints());
}

//------------------------------------------------------------------------------
std::vector<std::array<double, 4>> ColorPoints(double start, double hi, const std::string& colormap)
{
  std::vector<std::array<double, 4>> points;
  for (const ColorMapPoint& p : ColorMap(colormap))
    points.push_back({ start + p.Position * (hi - start), p.Rgb[0], p.Rgb[1], p.Rgb[2] });
  return points;
}

//------------------------------------------------------------------------------
std::vector<std::array<double, 2>> OpacityPoints(const ValueLevels& levels)
{
  return { { levels.Lo, 0.0 }, { levels.Start, 0.0 }, { levels.Hi, MaxOpacity } };
}

//------------------------------------------------------------------------------
std::array<double, 3> ColorAt(double value, const std::vector<std::array<double, 4>>& points)
{
  auto rgb = [](const std::array<double, 4>& p) {
    return std::array<double, 3>{ p[1], p[2], p[3] };
  };
  if (value <= points.front()[0])
    return rgb(points.front());
  for (std::size_t k = 1; k < points.size(); ++k)
  {
    // From the point at or below the value, so that control points come out exactly.
    if (value < points[k][0])
    {
      const std::array<double, 4>& a = points[k - 1];
      const std::array<double, 4>& b = points[k];
      const double slope = (value - a[0]) / (b[0] - a[0]);
      return { a[1] + slope * (b[1] - a[1]), a[2] + slope * (b[2] - a[2]),
        a[3] + slope * (b[3] - a[3]) };
    }
  }
  return rgb(points.back());
}

//------------------------------------------------------------------------------
std::vector<IsoSurface> IsoSurfaces(const ValueLevels& levels, const std::string& colormap,
  std::vector<std::array<double, 2>> surfaces)
{
  const double lo = levels.Lo, hi = levels.Hi;
  if (surfaces.empty())
    surfaces = { { lo + 0.3 * (hi - lo), 0.35 }, { lo + 0.6 * (hi - lo), 1.0 } };
  const std::vector<std::array<double, 4>> points = ColorPoints(lo, hi, colormap);
  std::vector<IsoSurface> result;
  for (const auto& [value, opacity] : surfaces)
    result.push_back({ value, ColorAt(value, points), opacity });
  return result;
}

} // namespace sparsegrid
