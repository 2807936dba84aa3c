#include "sgLayout.h"

#include "sgHatTree.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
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
std::vector<HierarchicalPoint> HierarchicalParents(const HierarchicalPoint& p, bool boundary)
{
  std::vector<HierarchicalPoint> parents;
  for (int d = 0; d < 3; ++d)
  {
    HierarchicalPoint parent = p;
    parent.Level[d] = p.Level[d] - 1;
    const std::int64_t i = p.Index[d];
    if (p.Level[d] >= 2)
    {
      parent.Index[d] = ((i - 1) / 2) % 2 == 1 ? (i - 1) / 2 : (i + 1) / 2;
      parents.push_back(parent);
    }
    else if (p.Level[d] == 1 && boundary)
    {
      for (const std::int64_t index : { 0, 1 })
      {
        parent.Index[d] = index;
        parents.push_back(parent);
      }
    }
  }
  return parents;
}

//------------------------------------------------------------------------------
std::string DescribePoint(const HierarchicalPoint& p)
{
  std::ostringstream text;
  text << "(level " << p.Level[0] << ' ' << p.Level[1] << ' ' << p.Level[2] << ", index "
       << p.Index[0] << ' ' << p.Index[1] << ' ' << p.Index[2] << ')';
  return text.str();
}

//------------------------------------------------------------------------------
HatSet::HatSet(std::vector<HatNumbers> hats)
  : Hats(std::move(hats))
{
  std::size_t size = 4;
  while (size < 2 * this->Hats.size())
  {
    size *= 2;
  }
  this->Slots.assign(size, Empty);
  this->Mask = size - 1;
  for (std::size_t k = 0; k < this->Hats.size(); ++k)
  {
    const HatNumbers& h = this->Hats[k];
    std::uint64_t slot = Hash(h[0], h[1], h[2]) & this->Mask;
    while (this->Slots[slot] != Empty)
    {
      slot = (slot + 1) & this->Mask;
    }
    this->Slots[slot] = static_cast<std::uint32_t>(k);
  }
}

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
  ForEachSubspace(level, boundary,
    [&](int l1, int l2, int l3)
    {
      Subspace s;
      s.Level = { l1, l2, l3 };
      s.Extent = { FunctionsOfLevel(l1), FunctionsOfLevel(l2), FunctionsOfLevel(l3) };
      s.Offset = this->NumberOfPoints;
      s.Size = s.Extent[0] * s.Extent[1] * s.Extent[2];
      this->NumberOfPoints += s.Size;
      this->Subspaces.push_back(s);
    });
  this->Index();
}

//------------------------------------------------------------------------------
void Layout::Index()
{
  this->MaxLevels = { 0, 0, 0 };
  for (const Subspace& s : this->Subspaces)
  {
    for (int d = 0; d < 3; ++d)
    {
      this->MaxLevels[d] = std::max(this->MaxLevels[d], s.Level[d]);
    }
  }
  const int side = 1 + *std::max_element(this->MaxLevels.begin(), this->MaxLevels.end());
  this->Side = side;
  this->Lookup.assign(static_cast<std::size_t>(side) * side * side, -1);
  for (std::size_t s = 0; s < this->Subspaces.size(); ++s)
  {
    const auto& l = this->Subspaces[s].Level;
    this->Lookup[(static_cast<std::size_t>(l[2]) * side + l[1]) * side + l[0]] =
      static_cast<int>(s);
  }
}

//------------------------------------------------------------------------------
int Layout::GetLevel() const
{
  if (!this->IsRegular())
  {
    throw std::logic_error("an adaptive grid (a set of " + std::to_string(this->NumberOfPoints) +
      " points) has no single level");
  }
  return this->Level;
}

//------------------------------------------------------------------------------
int Layout::Find(int l1, int l2, int l3) const
{
  const int side = this->Side;
  if (l1 < 0 || l2 < 0 || l3 < 0 || l1 >= side || l2 >= side || l3 >= side)
  {
    return -1;
  }
  return this->Lookup[(static_cast<std::size_t>(l3) * side + l2) * side + l1];
}

//------------------------------------------------------------------------------
std::int64_t Layout::Find(const HierarchicalPoint& point) const
{
  const int s = this->Find(point.Level[0], point.Level[1], point.Level[2]);
  if (s < 0)
  {
    return -1;
  }
  std::uint32_t j[3];
  for (int d = 0; d < 3; ++d)
  {
    const std::int64_t hat = HatOfIndex(point.Level[d], point.Index[d]);
    if (hat < 0 || hat >= this->Subspaces[s].Extent[d])
    {
      return -1;
    }
    j[d] = static_cast<std::uint32_t>(hat);
  }
  return this->Coefficient(s, j[0], j[1], j[2]);
}

