#include "sgLayout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sparsegrid
{

namespace
{
void CheckLevel(int level)
{
  if (level < MinLevel || level > MaxLevel)
  {
    throw std::invalid_argument("sparse grid level " + std::to_string(level) + " is outside [" +
      std::to_string(MinLevel) + ", " + std::to_string(MaxLevel) + "]");
  }
}

/// Calls visit(l1, l2, l3) for every subspace of the grid, in storage order: coarse selection sums
/// first, then lexicographic.
template <typename Visit>
void ForEachSubspace(int level, bool boundary, Visit&& visit)
{
  const int lmin = boundary ? 0 : 1;
  for (int sum = 3; sum <= level + 2; ++sum)
  {
    for (int l1 = lmin; l1 <= level; ++l1)
    {
      for (int l2 = lmin; l2 <= level; ++l2)
      {
        for (int l3 = lmin; l3 <= level; ++l3)
        {
          if (SelectionLevel(l1) + SelectionLevel(l2) + SelectionLevel(l3) == sum)
          {
            visit(l1, l2, l3);
          }
        }
      }
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
std::int64_t Layout::CountPoints(int level, bool boundary)
{
  CheckLevel(level);
  std::int64_t count = 0;
  ForEachSubspace(level, boundary,
    [&](int l1, int l2, int l3)
    { count += FunctionsOfLevel(l1) * FunctionsOfLevel(l2) * FunctionsOfLevel(l3); });
  return count;
}

//------------------------------------------------------------------------------
Layout::Layout(int level, bool boundary)
  : Level(level)
  , Boundary(boundary)
{
  CheckLevel(level);
  const int side = level + 1;
  this->Lookup.assign(static_cast<std::size_t>(side) * side * side, -1);
  ForEachSubspace(level, boundary,
    [&](int l1, int l2, int l3)
    {
      Subspace s;
      s.Level = { l1, l2, l3 };
      s.Extent = { FunctionsOfLevel(l1), FunctionsOfLevel(l2), FunctionsOfLevel(l3) };
      s.Offset = this->NumberOfPoints;
      s.Size = s.Extent[0] * s.Extent[1] * s.Extent[2];
      this->NumberOfPoints += s.Size;
      this->Lookup[(static_cast<std::size_t>(l3) * side + l2) * side + l1] =
        static_cast<int>(this->Subspaces.size());
      this->Subspaces.push_back(s);
    });
}

//------------------------------------------------------------------------------
int Layout::Find(int l1, int l2, int l3) const
{
  const int side = this->Level + 1;
  if (l1 < 0 || l2 < 0 || l3 < 0 || l1 >= side || l2 >= side || l3 >= side)
  {
    return -1;
  }
  return this->Lookup[(static_cast<std::size_t>(l3) * side + l2) * side + l1];
}

//------------------------------------------------------------------------------
int Layout::SubspaceOf(std::int64_t k) const
{
  if (k < 0 || k >= this->NumberOfPoints)
  {
    throw std::out_of_range("coefficient index " + std::to_string(k) + " is outside [0, " +
      std::to_string(this->NumberOfPoints) + ")");
  }
  auto it = std::upper_bound(this->Subspaces.begin(), this->Subspaces.end(), k,
    [](std::int64_t value, const Subspace& s) { return value < s.Offset; });
  return static_cast<int>(it - this->Subspaces.begin()) - 1;
}

//------------------------------------------------------------------------------
void Layout::UnitPoint(std::int64_t k, double xyz[3]) const
{
  const Subspace& s = this->Subspaces[this->SubspaceOf(k)];
  std::int64_t rest = k - s.Offset;
  for (int d = 0; d < 3; ++d)
  {
    const std::int64_t j = rest % s.Extent[d];
    rest /= s.Extent[d];
    xyz[d] = std::ldexp(static_cast<double>(NodeIndex(s.Level[d], j)), -s.Level[d]);
  }
}

} // namespace sparsegrid
