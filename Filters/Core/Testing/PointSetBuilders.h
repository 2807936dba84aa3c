/**
 * @file PointSetBuilders.h
 * @brief Hierarchical point sets for tests: closed chains refined deep around a spot, and the
 * hats of a regular grid inside a box (a refined region, with or without its parents).
 */
#ifndef PointSetBuilders_h
#define PointSetBuilders_h

#include "sgLayout.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace sparsegrid
{
namespace pointsets
{

/// A hat as (l1, l2, l3, i1, i2, i3), ordered, so that sets of them have no repeats.
using PointKey = std::array<std::int64_t, 6>;

/// Adds to `set` the hats of a 1D chain: every ancestor of the hat of level `top` whose support
/// holds x, down to level 1 (and the boundary hats), along each dimension; their tensor products
/// are a hierarchically closed set refined `top` levels deep around x.
inline void AddClosedPointSource(const double x[3], int top, bool boundary, std::set<PointKey>& set)
{
  std::vector<std::pair<int, std::int64_t>> chains[3];
  for (int d = 0; d < 3; ++d)
  {
    if (boundary)
    {
      chains[d].push_back({ 0, 0 });
      chains[d].push_back({ 0, 1 });
    }
    for (int l = 1; l <= top; ++l)
    {
      const std::int64_t last = (std::int64_t(1) << l) - 1;
      chains[d].push_back(
        { l, std::min(static_cast<std::int64_t>(std::ldexp(x[d], l)) | 1, last) });
    }
  }
  for (const auto& a : chains[0])
    for (const auto& b : chains[1])
      for (const auto& c : chains[2])
        if (std::max(a.first, 1) + std::max(b.first, 1) + std::max(c.first, 1) <= top + 2)
          set.insert({ a.first, b.first, c.first, a.second, b.second, c.second });
}

/// Adds the hats of the regular grid of `level` whose nodes lie in the unit box
/// [lo, hi] (inclusive): a refined region. Without the coarser grid around it, its hats near the
/// box faces lack parents (orphans).
inline void AddRegionOfRegularGrid(int level, bool boundary, const std::array<double, 3>& lo,
  const std::array<double, 3>& hi, std::set<PointKey>& set)
{
  ForEachPoint(Layout(level, boundary),
    [&](std::int64_t, const HierarchicalPoint& p)
    {
      for (int d = 0; d < 3; ++d)
      {
        const double node = std::ldexp(static_cast<double>(p.Index[d]), -p.Level[d]);
        if (node < lo[d] || node > hi[d])
          return;
      }
      set.insert({ p.Level[0], p.Level[1], p.Level[2], p.Index[0], p.Index[1], p.Index[2] });
    });
}

inline std::vector<HierarchicalPoint> ToPoints(const std::set<PointKey>& set)
{
  std::vector<HierarchicalPoint> points;
  for (const PointKey& e : set)
    points.push_back({ { int(e[0]), int(e[1]), int(e[2]) }, { e[3], e[4], e[5] } });
  return points;
}

} // namespace pointsets
} // namespace sparsegrid

#endif
