#include "sgLook.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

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

namespace
{
/// The mean of -ln(1 - peak * ramp(v)) over values distributed as `quantiles` (uniform between
/// neighbouring quantiles: midpoint rule on each interval), ramp rising 0..1 over [start, hi].
double MeanExtinction(const std::vector<double>& quantiles, double start, double hi, double peak)
{
  constexpr int steps = 16;
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < quantiles.size(); ++k)
    for (int s = 0; s < steps; ++s)
    {
      const double v = quantiles[k] + (s + 0.5) / steps * (quantiles[k + 1] - quantiles[k]);
      const double ramp = std::min(std::max((v - start) / (hi - start), 0.0), 1.0);
      sum -= std::log1p(-peak * ramp);
    }
  return sum / (steps * static_cast<double>(quantiles.size() - 1));
}

/// The fraction of values below `x` under `quantiles` (uniform between neighbours).
double Below(const std::vector<double>& quantiles, double x)
{
  const double step = 1.0 / static_cast<double>(quantiles.size() - 1);
  double mass = 0.0;
  for (std::size_t k = 0; k + 1 < quantiles.size(); ++k)
  {
    const double a = quantiles[k], b = quantiles[k + 1];
    mass += x >= b ? step : (x > a ? step * (x - a) / (b - a) : 0.0);
  }
  return mass;
}

/// Otsu's threshold of the distribution: the value that splits it into the two classes of
/// largest between-class variance, searched over 256 bins of the range; and the mass above it.
std::pair<double, double> OtsuThreshold(const std::vector<double>& quantiles)
{
  constexpr int bins = 256;
  const double lo = quantiles.front(), width = (quantiles.back() - lo) / bins;
  double total = 0.0, previous = 0.0;
  std::vector<double> mass(bins), centre(bins);
  for (int b = 0; b < bins; ++b)
  {
    const double below = Below(quantiles, lo + (b + 1) * width);
    mass[b] = below - previous;
    previous = below;
    centre[b] = lo + (b + 0.5) * width;
    total += mass[b] * centre[b];
  }
  double best = -1.0, threshold = lo, weight = 0.0, moment = 0.0, above = 1.0;
  for (int b = 0; b + 1 < bins; ++b)
  {
    weight += mass[b];
    moment += mass[b] * centre[b];
    if (weight <= 0.0 || weight >= 1.0)
      continue;
    const double spread = total * weight - moment;
    const double variance = spread * spread / (weight * (1.0 - weight));
    if (variance > best)
      std::tie(best, threshold, above) =
        std::make_tuple(variance, lo + (b + 1) * width, 1.0 - weight);
  }
  return { threshold, above };
}
} // namespace

//------------------------------------------------------------------------------
double OpacityStart(const std::vector<double>& quantiles)
{
  const double lo = quantiles.front(), hi = quantiles.back();
  const auto [threshold, above] = OtsuThreshold(quantiles);
  const double median = quantiles[(quantiles.size() - 1) / 2];
  const double start = above >= MinObjectFraction ? threshold : median;
  return start < hi ? std::max(start, lo) : lo;
}

//------------------------------------------------------------------------------
std::vector<std::array<double, 2>> BalancedOpacityPoints(const std::vector<double>& quantiles,
  double lo, double hi, double rayLength, double unitDistance, double depth)
{
  if (quantiles.size() < 2)
    throw std::invalid_argument("the default opacity needs at least two quantiles");
  if (!(quantiles.front() >= lo && quantiles.back() <= hi))
    throw std::invalid_argument("the default opacity needs quantiles within the range");
  if (!(rayLength > 0.0 && unitDistance > 0.0 && depth > 0.0))
    throw std::invalid_argument("the default opacity needs positive lengths and depth");
  if (!(hi > lo))
    return { { lo, 0.0 }, { lo + 1.0, MaxOpacity } }; // a constant: LevelsOfValues' unit range
  const double start = quantiles.back() > quantiles.front() ? OpacityStart(quantiles) : lo;
  // The depth grows with the peak: bisect for the peak that reaches `depth`.
  const double samples = rayLength / unitDistance;
  double below = 0.0, above = MaxOpacity;
  if (samples * MeanExtinction(quantiles, start, hi, above) > depth)
    for (int k = 0; k < 60; ++k)
    {
      const double peak = 0.5 * (below + above);
      (samples * MeanExtinction(quantiles, start, hi, peak) > depth ? above : below) = peak;
    }
  if (start > lo)
    return { { lo, 0.0 }, { start, 0.0 }, { hi, above } };
  return { { lo, 0.0 }, { hi, above } };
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
