/**
 * @file sgLayout.h
 * @brief Which subspaces a 3D sparse grid holds, which hats of each, and where their coefficients
 * live: a regular grid of level n, or any set of hierarchical points (an adaptive grid).
 *
 * Level convention: a 1D hat of level l >= 1 and odd index i is phi(2^l x - i); a regular grid of
 * level n holds every subspace W_l with l1 + l2 + l3 <= n + 2, so its finest 1D mesh width is 2^-n
 * (SG++ regular(n), Tasmanian depth n-1; Hopf and Ertl's "level 12" is n = 11). Grids "with
 * boundary" add level 0 in each dimension: the two hats 1-x and x (index 0 and 1). Level 0 counts
 * as level 1 in the sum, as in SG++'s linear boundary grids, so the boundary faces carry 2D sparse
 * grids of the same level.
 *
 * Coefficients are stored subspace by subspace, each subspace contiguous with x running fastest.
 * A regular grid holds every hat of its subspaces, so a coefficient's place is index arithmetic.
 * A point set (Layout::FromPoints) keeps the same order of subspaces: a subspace it holds
 * completely is stored as in a regular grid; an incomplete one stores its hats' numbers, sorted
 * with x fastest, and a hash table to find them. Memory is proportional to the points.
 * See docs/METHOD.md (Sparse grids; Adaptive grids).
 */
