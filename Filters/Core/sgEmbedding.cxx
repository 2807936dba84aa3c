#include "sgEmbedding.h"

#include "sgMemory.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace sparsegrid
{

namespace
{
std::string Describe(const HierarchicalPoint& p)
{
  std::ostringstream text;
  text << "(level " << p.Level[0] << ' ' << p.Level[1] << ' ' << p.Level[2] << ", index "
       << p.Index[0] << ' ' << p.Index[1] << ' ' << p.Index[2] << ')';
  return text.str();
}

/// Position of a hat inside its level: j with NodeIndex(l, j) == i.
std::int64_t HatOfIndex(int level, std::int64_t index)
{
  return level == 0 ? index : (index - 1) / 2;
}
} // namespace

//------------------------------------------------------------------------------
std::string InvalidPointReason(const HierarchicalPoint& point, bool boundary)
{
  const int lowest = boundary ? 0 : MinLevel;
  for (int d = 0; d < 3; ++d)
  {
    const int l = point.Level[d];
    const std::int64_t i = point.Index[d];
    const bool levelValid = l >= lowest && l <= MaxLevel;
    if (levelValid &&
      (l == 0 ? (i == 0 || i == 1) : (i > 0 && i < (std::int64_t(1) << l) && i % 2 == 1)))
    {
      continue;
    }
    std::ostringstream why;
    why << "along "
        << "xyz"[d] << ' ';
    if (!levelValid)
      why << "level " << l << " is outside [" << lowest << ", " << MaxLevel << "]"
          << (l == 0 ? " (level 0 is the boundary, which this grid has not)" : "");
    else
      why << "index " << i << " is not a hat of level " << l
          << (l == 0 ? " (0 or 1)" : " (an odd index in 1 .. 2^level - 1)");
    return why.str();
  }
  return {};
}

//------------------------------------------------------------------------------
int EmbeddingLevel(const HierarchicalPoint& point)
{
  const int sum = SelectionLevel(point.Level[0]) + SelectionLevel(point.Level[1]) +
    SelectionLevel(point.Level[2]);
  return std::max(MinLevel, sum - 2);
}

//------------------------------------------------------------------------------
std::int64_t CoefficientIndex(const Layout& layout, const HierarchicalPoint& point)
{
  const int s = layout.Find(point.Level[0], point.Level[1], point.Level[2]);
  if (s < 0)
  {
    return -1;
  }
  const Subspace& subspace = layout.GetSubspaces()[s];
  std::int64_t k = 0;
  for (int d = 2; d >= 0; --d)
  {
    k = k * subspace.Extent[d] + HatOfIndex(point.Level[d], point.Index[d]);
  }
  return subspace.Offset + k;
}

//------------------------------------------------------------------------------
SparseGrid EmbedPoints(const std::vector<HierarchicalPoint>& points,
  const std::vector<double>& surpluses, const Bounds& bounds, bool boundary,
  const std::string& valueName, const std::string& where, const CoefficientAllocator& allocate)
{
  if (points.size() != surpluses.size())
  {
    throw FormatError(where + std::to_string(points.size()) + " points but " +
      std::to_string(surpluses.size()) + " surpluses");
  }
  int level = MinLevel;
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const std::string reason = InvalidPointReason(points[k], boundary);
    if (!reason.empty())
    {
      throw FormatError(
        where + "point " + std::to_string(k) + ' ' + Describe(points[k]) + ": " + reason);
    }
    if (!std::isfinite(surpluses[k]))
    {
      throw FormatError(where + "the surplus of point " + std::to_string(k) + ' ' +
        Describe(points[k]) + " is " + (std::isnan(surpluses[k]) ? "NaN" : "infinite"));
    }
    level = std::max(level, EmbeddingLevel(points[k]));
  }
  if (level > MaxLevel)
  {
    throw OutOfMemory(where + "its points need a regular grid of level " + std::to_string(level) +
      ", beyond the largest level " + std::to_string(MaxLevel));
  }
  const std::int64_t count = Layout::CountPoints(level, boundary);
  std::ostringstream what;
  what << where << "the regular grid that holds its " << points.size() << " points (level " << level
       << (boundary ? " with boundary, " : ", ") << count << " coefficients)";
  RequireMemory(SparseGrid::CoefficientBytes(level, boundary), what.str());

  SparseGrid grid = allocate ? SparseGrid(level, bounds, boundary, valueName, allocate(count))
                             : SparseGrid(level, bounds, boundary, valueName);
  double* alpha = grid.GetCoefficients(); // zero: both kinds of storage start so
  std::vector<std::int64_t> position(points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    position[k] = CoefficientIndex(grid.GetLayout(), points[k]);
    alpha[position[k]] = surpluses[k];
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b)
    { return position[a] < position[b] || (position[a] == position[b] && a < b); });
  for (std::size_t k = 1; k < order.size(); ++k)
  {
    if (position[order[k]] == position[order[k - 1]])
    {
      throw FormatError(where + "point " + std::to_string(order[k]) + ' ' +
        Describe(points[order[k]]) + " repeats point " + std::to_string(order[k - 1]));
    }
  }
  return grid;
}

} // namespace sparsegrid