//------------------------------------------------------------------------------
HatNumbers Layout::NumbersOf(int s, std::int64_t local) const
{
  const Subspace& sub = this->Subspaces[s];
  if (sub.Hats)
  {
    return sub.Hats->GetHats()[local];
  }
  HatNumbers j;
  for (int d = 0; d < 3; ++d)
  {
    j[d] = static_cast<std::uint32_t>(local % sub.Extent[d]);
    local /= sub.Extent[d];
  }
  return j;
}

//------------------------------------------------------------------------------
HierarchicalPoint Layout::Point(std::int64_t k) const
{
  const int s = this->SubspaceOf(k);
  const Subspace& sub = this->Subspaces[s];
  const HatNumbers j = this->NumbersOf(s, k - sub.Offset);
  HierarchicalPoint point{ sub.Level, {} };
  for (int d = 0; d < 3; ++d)
  {
    point.Index[d] = NodeIndex(sub.Level[d], j[d]);
  }
  return point;
}

//------------------------------------------------------------------------------
const HatTree& Layout::GetHatTree() const
{
  if (!this->Tree)
    throw std::logic_error("a regular grid has no hat tree");
  return *this->Tree;
}

//------------------------------------------------------------------------------
double Layout::GetIndexBytes() const
{
  double bytes = this->Tree ? this->Tree->GetBytes() : 0.0;
  for (const auto& set : this->HatSets)
  {
    bytes += set->GetBytes();
  }
  return bytes;
}

//------------------------------------------------------------------------------
std::int64_t Layout::FindOrphan() const
{
  std::int64_t orphan = -1;
  for (std::int64_t k = 0; k < this->NumberOfPoints && orphan < 0; ++k)
  {
    for (const HierarchicalPoint& parent : HierarchicalParents(this->Point(k), this->Boundary))
    {
      if (this->Find(parent) < 0)
      {
        orphan = k;
        break;
      }
    }
  }
  return orphan;
}

//------------------------------------------------------------------------------
Layout Layout::RegularIfComplete() const
{
  int level = MinLevel;
  for (const Subspace& s : this->Subspaces)
  {
    if (!s.IsComplete())
    {
      return *this;
    }
    const int sum =
      SelectionLevel(s.Level[0]) + SelectionLevel(s.Level[1]) + SelectionLevel(s.Level[2]);
    level = std::max(level, sum - 2);
  }
  if (level > MaxLevel)
  {
    return *this;
  }
  std::size_t regular = 0;
  ForEachSubspace(level, this->Boundary, [&](int, int, int) { ++regular; });
  return regular == this->Subspaces.size() ? Layout(level, this->Boundary) : *this;
}

//------------------------------------------------------------------------------
Layout Layout::Finish()
{
  this->Index();
  this->Closed = this->FindOrphan() < 0;
  Layout layout = this->RegularIfComplete();
  if (!layout.IsRegular())
    layout.Tree = std::make_shared<const HatTree>(layout);
  return layout;
}

//------------------------------------------------------------------------------
void Layout::AddSubspace(
  const std::array<int, 3>& level, std::int64_t count, std::vector<HatNumbers> hats)
{
  Subspace s;
  s.Level = level;
  s.Extent = { FunctionsOfLevel(level[0]), FunctionsOfLevel(level[1]), FunctionsOfLevel(level[2]) };
  s.Offset = this->NumberOfPoints;
  s.Size = count;
  if (s.Size != SubspaceSize(level))
  {
    this->HatSets.push_back(std::make_shared<const HatSet>(std::move(hats)));
    s.Hats = this->HatSets.back().get();
  }
  this->NumberOfPoints += s.Size;
  this->Subspaces.push_back(s);
}

