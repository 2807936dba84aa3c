#include "sgStatistics.h"

#include "sgEvaluator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sparsegrid
{

//------------------------------------------------------------------------------
std::array<double, 3> SamplePoint(const Bounds& bounds, std::int64_t k)
{
  // The plastic number, the real root of p^3 = p + 1.
  constexpr double plastic = 1.324717957244746025960908854;
  constexpr double steps[3] = { 1.0 / plastic, 1.0 / (plastic * plastic),
    1.0 / (plastic * plastic * plastic) };
  std::array<double, 3> point;
  for (int d = 0; d < 3; ++d)
  {
    const double t = 0.5 + static_cast<double>(k) * steps[d];
    const double unit = t - std::floor(t);
    point[d] = bounds[2 * d] + unit * (bounds[2 * d + 1] - bounds[2 * d]);
  }
  return point;
}

//------------------------------------------------------------------------------
std::vector<double> SampleValues(const SparseGrid& grid, int count, int threads)
{
  if (count < 1)
    throw std::invalid_argument("a value sample needs at least one point");
  std::vector<double> xyz(3 * static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k)
  {
    const std::array<double, 3> point = SamplePoint(grid.GetBounds(), k);
    std::copy(point.begin(), point.end(), xyz.begin() + 3 * k);
  }
  std::vector<double> values(count);
  Evaluator(grid, 0.0, threads).Evaluate(xyz.data(), count, values.data());
  std::sort(values.begin(), values.end());
  return values;
}

//------------------------------------------------------------------------------
std::vector<double> Quantiles(const std::vector<double>& sorted, int count)
{
  if (sorted.empty())
    throw std::invalid_argument("quantiles of no values");
  if (count < 2)
    throw std::invalid_argument("quantiles need at least the minimum and the maximum");
  std::vector<double> quantiles(count);
  const double last = static_cast<double>(sorted.size() - 1);
  for (int k = 0; k < count; ++k)
  {
    const double position = last * k / (count - 1);
    const auto below = static_cast<std::size_t>(std::floor(position));
    const std::size_t above = std::min(below + 1, sorted.size() - 1);
    const double t = position - static_cast<double>(below);
    quantiles[k] = sorted[below] + t * (sorted[above] - sorted[below]);
  }
  return quantiles;
}

} // namespace sparsegrid
