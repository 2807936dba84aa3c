/**
 * @file sgBlockTable.h
 * @brief Per-block level of detail and value bounds of a sparse grid, for the ray walker.
 *
 * The unit cube is cut into 2^B blocks per axis (B = the block level). For each block the table
 * holds
 * - the subspaces kept there: those holding a hat whose support meets the block (all of them on a
 *   regular grid; on a point set only the subspaces present there); with eps > 0 the subspaces
 *   whose largest |alpha| over the hats whose support meets the block is smallest are dropped while
 *   their sum stays <= eps, either with one
 *   choice for the whole grid (Truncation::Global, the Evaluator's rule) or block by block
 *   (Truncation::Blockwise: a block keeps only what its own coefficients need; the choice is made
 *   on blocks of at most 16^3, shared by the finer blocks inside, so the walker re-seeds less
 *   often than it skips). Either way
 *   |f - f_eps| <= eps at every point of the block, since at most one hat per subspace is non-zero
 *   there (boundary pairs sum to 1);
 * - conservative bounds [Min, Max] of f_eps over the block: the subspaces of levels <= B in every
 *   axis form a trilinear function inside a block, equal to f at the block's corners (all finer
 * hats vanish there), so it lies between the smallest and largest corner value; each finer subspace
 * adds a value between min(0, min alpha) and max(0, max alpha) of its hats meeting the block;
 * dropped subspaces widen the range by their bound. See docs/METHOD.md (Level of detail and
 * empty-space skipping).
 */
#ifndef sgBlockTable_h
#define sgBlockTable_h

#include "sgSparseGrid.h"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace sparsegrid
{

enum class Truncation
{
  Global,   ///< one set of kept subspaces for the whole grid
  Blockwise ///< each block keeps the subspaces its own coefficients need
};

/// The coordinates of block b of perAxis^3 blocks (x fastest).
inline std::array<std::int64_t, 3> BlockCoordinates(std::int64_t b, std::int64_t perAxis)
{
  return { b % perAxis, (b / perAxis) % perAxis, b / (perAxis * perAxis) };
}

/// The coordinates of the block of perAxis^3 over `bounds` that holds a world point: points on a
/// face belong to the block above, points outside to the nearest block, NaN to block 0.
inline std::array<std::int64_t, 3> BlockOfPoint(
  const Bounds& bounds, std::int64_t perAxis, const double xyz[3])
{
  std::array<std::int64_t, 3> cell = { 0, 0, 0 };
  for (int d = 0; d < 3; ++d)
  {
    const double lo = bounds[2 * d], hi = bounds[2 * d + 1];
    const double u = (xyz[d] - lo) / (hi - lo) * static_cast<double>(perAxis);
    if (u >= 0.0) // NaN and points below the box stay in block 0
      cell[d] = u >= static_cast<double>(perAxis) ? perAxis - 1 : static_cast<std::int64_t>(u);
  }
  return cell;
}

class BlockTable
{
public:
  struct Block
  {
    double Min, Max;      ///< bounds of f_eps over the block
    double DroppedBound;  ///< sum of max |alpha| of the subspaces dropped here (<= eps)
    std::int32_t KeptSet; ///< its kept subspaces: GetKeptSets()[KeptSet] of GetKept()
    /// Finest 1D level per axis of the kept subspaces with hats here (0: boundary hats only); a
    /// point set's kept set may hold finer subspaces, which are 0 in this block.
    std::array<int, 3> FinestLevel;
  };

  /// @param blockLevel blocks per axis 2^blockLevel, 0 <= blockLevel <= 6.
  /// @throws std::invalid_argument for a negative or NaN eps or a bad block level.
  BlockTable(
    const SparseGrid& grid, double eps, Truncation truncation, int blockLevel, int threads = 0);

  /// The block level used when none is asked for: 64^3 blocks from finest level 10, fewer below.
  static int DefaultBlockLevel(int finestLevel);

  int GetBlockLevel() const { return this->Level; }
  std::int64_t GetBlocksPerAxis() const { return std::int64_t(1) << this->Level; }
  const Block& GetBlock(std::int64_t bx, std::int64_t by, std::int64_t bz) const
  {
    return this->Blocks[static_cast<std::size_t>(
      (bz * this->GetBlocksPerAxis() + by) * this->GetBlocksPerAxis() + bx)];
  }
  const std::vector<Block>& GetBlocks() const { return this->Blocks; }
  const std::vector<int>& GetKept() const { return this->Kept; }
  /// The distinct kept ranges [begin, end) of GetKept(); blocks with the same subspaces share one.
  const std::vector<std::pair<std::int64_t, std::int64_t>>& GetKeptSets() const
  {
    return this->KeptSets;
  }
  double GetEpsilon() const { return this->Epsilon; }
  Truncation GetTruncation() const { return this->Mode; }
  /// Largest DroppedBound over the blocks: the guaranteed bound on |f - f_eps|.
  double GetDroppedBound() const;
  /// Mean number of kept subspaces per block.
  double GetMeanKeptSubspaces() const;

private:
  int Level;
  double Epsilon;
  Truncation Mode;
  std::vector<Block> Blocks;
  std::vector<int> Kept;
  std::vector<std::pair<std::int64_t, std::int64_t>> KeptSets;
};

} // namespace sparsegrid

#endif
