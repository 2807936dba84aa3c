/**
 * @file sgLayout.h
 * @brief Which subspaces a regular 3D sparse grid of level n holds and where their coefficients
 * live.
 *
 * Level convention: a 1D hat of level l >= 1 and odd index i is phi(2^l x - i); a regular grid of
 * level n holds every subspace W_l with l1 + l2 + l3 <= n + 2, so its finest 1D mesh width is 2^-n
 * (SG++ regular(n), Tasmanian depth n-1; Hopf and Ertl's "level 12" is n = 11). Grids "with
 * boundary" add level 0 in each dimension: the two hats 1-x and x (index 0 and 1). Level 0 counts
 * as level 1 in the sum, as in SG++'s linear boundary grids, so the boundary faces carry 2D sparse
 * grids of the same level.
 *
 * Coefficients are stored subspace by subspace, each subspace contiguous with x running fastest.
 * See docs/METHOD.md (Sparse grids).
 */
#ifndef sgLayout_h
#define sgLayout_h

#include <array>
#include <cstdint>
#include <vector>

namespace sparsegrid
{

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

/// One subspace W_l with its coefficient block.
struct Subspace
{
  std::array<int, 3> Level;
  std::array<std::int64_t, 3> Extent; ///< hats per dimension
  std::int64_t Offset;                ///< index of its first coefficient
  std::int64_t Size;                  ///< Extent[0] * Extent[1] * Extent[2]
};

class Layout
{
public:
  /// @throws std::invalid_argument for a level outside [MinLevel, MaxLevel].
  Layout(int level, bool boundary);

  /// Coefficient count of a grid, computed without building it.
  /// @throws std::invalid_argument for a level outside [MinLevel, MaxLevel].
  static std::int64_t CountPoints(int level, bool boundary);

  int GetLevel() const { return this->Level; }
  bool HasBoundary() const { return this->Boundary; }
  int GetMinLevel() const { return this->Boundary ? 0 : 1; }
  std::int64_t GetNumberOfPoints() const { return this->NumberOfPoints; }
  const std::vector<Subspace>& GetSubspaces() const { return this->Subspaces; }

  /// Index into GetSubspaces() of W_(l1,l2,l3), or -1 when the grid does not hold it.
  int Find(int l1, int l2, int l3) const;

  /// Index of the subspace that holds coefficient k.
  int SubspaceOf(std::int64_t k) const;

  /// Unit-cube coordinates of the node of coefficient k.
  void UnitPoint(std::int64_t k, double xyz[3]) const;

private:
  int Level;
  bool Boundary;
  std::int64_t NumberOfPoints = 0;
  std::vector<Subspace> Subspaces;
  std::vector<int> Lookup; ///< (Level+1)^3 table of subspace indices
};

} // namespace sparsegrid

#endif
