/**
 * @file sgBlockEvaluator.h
 * @brief Direct evaluation under a level-of-detail table (VTK-free): each point sums the subspaces
 * its block keeps, so the direct path renders the same f_eps as the walker and can skip blocks by
 * their value bounds.
 *
 * A point belongs to the block whose cell of 2^B per axis holds it (a face to the block above it,
 * the box's upper faces to the last block). One Evaluator per kept set of the table; a point set's
 * block keeps only the subspaces with hats there, which are the only ones non-zero at its points,
 * so with eps = 0 every point gets what the grid's own Evaluator gives, bit for bit.
 */
#ifndef sgBlockEvaluator_h
#define sgBlockEvaluator_h

#include "sgBlockTable.h"
#include "sgEvaluator.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace sparsegrid
{

class BlockEvaluator
{
public:
  /// The grid's coefficients are shared (as by Evaluator); the table must be of this grid.
  BlockEvaluator(const SparseGrid& grid, std::shared_ptr<const BlockTable> table);

  const BlockTable& GetTable() const { return *this->Table; }
  const std::shared_ptr<const BlockTable>& GetSharedTable() const { return this->Table; }

  /// The block holding world point xyz (clamped to the box; a non-finite point gets block 0).
  const BlockTable::Block& BlockAt(const double xyz[3]) const;

  /// values[k] = f_eps of the block of point k (0 outside the box, NaN for NaN input).
  void Evaluate(const double* xyz, std::int64_t count, double* values) const;
  /// gradients[3k..3k+2] as Evaluator::Gradient, under the block of point k.
  void Gradient(const double* xyz, std::int64_t count, double* gradients) const;

private:
  /// Calls work(set evaluator, first, count) for each run of consecutive points of one kept set.
  template <class Work>
  void ForEachRun(const double* xyz, std::int64_t count, Work&& work) const;

  std::shared_ptr<const BlockTable> Table;
  std::vector<Evaluator> Sets; ///< one per kept set of the table
  Bounds WorldBounds;
};

} // namespace sparsegrid

#endif
