/**
 * @file sgRayWalker.h
 * @brief Exact incremental evaluation of a sparse grid along a ray, as a sequence of cubics.
 *
 * Along a ray the interpolant is a cubic in the distance between consecutive crossings of the
 * dyadic planes x_d = m 2^-L (L: the finest kept level of axis d in the current block). The walker
 * visits those crossings in order; at a crossing of a plane of level L in axis d only the hats of
 * levels >= L of that axis change (a hat's peak at level L, hat indices above), so it updates the
 * cubic by the difference of the changed terms only. On a point set it visits only the planes
 * where some hat of the grid has a kink: across the others every hat the grid holds stays one
 * linear piece, so the cubic goes on and the skipped hats (absent ones) are caught up lazily. The
 * cubic is kept in coordinates local to the current piece (a Taylor shift per crossing keeps the
 * numbers small) and recomputed from scratch on entering a block with other terms than the last and
 * after every `ReseedInterval` crossings, so rounding cannot accumulate beyond that many updates:
 * the result equals direct evaluation to rounding at any ray length.
 *
 * Blocks of the BlockTable set which subspaces are summed (level of detail) and may be skipped
 * whole (empty space). Values are those of the BlockTable's f_eps.
 * See docs/METHOD.md (Incremental evaluation along rays).
 */
#ifndef sgRayWalker_h
#define sgRayWalker_h

