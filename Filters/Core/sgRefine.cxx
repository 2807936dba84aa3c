#include "sgRefine.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sparsegrid
{

namespace
{
using Key = std::array<std::int64_t, 6>; // levels, then indices

Key KeyOf(const HierarchicalPoint& p)
{
  return { p.Level[0], p.Level[1], p.Level[2], p.Index[0], p.Index[1], p.Index[2] };
}

/// The hats one level up along an axis: a boundary hat's child is the level-1 hat, a hat of
/// level l >= 1 has two (none beyond MaxLevel).
std::vector<HierarchicalPoint> Children(const HierarchicalPoint& p)
{
  std::vector<HierarchicalPoint> children;
  for (int d = 0; d < 3; ++d)
  {
    if (p.Level[d] >= MaxLevel)
      continue;
    HierarchicalPoint child = p;
    child.Level[d] = p.Level[d] + 1;
    if (p.Level[d] == 0)
    {
      child.Index[d] = 1;
      children.push_back(child);
      continue;
    }
    for (const std::int64_t i : { 2 * p.Index[d] - 1, 2 * p.Index[d] + 1 })
    {
      child.Index[d] = i;
      children.push_back(child);
    }
  }
  return children;
}

} // namespace

//------------------------------------------------------------------------------
SparseGrid Refine(const SparseGrid& grid, const FieldFunction& f, double threshold,
  std::int64_t maxPoints, int threads)
{
  if (!(threshold >= 0.0))
  {
    throw std::invalid_argument(
      "the refinement threshold must be >= 0, got " + std::to_string(threshold));
  }
  const Layout& layout = grid.GetLayout();
  const bool boundary = grid.HasBoundary();
  const double* alpha = grid.GetCoefficients();
  std::vector<std::int64_t> candidates;
  for (std::int64_t k = 0; k < grid.GetNumberOfPoints(); ++k)
    if (std::abs(alpha[k]) > threshold)
      candidates.push_back(k);
  std::stable_sort(candidates.begin(), candidates.end(),
    [&](std::int64_t a, std::int64_t b) { return std::abs(alpha[a]) > std::abs(alpha[b]); });

  // New hats, each with its missing parents (depth first), while they fit.
  std::set<Key> added;
  std::vector<HierarchicalPoint> fresh;
  for (const std::int64_t k : candidates)
  {
    std::set<Key> pending;
    std::vector<HierarchicalPoint> order, stack = Children(layout.Point(k));
    while (!stack.empty())
    {
      const HierarchicalPoint p = stack.back();
      stack.pop_back();
      const Key key = KeyOf(p);
      if (layout.Find(p) >= 0 || added.count(key) || !pending.insert(key).second)
        continue;
      order.push_back(p);
      for (const HierarchicalPoint& parent : HierarchicalParents(p, boundary))
        stack.push_back(parent);
    }
    const std::int64_t total = grid.GetNumberOfPoints() + static_cast<std::int64_t>(fresh.size());
    if (total + static_cast<std::int64_t>(order.size()) > maxPoints)
      break;
    added.insert(pending.begin(), pending.end());
    fresh.insert(fresh.end(), order.begin(), order.end());
  }
  if (fresh.empty())
  {
    return grid;
  }

  // Old nodes keep their values (the interpolant's there), new nodes get f's.
  std::vector<double> xyz(3 * fresh.size()), values(fresh.size());
  const Bounds& b = grid.GetBounds();
  for (std::size_t n = 0; n < fresh.size(); ++n)
    for (int d = 0; d < 3; ++d)
    {
      const double unit = std::ldexp(static_cast<double>(fresh[n].Index[d]), -fresh[n].Level[d]);
      xyz[3 * n + d] = unit == 1.0 ? b[2 * d + 1] : b[2 * d] + unit * (b[2 * d + 1] - b[2 * d]);
    }
  f(xyz.data(), static_cast<std::int64_t>(fresh.size()), values.data());
  for (std::size_t n = 0; n < fresh.size(); ++n)
    if (!std::isfinite(values[n]))
    {
      std::ostringstream message;
      message << "the function returned " << values[n] << " at node (" << xyz[3 * n] << ", "
              << xyz[3 * n + 1] << ", " << xyz[3 * n + 2] << "); sparse grid values must be finite";
      throw std::invalid_argument(message.str());
    }
  std::vector<HierarchicalPoint> points;
  ForEachPoint(layout, [&](std::int64_t, const HierarchicalPoint& p) { points.push_back(p); });
  const SparseGrid nodal = grid.NodalGrid(threads);
  std::vector<double> all(
    nodal.GetCoefficients(), nodal.GetCoefficients() + nodal.GetNumberOfPoints());
  points.insert(points.end(), fresh.begin(), fresh.end());
  all.insert(all.end(), values.begin(), values.end());
  SparseGrid refined =
    SparseGrid::FromPoints(points, all, grid.GetBounds(), boundary, grid.GetValueName());
  refined.Hierarchize(threads);
  return refined;
}

} // namespace sparsegrid
