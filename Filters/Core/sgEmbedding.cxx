#include "sgEmbedding.h"

#include "sgMemory.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace sparsegrid
{

//------------------------------------------------------------------------------
int EmbeddingLevel(const HierarchicalPoint& point)
{
  const int sum = SelectionLevel(point.Level[0]) + SelectionLevel(point.Level[1]) +
    SelectionLevel(point.Level[2]);
  return std::max(MinLevel, sum - 2);
}

//------------------------------------------------------------------------------
SparseGrid EmbedGrid(
  const SparseGrid& grid, const std::string& where, const CoefficientAllocator& allocate)
{
  if (grid.IsRegular() && !allocate)
  {
    return grid;
  }
  int level = MinLevel;
  ForEachPoint(grid.GetLayout(),
    [&](std::int64_t, const HierarchicalPoint& p) { level = std::max(level, EmbeddingLevel(p)); });
  const bool boundary = grid.HasBoundary();
  if (level > MaxLevel)
  {
    throw OutOfMemory(where + "its points need a regular grid of level " + std::to_string(level) +
      ", beyond the largest level " + std::to_string(MaxLevel));
  }
  const std::int64_t count = Layout::CountPoints(level, boundary);
  std::ostringstream what;
  what << where << "the regular grid that holds its " << grid.GetNumberOfPoints()
       << " points (level " << level << (boundary ? " with boundary, " : ", ") << count
       << " coefficients)";
  RequireMemory(SparseGrid::CoefficientBytes(level, boundary), what.str());

  SparseGrid regular = allocate
    ? SparseGrid(level, grid.GetBounds(), boundary, grid.GetValueName(), allocate(count))
    : SparseGrid(level, grid.GetBounds(), boundary, grid.GetValueName());
  double* alpha = regular.GetCoefficients(); // zero: both kinds of storage start so
  const double* given = grid.GetCoefficients();
  ForEachPoint(grid.GetLayout(),
    [&](std::int64_t k, const HierarchicalPoint& p)
    { alpha[regular.GetLayout().Find(p)] = given[k]; });
  return regular;
}

//------------------------------------------------------------------------------
SparseGrid PointGrid(const std::vector<HierarchicalPoint>& points,
  const std::vector<double>& surpluses, const Bounds& bounds, bool boundary,
  const std::string& valueName, const std::string& where)
{
  try
  {
    return SparseGrid::FromPoints(points, surpluses, bounds, boundary, valueName);
  }
  catch (const std::invalid_argument& e)
  {
    throw FormatError(where + e.what());
  }
}

} // namespace sparsegrid