//------------------------------------------------------------------------------
Layout Layout::FromRecords(
  const std::vector<SubspaceRecord>& records, const std::vector<HatNumbers>& hats, bool boundary)
{
  if (records.empty())
  {
    throw std::invalid_argument("a sparse grid needs at least one subspace");
  }
  auto key = [](const std::array<int, 3>& l)
  {
    return std::make_tuple(
      SelectionLevel(l[0]) + SelectionLevel(l[1]) + SelectionLevel(l[2]), l[0], l[1], l[2]);
  };
  Layout layout;
  layout.Boundary = boundary;
  std::size_t next = 0; // the next hat of an incomplete subspace
  for (std::size_t r = 0; r < records.size(); ++r)
  {
    const auto& l = records[r].Level;
    const std::string which = "subspace " + std::to_string(r) + " (level " + std::to_string(l[0]) +
      ' ' + std::to_string(l[1]) + ' ' + std::to_string(l[2]) + ")";
    for (int d = 0; d < 3; ++d)
    {
      if (l[d] < (boundary ? 0 : MinLevel) || l[d] > MaxLevel)
        throw std::invalid_argument(which + " has a level outside [" +
          std::to_string(boundary ? 0 : MinLevel) + ", " + std::to_string(MaxLevel) + "]");
    }
    if (r > 0 && !(key(records[r - 1].Level) < key(l)))
    {
      throw std::invalid_argument(which + " is out of storage order or repeated");
    }
    const std::int64_t full = SubspaceSize(l); // -1: beyond any count
    const std::int64_t count = records[r].Count;
    if (count < 1 || (full > 0 && count > full))
    {
      throw std::invalid_argument(which + " holds " + std::to_string(count) +
        " hats, outside [1, " + std::to_string(full) + "]");
    }
    std::vector<HatNumbers> own;
    if (count != full)
    {
      if (hats.size() - next < static_cast<std::size_t>(count))
      {
        throw std::invalid_argument(which + " needs more hat numbers than are given");
      }
      own.assign(hats.begin() + next, hats.begin() + next + count);
      next += static_cast<std::size_t>(count);
      auto order = [](const HatNumbers& h) { return std::make_tuple(h[2], h[1], h[0]); };
      for (std::size_t k = 0; k < own.size(); ++k)
      {
        for (int d = 0; d < 3; ++d)
          if (own[k][d] >= FunctionsOfLevel(l[d]))
            throw std::invalid_argument(which + ": hat number " + std::to_string(own[k][d]) +
              " along " + "xyz"[d] + " is not below " + std::to_string(FunctionsOfLevel(l[d])));
        if (k > 0 && !(order(own[k - 1]) < order(own[k])))
          throw std::invalid_argument(which + ": its hats are out of order or repeated");
      }
    }
    layout.AddSubspace(l, count, std::move(own));
  }
  if (next != hats.size())
  {
    throw std::invalid_argument(std::to_string(hats.size() - next) + " hat numbers are left over");
  }
  return layout.Finish();
}

//------------------------------------------------------------------------------
std::vector<SubspaceRecord> Layout::GetRecords() const
{
  std::vector<SubspaceRecord> records;
  for (const Subspace& s : this->Subspaces)
  {
    records.push_back({ s.Level, s.Size });
  }
  return records;
}

//------------------------------------------------------------------------------
std::vector<HatNumbers> Layout::GetIncompleteHats() const
{
  std::vector<HatNumbers> hats;
  for (const auto& set : this->HatSets)
  {
    hats.insert(hats.end(), set->GetHats().begin(), set->GetHats().end());
  }
  return hats;
}

//------------------------------------------------------------------------------
Layout Layout::FromPoints(
  const std::vector<HierarchicalPoint>& points, bool boundary, std::vector<std::int64_t>& position)
{
  if (points.empty())
  {
    throw std::invalid_argument("a sparse grid needs at least one point");
  }
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    const std::string reason = InvalidPointReason(points[k], boundary);
    if (!reason.empty())
    {
      throw std::invalid_argument(
        "point " + std::to_string(k) + ' ' + DescribePoint(points[k]) + ": " + reason);
    }
  }
  // Storage order: selection sum, levels lexicographic, then hat numbers with x fastest.
  auto key = [&](std::size_t k)
  {
    const HierarchicalPoint& p = points[k];
    const int sum =
      SelectionLevel(p.Level[0]) + SelectionLevel(p.Level[1]) + SelectionLevel(p.Level[2]);
    return std::make_tuple(
      sum, p.Level[0], p.Level[1], p.Level[2], p.Index[2], p.Index[1], p.Index[0]);
  };
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b) { return key(a) < key(b) || (key(a) == key(b) && a < b); });
  position.assign(points.size(), 0);
  for (std::size_t r = 0; r < order.size(); ++r)
  {
    if (r > 0 && key(order[r]) == key(order[r - 1]))
    {
      throw std::invalid_argument("point " + std::to_string(order[r]) + ' ' +
        DescribePoint(points[order[r]]) + " repeats point " + std::to_string(order[r - 1]));
    }
    position[order[r]] = static_cast<std::int64_t>(r);
  }

  Layout layout;
  layout.Boundary = boundary;
  for (std::size_t begin = 0; begin < order.size();)
  {
    const auto& level = points[order[begin]].Level;
    std::size_t end = begin;
    std::vector<HatNumbers> hats;
    for (; end < order.size() && points[order[end]].Level == level; ++end)
    {
      const HierarchicalPoint& p = points[order[end]];
      hats.push_back({ static_cast<std::uint32_t>(HatOfIndex(p.Level[0], p.Index[0])),
        static_cast<std::uint32_t>(HatOfIndex(p.Level[1], p.Index[1])),
        static_cast<std::uint32_t>(HatOfIndex(p.Level[2], p.Index[2])) });
    }
    layout.AddSubspace(level, static_cast<std::int64_t>(end - begin), std::move(hats));
    begin = end;
  }
  return layout.Finish();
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
  const HierarchicalPoint p = this->Point(k);
  for (int d = 0; d < 3; ++d)
  {
    xyz[d] = std::ldexp(static_cast<double>(p.Index[d]), -p.Level[d]);
  }
}

} // namespace sparsegrid
