#include "sgBlockEvaluator.h"

#include <algorithm>
#include <cmath>

namespace sparsegrid
{

//------------------------------------------------------------------------------
BlockEvaluator::BlockEvaluator(const SparseGrid& grid, std::shared_ptr<const BlockTable> table)
  : Table(std::move(table))
  , WorldBounds(grid.GetBounds())
{
  const std::size_t subspaces = grid.GetLayout().GetSubspaces().size();
  const std::vector<int>& kept = this->Table->GetKept();
  const double dropped = this->Table->GetDroppedBound(); // a scan of every block
  // The sets share one evaluator's coefficients (a point set's are gathered once, for the tree).
  const Evaluator whole(grid, 0.0, 1);
  for (const auto& [begin, end] : this->Table->GetKeptSets())
  {
    std::vector<bool> mask(subspaces, false);
    for (std::int64_t k = begin; k < end; ++k)
      mask[static_cast<std::size_t>(kept[static_cast<std::size_t>(k)])] = true;
    this->Sets.emplace_back(whole, mask, dropped);
  }
}

//------------------------------------------------------------------------------
const BlockTable::Block& BlockEvaluator::BlockAt(const double xyz[3]) const
{
  const auto cell = BlockOfPoint(this->WorldBounds, this->Table->GetBlocksPerAxis(), xyz);
  return this->Table->GetBlock(cell[0], cell[1], cell[2]);
}

//------------------------------------------------------------------------------
template <class Work>
void BlockEvaluator::ForEachRun(const double* xyz, std::int64_t count, Work&& work) const
{
  std::int64_t first = 0;
  while (first < count)
  {
    const std::int32_t set = this->BlockAt(xyz + 3 * first).KeptSet;
    std::int64_t last = first + 1;
    while (last < count && this->BlockAt(xyz + 3 * last).KeptSet == set)
      ++last;
    work(this->Sets[static_cast<std::size_t>(set)], first, last - first);
    first = last;
  }
}

//------------------------------------------------------------------------------
void BlockEvaluator::Evaluate(const double* xyz, std::int64_t count, double* values) const
{
  if (this->Sets.size() == 1)
  {
    this->Sets[0].Evaluate(xyz, count, values);
    return;
  }
  this->ForEachRun(xyz, count,
    [&](const Evaluator& eval, std::int64_t first, std::int64_t n)
    { eval.Evaluate(xyz + 3 * first, n, values + first); });
}

//------------------------------------------------------------------------------
void BlockEvaluator::Gradient(const double* xyz, std::int64_t count, double* gradients) const
{
  if (this->Sets.size() == 1)
  {
    this->Sets[0].Gradient(xyz, count, gradients);
    return;
  }
  this->ForEachRun(xyz, count,
    [&](const Evaluator& eval, std::int64_t first, std::int64_t n)
    { eval.Gradient(xyz + 3 * first, n, gradients + 3 * first); });
}

} // namespace sparsegrid
