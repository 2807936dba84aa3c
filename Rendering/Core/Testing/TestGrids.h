// Grids with random surpluses for the rendering core's tests: a regular one where every subspace
// matters, and adaptive point sets refined deeply around a spot, closed or with orphans.
#ifndef TestGrids_h
#define TestGrids_h

#include "PointSetBuilders.h"
#include "sgSparseGrid.h"

#include <cmath>
#include <random>
#include <set>
#include <vector>

namespace testgrids
{
using namespace sparsegrid;

/// A grid with random surpluses on [-1, 1]^3 (every subspace matters; values of order 1).
inline SparseGrid RandomGrid(int level, bool boundary, unsigned seed)
{
  SparseGrid grid(level, { -1, 1, -1, 1, -1, 1 }, boundary);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  for (const Subspace& sub : subspaces)
  {
    const double scale = std::ldexp(1.0, -(sub.Level[0] + sub.Level[1] + sub.Level[2]) / 2);
    for (std::int64_t k = 0; k < sub.Size; ++k)
      grid.GetCoefficients()[sub.Offset + k] = scale * uniform(random);
  }
  return grid;
}

/// An adaptive grid on [-1, 1]^3: a level-4 grid, refined 20 levels deep around `spot` (unit
/// coordinates), and with `region` the hats of the level-13 grid in [0.5, 0.8] x [0.3, 0.45] x
/// [0.5, 0.7] (world [0, 0.6] x [-0.4, -0.1] x [0, 0.4]; hats by its non-dyadic faces lack
/// parents). Random surpluses, smaller at finer levels.
inline SparseGrid AdaptiveGrid(bool boundary, bool region, const double spot[3], unsigned seed)
{
  std::set<pointsets::PointKey> set;
  pointsets::AddRegionOfRegularGrid(4, boundary, { 0, 0, 0 }, { 1, 1, 1 }, set);
  pointsets::AddClosedPointSource(spot, 20, boundary, set);
  if (region)
    pointsets::AddRegionOfRegularGrid(13, boundary, { 0.5, 0.3, 0.5 }, { 0.8, 0.45, 0.7 }, set);
  const std::vector<HierarchicalPoint> points = pointsets::ToPoints(set);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> surpluses;
  for (const HierarchicalPoint& p : points)
    surpluses.push_back(std::ldexp(uniform(random), -(p.Level[0] + p.Level[1] + p.Level[2]) / 4));
  return SparseGrid::FromPoints(points, surpluses, { -1, 1, -1, 1, -1, 1 }, boundary);
}

} // namespace testgrids

#endif