#include "sgBlockTable.h"
#include "sgCubic.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace sparsegrid
{

/// What the walkers of one block table share: every subspace split into terms with one hat per
/// axis (a boundary level gives two: slots 0 and 1 are the hats 1-u and u of level 0, slot l + 1 is
/// level l >= 1), seen from each axis d (the others are d + 1 and d + 2 mod 3), each term one
/// record so that an update reads one cache line per term; and for every kept set of the table its
/// terms per axis, finest level of that axis first, so a walker switches sets in O(1). Terms of a
/// point set's incomplete subspaces are kept apart: their coefficients are looked up (0 where a
/// hat is absent).
class WalkTerms
{
public:
  static constexpr int MaxSlots = MaxLevel + 2;

  /// One term seen from axis d: its coefficient is Alpha[Offset + StrideD j_d + Stride1 j_d+1 +
  /// Stride2 j_d+2] with j the hat indices of its slots.
  struct Term
  {
    std::int64_t Offset;                    ///< first coefficient of its subspace
    std::int64_t StrideD, Stride1, Stride2; ///< coefficient strides of the hat indices
    std::int32_t SlotD, Slot1, Slot2;
  };
  struct Arrays
  {
    std::vector<Term> Terms;
    std::vector<const HatSet*> Hats; ///< the hats an incomplete subspace holds, else null
    /// Smallest and largest hat number of an incomplete subspace along axes d, d + 1, d + 2 (as
    /// pairs): a term outside them is absent without a lookup.
    std::vector<std::array<std::uint32_t, 6>> Range;
  };
  /// Terms per axis, finest level of that axis first, with Changed[d][L] the number of terms of
  /// axis level >= L and Slots[d][L] the slots of axes d + 1 and d + 2 those terms use (one past
  /// the largest), so a crossing computes only the slot values it needs.
  struct TermList
  {
    std::array<std::vector<std::int32_t>, 3> Terms;
    std::array<std::array<int, MaxSlots + 1>, 3> Changed;
    std::array<std::array<std::array<int, 2>, MaxSlots + 1>, 3> Slots;
  };
  struct Set
  {
    TermList Complete, Incomplete;
    std::array<int, 3> Finest; ///< finest level of its terms per axis
  };

  WalkTerms(const SparseGrid& grid, std::shared_ptr<const BlockTable> table);

  const BlockTable& GetTable() const { return *this->Table; }
  const std::shared_ptr<const BlockTable>& GetSharedTable() const { return this->Table; }
  const Arrays& GetArrays(int axis) const { return this->ByAxis[axis]; }
  const Set& GetSet(std::int32_t set) const { return this->Sets[static_cast<std::size_t>(set)]; }

  /// True when every plane x_axis = m 2^-level is a kink of some hat (always on a regular grid).
  bool EveryPlaneKinks(int axis, int level) const { return this->Kinks[axis][level].empty(); }
  /// Otherwise the planes m, ascending, where a hat of axis level <= `level` has a kink (the ends
  /// and the peak of its support). The interpolant is smooth across the other planes, so the walker
  /// skips them.
  const std::vector<std::int64_t>& GetKinks(int axis, int level) const
  {
    return this->Kinks[axis][level];
  }

private:
  void FindKinks(const SparseGrid& grid);

  std::shared_ptr<const BlockTable> Table;
  std::array<Arrays, 3> ByAxis;
  std::vector<Set> Sets;
  std::array<std::array<std::vector<std::int64_t>, MaxLevel + 1>, 3> Kinks;
};

class RayWalker
{
public:
  /// Crossings between two recomputations of the cubic from all its terms.
  static constexpr int ReseedInterval = 256;

  /// The grid and terms must outlive the walker. One walker per thread (it holds scratch state).
  RayWalker(const SparseGrid& grid, const WalkTerms& terms);

  /// Walks the world-space ray p(s) = origin + s * direction over [s0, s1] (inside the grid's box).
  /// For each piece [s, s + h] (h > 0) of a block that `skip(block)` does not reject, in order,
  /// calls `piece(s, h, cubic)` with f_eps(p(s + t)) = cubic(t) for t in [0, h]; stops when it
  /// returns false. Returns the number of pieces visited.
  template <class Skip, class Piece>
  std::int64_t Walk(const double origin[3], const double direction[3], double s0, double s1,
    Skip&& skip, Piece&& piece);

private:
  static constexpr int MaxSlots = WalkTerms::MaxSlots;

  void SetCells(const std::array<std::int64_t, 3>& cells);
  void SetCell(int axis, std::int64_t cell);
  /// Value at u and slope of the axis's first `count` slots.
  void SlotValues(int axis, int count, double u, double* v, double* g) const;
  Cubic Seed(const double u[3]) const;
  /// Crosses plane m of the axis's finest level at s, from the cell before it to the one after.
  void Cross(int axis, std::int64_t plane, double s, Cubic& cubic);
  /// The next plane with a kink inside the block (sets NextPlane), or infinity.
  double NextCrossing(int axis);

  const double* Alpha;
  const WalkTerms& Terms;
  const BlockTable& Table;
  std::array<double, 6> GridBounds;

  // The current ray (unit coordinates u_d = A_d + s B_d) and block.
  std::array<double, 3> A, B;
  const WalkTerms::Set* Current = nullptr;
  std::int32_t CurrentSet = -1;
  std::array<int, 3> Finest;
  std::array<std::int64_t, 3> Cell, CellMin, CellMax, NextPlane;
  // The active linear piece of every slot: value K0 + K1 u at unit coordinate u, hat index J.
  std::array<std::array<double, MaxSlots>, 3> K0, K1;
  std::array<std::array<std::int64_t, MaxSlots>, 3> J;
};

//------------------------------------------------------------------------------
template <class Skip, class Piece>
std::int64_t RayWalker::Walk(const double origin[3], const double direction[3], double s0,
  double s1, Skip&& skip, Piece&& piece)
{
  for (int d = 0; d < 3; ++d)
  {
    const double extent = this->GridBounds[2 * d + 1] - this->GridBounds[2 * d];
    this->A[d] = (origin[d] - this->GridBounds[2 * d]) / extent;
    this->B[d] = direction[d] / extent;
  }
  const int level = this->Table.GetBlockLevel();
  const std::int64_t perAxis = this->Table.GetBlocksPerAxis();
  // The block DDA: block cell per axis, entered at s0.
  std::array<std::int64_t, 3> block;
  auto planeAt = [this](int d, std::int64_t m, int L)
  { return (std::ldexp(static_cast<double>(m), -L) - this->A[d]) / this->B[d]; };
  auto cellAt = [&](int d, double s, int L, std::int64_t lo, std::int64_t hi)
  {
    const double u = this->A[d] + s * this->B[d];
    std::int64_t c = static_cast<std::int64_t>(std::floor(std::ldexp(u, L)));
    // Agree with planeAt, so that a ray starting on a plane is in the cell it enters.
    if (this->B[d] > 0.0 && planeAt(d, c + 1, L) <= s)
      ++c;
    else if (this->B[d] < 0.0 && planeAt(d, c, L) <= s)
      --c;
    return std::min(hi, std::max(lo, c));
  };
  for (int d = 0; d < 3; ++d)
    block[d] = cellAt(d, s0, level, 0, perAxis - 1);

  std::int64_t pieces = 0;
  double s = s0;
  Cubic cubic = { 0.0, 0.0, 0.0, 0.0 };
  bool live = false; // cubic and cells hold at s, left by the previous (walked) block
  int sinceSeed = 0;
  // An axis whose block index would leave the grid before s1 (rounding at the exit face) stays in
  // its last block.
  std::array<bool, 3> done = { false, false, false };
  while (s < s1)
  {
    double exit = s1;
    std::array<double, 3> next;
    for (int d = 0; d < 3; ++d)
    {
      next[d] = done[d]    ? s1
        : this->B[d] > 0.0 ? planeAt(d, block[d] + 1, level)
        : this->B[d] < 0.0 ? planeAt(d, block[d], level)
                           : s1;
      exit = std::min(exit, next[d]);
    }
    exit = std::max(exit, s);
    const BlockTable::Block& info = this->Table.GetBlock(block[0], block[1], block[2]);
    if (exit > s && !skip(info))
    {
      // A neighbour with the same terms continues the walk; any other block starts afresh.
      const bool continues =
        live && info.KeptSet == this->CurrentSet && info.FinestLevel == this->Finest;
      this->CurrentSet = info.KeptSet;
      this->Current = &this->Terms.GetSet(info.KeptSet);
      this->Finest = info.FinestLevel;
      std::array<std::int64_t, 3> cells;
      for (int d = 0; d < 3; ++d)
      {
        const int L = this->Finest[d];
        this->CellMin[d] = L >= level ? block[d] << (L - level) : block[d] >> (level - L);
        this->CellMax[d] = L >= level ? ((block[d] + 1) << (L - level)) - 1 : this->CellMin[d];
        cells[d] = continues ? std::min(this->CellMax[d], std::max(this->CellMin[d], this->Cell[d]))
                             : cellAt(d, s, L, this->CellMin[d], this->CellMax[d]);
      }
      double u[3];
      if (continues)
      {
        for (int d = 0; d < 3; ++d)
          if (cells[d] != this->Cell[d])
            this->Cross(d, this->B[d] > 0.0 ? cells[d] : cells[d] + 1, s, cubic);
      }
      else
      {
        this->SetCells(cells);
        for (int d = 0; d < 3; ++d)
          u[d] = this->A[d] + s * this->B[d];
        cubic = this->Seed(u);
        sinceSeed = 0;
      }
      double t = s;
      std::array<double, 3> fine;
      for (int d = 0; d < 3; ++d)
        fine[d] = this->NextCrossing(d);
      while (true)
      {
        const double crossing = std::max(t, std::min({ exit, fine[0], fine[1], fine[2] }));
        const double h = crossing - t;
        if (h > 0.0)
        {
          ++pieces;
          if (!piece(t, h, cubic))
            return pieces;
          // Taylor shift to the new origin.
          cubic[0] += h * (cubic[1] + h * (cubic[2] + h * cubic[3]));
          cubic[1] += h * (2.0 * cubic[2] + 3.0 * h * cubic[3]);
          cubic[2] += 3.0 * h * cubic[3];
        }
        t = crossing;
        if (t >= exit)
          break;
        for (int d = 0; d < 3; ++d)
          if (fine[d] <= t)
          {
            this->Cross(d, this->NextPlane[d], t, cubic);
            fine[d] = this->NextCrossing(d);
          }
        if (++sinceSeed == ReseedInterval)
        {
          for (int d = 0; d < 3; ++d)
            u[d] = this->A[d] + t * this->B[d];
          cubic = this->Seed(u);
          sinceSeed = 0;
        }
      }
      live = true;
    }
    else
      live = false;
    if (exit >= s1)
      break;
    for (int d = 0; d < 3; ++d)
      if (!done[d] && next[d] <= exit)
      {
        const std::int64_t to = block[d] + (this->B[d] > 0.0 ? 1 : -1);
        if (to < 0 || to >= perAxis)
          done[d] = true;
        else
          block[d] = to;
      }
    s = exit;
  }
  return pieces;
}

} // namespace sparsegrid

#endif