#ifndef sgLayout_h
#define sgLayout_h

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sparsegrid
{

class HatTree;

constexpr int MinLevel = 1;
constexpr int MaxLevel = 30;

/// Hats of 1D level l: the two boundary hats at level 0, 2^(l-1) interior hats above.
inline std::int64_t FunctionsOfLevel(int l)
{
  return l == 0 ? 2 : std::int64_t(1) << (l - 1);
}

/// Level l as counted in the selection |l|_1 <= n + 2: the boundary level 0 counts as 1.
inline int SelectionLevel(int l)
{
  return l == 0 ? 1 : l;
}

/// Position index i of the j-th hat of level l (its node is i / 2^l).
inline std::int64_t NodeIndex(int l, std::int64_t j)
{
  return l == 0 ? j : 2 * j + 1;
}

/// Hats in the whole subspace of these levels, or -1 when that is 2^62 or more (levels up to 30
/// per axis give up to 2^87: no grid holds such a subspace whole, and the product would overflow).
inline std::int64_t SubspaceSize(const std::array<int, 3>& levels)
{
  int exponent = 0;
  for (int l : levels)
    exponent += l == 0 ? 1 : l - 1;
  return exponent >= 62 ? -1 : std::int64_t(1) << exponent;
}

/// Position of a hat inside its level: j with NodeIndex(l, j) == i.
inline std::int64_t HatOfIndex(int l, std::int64_t i)
{
  return l == 0 ? i : (i - 1) / 2;
}

/// One hat: per dimension a level (0: the boundary hats, index 0 is 1 - x and index 1 is x;
/// l >= 1: odd index 1 .. 2^l - 1 with node i / 2^l).
struct HierarchicalPoint
{
  std::array<int, 3> Level;
  std::array<std::int64_t, 3> Index;
};

/// Empty when `point` is a hat of a grid with (or without) boundary, else why it is not.
std::string InvalidPointReason(const HierarchicalPoint& point, bool boundary);

/// The hierarchical parents of a hat along every axis: along an axis of level l >= 2 the hat of
/// level l - 1 whose support holds it; of level 1 the two boundary hats (with boundary only).
std::vector<HierarchicalPoint> HierarchicalParents(const HierarchicalPoint& point, bool boundary);

/// "(level l1 l2 l3, index i1 i2 i3)", for messages.
std::string DescribePoint(const HierarchicalPoint& point);

/// Hat numbers (j1, j2, j3) inside a subspace.
using HatNumbers = std::array<std::uint32_t, 3>;

/// The hats an incomplete subspace holds: their numbers in storage order (x fastest) and an
/// open-addressing hash table from numbers to positions.
class HatSet
{
public:
  /// `hats` must be sorted in storage order and free of repeats.
  explicit HatSet(std::vector<HatNumbers> hats);

  /// Position of the hat, or -1 when the subspace does not hold it.
  std::int64_t Find(std::uint32_t j1, std::uint32_t j2, std::uint32_t j3) const
  {
    for (std::uint64_t slot = Hash(j1, j2, j3) & this->Mask;; slot = (slot + 1) & this->Mask)
    {
      const std::uint32_t k = this->Slots[slot];
      if (k == Empty)
        return -1;
      const HatNumbers& h = this->Hats[k];
      if (h[0] == j1 && h[1] == j2 && h[2] == j3)
        return k;
    }
  }

  const std::vector<HatNumbers>& GetHats() const { return this->Hats; }

  /// Bytes held by the numbers and the table.
  double GetBytes() const { return 12.0 * this->Hats.size() + 4.0 * this->Slots.size(); }

private:
  static constexpr std::uint32_t Empty = 0xffffffffu;
  static std::uint64_t Hash(std::uint32_t j1, std::uint32_t j2, std::uint32_t j3)
  {
    std::uint64_t h =
      j1 * 0x9e3779b97f4a7c15ULL ^ j2 * 0xc2b2ae3d27d4eb4fULL ^ j3 * 0x165667b19e3779f9ULL;
    return h ^ (h >> 31);
  }

  std::vector<HatNumbers> Hats;
  std::vector<std::uint32_t> Slots;
  std::uint64_t Mask = 0;
};

/// A subspace as files and images record a point set: its levels and how many hats it holds.
struct SubspaceRecord
{
  std::array<int, 3> Level;
  std::int64_t Count;
};

/// One subspace W_l with its coefficient block.
struct Subspace
{
  std::array<int, 3> Level;
  std::array<std::int64_t, 3> Extent; ///< hats per dimension in the whole subspace
  std::int64_t Offset;                ///< index of its first coefficient
  std::int64_t Size; ///< coefficients held: Extent[0] * Extent[1] * Extent[2] if complete
  const HatSet* Hats = nullptr; ///< the hats held by an incomplete subspace, else null

  bool IsComplete() const { return this->Hats == nullptr; }
};

class Layout
{
public:
  /// The regular grid of a level.
  /// @throws std::invalid_argument for a level outside [MinLevel, MaxLevel].
  Layout(int level, bool boundary);

  /// The grid of these hats. position[k] receives the coefficient index of points[k]. A set that
  /// is exactly a regular grid gives that regular layout.
  /// @throws std::invalid_argument for no points, an invalid point or a repeated one (naming it).
  static Layout FromPoints(const std::vector<HierarchicalPoint>& points, bool boundary,
    std::vector<std::int64_t>& position);

  /// The grid that GetRecords() and GetIncompleteHats() describe (as files and images store it).
  /// @throws std::invalid_argument naming what is inconsistent (order, levels, counts, hats).
  static Layout FromRecords(
    const std::vector<SubspaceRecord>& records, const std::vector<HatNumbers>& hats, bool boundary);

  /// Every subspace's levels and hat count, in storage order.
  std::vector<SubspaceRecord> GetRecords() const;
  /// The hat numbers of the incomplete subspaces, one after the other in storage order.
  std::vector<HatNumbers> GetIncompleteHats() const;

  /// Coefficient count of a grid, computed without building it.
  /// @throws std::invalid_argument for a level outside [MinLevel, MaxLevel].
  static std::int64_t CountPoints(int level, bool boundary);

  /// True for the grid of a level; false for a point set that is not one.
  bool IsRegular() const { return this->Level > 0; }
  /// The regular grid's level.
  /// @throws std::logic_error for a point set, which has none.
  int GetLevel() const;
  /// Largest level along each dimension.
  const std::array<int, 3>& GetMaxLevels() const { return this->MaxLevels; }
  /// Largest level of any hat (a regular grid's level): the finest mesh width is
  /// 2^-GetFinestLevel().
  int GetFinestLevel() const
  {
    return std::max({ this->MaxLevels[0], this->MaxLevels[1], this->MaxLevels[2] });
  }
  /// Every hat's hierarchical parents (along each dimension) are in the grid; true for regular
  /// grids. Parents of level l >= 2 are the hat of level l - 1 whose support holds it; the parents
  /// of level 1 are the two boundary hats, in a grid with boundary.
  bool IsClosed() const { return this->Closed; }
  bool HasBoundary() const { return this->Boundary; }
  int GetMinLevel() const { return this->Boundary ? 0 : 1; }
  std::int64_t GetNumberOfPoints() const { return this->NumberOfPoints; }
  const std::vector<Subspace>& GetSubspaces() const { return this->Subspaces; }

  /// Index into GetSubspaces() of W_(l1,l2,l3), or -1 when the grid does not hold it.
  int Find(int l1, int l2, int l3) const;

  /// Index of the subspace that holds coefficient k.
  int SubspaceOf(std::int64_t k) const;

  /// Coefficient index of hat numbers j in subspace s, or -1 when the grid does not hold it.
  std::int64_t Coefficient(int s, std::uint32_t j1, std::uint32_t j2, std::uint32_t j3) const
  {
    const Subspace& sub = this->Subspaces[s];
    if (sub.Hats)
    {
      const std::int64_t k = sub.Hats->Find(j1, j2, j3);
      return k < 0 ? -1 : sub.Offset + k;
    }
    return sub.Offset + j1 + sub.Extent[0] * (j2 + sub.Extent[1] * static_cast<std::int64_t>(j3));
  }

  /// Coefficient index of a hat, or -1 when the grid does not hold it.
  std::int64_t Find(const HierarchicalPoint& point) const;

  /// The hat of coefficient k.
  HierarchicalPoint Point(std::int64_t k) const;

  /// Hat numbers of the `local`-th coefficient of subspace s.
  HatNumbers NumbersOf(int s, std::int64_t local) const;

  /// Unit-cube coordinates of the node of coefficient k.
  void UnitPoint(std::int64_t k, double xyz[3]) const;

  /// The evaluation tree of a point set's hats (sgHatTree.h).
  /// @throws std::logic_error for a regular grid, which needs none.
  const HatTree& GetHatTree() const;

  /// Bytes held besides the coefficients (the hat sets of incomplete subspaces, the tree).
  double GetIndexBytes() const;

  /// The first coefficient whose hat lacks a hierarchical parent (see IsClosed), or -1.
  std::int64_t FindOrphan() const;

private:
  Layout() = default;
  /// Appends a subspace holding `count` hats (`hats` when it is incomplete).
  void AddSubspace(
    const std::array<int, 3>& level, std::int64_t count, std::vector<HatNumbers> hats);
  void Index();
  /// The regular layout with these subspaces when every one is complete, else this one.
  Layout RegularIfComplete() const;
  /// The indexed layout of the subspaces added: regular when it can be, else a point set with its
  /// closedness and tree.
  Layout Finish();

  int Level = 0; ///< 0 for a point set
  bool Boundary = false;
  bool Closed = true;
  std::array<int, 3> MaxLevels = { 0, 0, 0 };
  std::int64_t NumberOfPoints = 0;
  std::vector<Subspace> Subspaces;
  std::vector<std::shared_ptr<const HatSet>> HatSets;
  std::shared_ptr<const HatTree> Tree; ///< point sets only
  int Side = 0;                        ///< levels 0 .. Side-1 along each dimension are looked up
  std::vector<int> Lookup;             ///< Side^3 table of subspace indices
};

/// Calls visit(k, point) for every coefficient k of `layout`, in storage order.
template <typename Visit>
void ForEachPoint(const Layout& layout, Visit&& visit)
{
  const auto& subspaces = layout.GetSubspaces();
  for (int s = 0; s < static_cast<int>(subspaces.size()); ++s)
  {
    const Subspace& sub = subspaces[s];
    HierarchicalPoint point{ sub.Level, {} };
    for (std::int64_t local = 0; local < sub.Size; ++local)
    {
      const HatNumbers j = layout.NumbersOf(s, local);
      for (int d = 0; d < 3; ++d)
      {
        point.Index[d] = NodeIndex(sub.Level[d], j[d]);
      }
      visit(sub.Offset + local, static_cast<const HierarchicalPoint&>(point));
    }
  }
}

} // namespace sparsegrid

#endif
