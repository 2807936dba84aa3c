#include "sgBlockTable.h"

#include "sgEvaluator.h"
#include "sgMemory.h"
#include "sgParallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace sparsegrid
{

namespace
{
constexpr int MaxBlockLevel = 6;

/// Blocks [first, last] along one axis whose interior meets the open support of the j-th hat of
/// 1D level l, for 2^B blocks per axis.
std::pair<std::int64_t, std::int64_t> BlocksOfHat(int l, std::int64_t j, int B)
{
  if (l == 0)
    return { 0, (std::int64_t(1) << B) - 1 };
  const std::int64_t i = 2 * j + 1; // support (i - 1, i + 1) / 2^l
  if (l <= B)
    return { (i - 1) << (B - l), ((i + 1) << (B - l)) - 1 };
  const std::int64_t block = (i - 1) >> (l - B);
  return { block, block };
}
} // namespace

//------------------------------------------------------------------------------
int BlockTable::DefaultBlockLevel(int gridLevel)
{
  return std::min(4, std::max(0, gridLevel));
}

//------------------------------------------------------------------------------
BlockTable::BlockTable(
  const SparseGrid& grid, double eps, Truncation truncation, int blockLevel, int threads)
  : Level(blockLevel)
  , Epsilon(eps)
  , Mode(truncation)
{
  if (!(eps >= 0.0) || !std::isfinite(eps))
    throw std::invalid_argument("the level-of-detail tolerance must be finite and >= 0");
  if (blockLevel < 0 || blockLevel > MaxBlockLevel)
    throw std::invalid_argument("the block level must be within 0.." + std::to_string(MaxBlockLevel) +
      ", got " + std::to_string(blockLevel));
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  const std::size_t S = subspaces.size();
  const int B = blockLevel;
  const std::int64_t perAxis = std::int64_t(1) << B;
  const std::size_t blocks = static_cast<std::size_t>(perAxis * perAxis * perAxis);
  RequireMemory(2.0 * 8.0 * static_cast<double>(blocks) * static_cast<double>(S),
    "the per-block coefficient ranges of the level-of-detail table");

  // Smallest and largest coefficient of every subspace among the hats meeting every block.
  std::vector<double> lowest(blocks * S, std::numeric_limits<double>::infinity());
  std::vector<double> highest(blocks * S, -std::numeric_limits<double>::infinity());
  const double* alpha = grid.GetCoefficients();
  ParallelFor(static_cast<std::int64_t>(S), threads, 1, [&](std::int64_t first, std::int64_t last) {
    for (std::int64_t s = first; s < last; ++s)
    {
      const Subspace& sub = subspaces[static_cast<std::size_t>(s)];
      std::int64_t k = sub.Offset;
      for (std::int64_t jz = 0; jz < sub.Extent[2]; ++jz)
      {
        const auto rz = BlocksOfHat(sub.Level[2], jz, B);
        for (std::int64_t jy = 0; jy < sub.Extent[1]; ++jy)
        {
          const auto ry = BlocksOfHat(sub.Level[1], jy, B);
          for (std::int64_t jx = 0; jx < sub.Extent[0]; ++jx, ++k)
          {
            const auto rx = BlocksOfHat(sub.Level[0], jx, B);
            const double a = alpha[k];
            for (std::int64_t bz = rz.first; bz <= rz.second; ++bz)
              for (std::int64_t by = ry.first; by <= ry.second; ++by)
                for (std::int64_t bx = rx.first; bx <= rx.second; ++bx)
                {
                  const std::size_t at =
                    static_cast<std::size_t>((bz * perAxis + by) * perAxis + bx) * S + static_cast<std::size_t>(s);
                  lowest[at] = std::min(lowest[at], a);
                  highest[at] = std::max(highest[at], a);
                }
          }
        }
      }
    }
  });

  // The grid at the block corners: there it equals its part of levels <= B in every axis.
  const std::int64_t corners = perAxis + 1;
  const Bounds& wb = grid.GetBounds();
  std::vector<double> cornerXYZ(static_cast<std::size_t>(3 * corners * corners * corners));
  for (std::int64_t z = 0, k = 0; z < corners; ++z)
    for (std::int64_t y = 0; y < corners; ++y)
      for (std::int64_t x = 0; x < corners; ++x, ++k)
      {
        const std::int64_t c[3] = { x, y, z };
        for (int d = 0; d < 3; ++d)
          cornerXYZ[static_cast<std::size_t>(3 * k + d)] = c[d] == perAxis
            ? wb[2 * d + 1]
            : wb[2 * d] + (wb[2 * d + 1] - wb[2 * d]) * std::ldexp(static_cast<double>(c[d]), -B);
      }
  std::vector<double> cornerValue(static_cast<std::size_t>(corners * corners * corners));
  Evaluator(grid, 0.0, threads)
    .Evaluate(cornerXYZ.data(), static_cast<std::int64_t>(cornerValue.size()), cornerValue.data());
  std::vector<bool> coarse(S);
  for (std::size_t s = 0; s < S; ++s)
    coarse[s] = std::max({ subspaces[s].Level[0], subspaces[s].Level[1], subspaces[s].Level[2] }) <= B;

  std::vector<bool> globalKept(S, true);
  double globalDropped = 0.0;
  if (truncation == Truncation::Global && eps > 0.0)
    globalKept = TruncateSubspaces(grid.SubspaceMaxAbs(threads), eps, globalDropped);
  if (truncation == Truncation::Global)
    for (std::size_t s = 0; s < S; ++s)
      if (globalKept[s])
        this->Kept.push_back(static_cast<int>(s));

  this->Blocks.resize(blocks);
  std::vector<std::vector<int>> blockKept(truncation == Truncation::Blockwise ? blocks : 0);
  ParallelFor(static_cast<std::int64_t>(blocks), threads, 16, [&](std::int64_t first, std::int64_t last) {
    std::vector<double> maxAbs(S);
    for (std::int64_t b = first; b < last; ++b)
    {
      const double* lo = &lowest[static_cast<std::size_t>(b) * S];
      const double* hi = &highest[static_cast<std::size_t>(b) * S];
      Block& block = this->Blocks[static_cast<std::size_t>(b)];
      std::vector<bool> kept = globalKept;
      block.DroppedBound = globalDropped;
      if (truncation == Truncation::Blockwise)
      {
        for (std::size_t s = 0; s < S; ++s)
          maxAbs[s] = std::max(std::abs(lo[s]), std::abs(hi[s]));
        kept = eps > 0.0 ? TruncateSubspaces(maxAbs, eps, block.DroppedBound) : std::vector<bool>(S, true);
      }
      const std::int64_t bx = b % perAxis, by = (b / perAxis) % perAxis, bz = b / (perAxis * perAxis);
      double cornerMin = std::numeric_limits<double>::infinity(), cornerMax = -cornerMin;
      for (int c = 0; c < 8; ++c)
      {
        const std::int64_t at = ((bz + (c >> 2 & 1)) * corners + by + (c >> 1 & 1)) * corners + bx + (c & 1);
        cornerMin = std::min(cornerMin, cornerValue[static_cast<std::size_t>(at)]);
        cornerMax = std::max(cornerMax, cornerValue[static_cast<std::size_t>(at)]);
      }
      block.Min = cornerMin;
      block.Max = cornerMax;
      block.FinestLevel = { 0, 0, 0 };
      for (std::size_t s = 0; s < S; ++s)
      {
        if (kept[s])
        {
          for (int d = 0; d < 3; ++d)
            block.FinestLevel[d] = std::max(block.FinestLevel[d], subspaces[s].Level[d]);
          if (truncation == Truncation::Blockwise)
            blockKept[static_cast<std::size_t>(b)].push_back(static_cast<int>(s));
        }
        // Kept fine subspaces add their range; dropped coarse ones (inside the corner values) are
        // taken out again.
        if (kept[s] && !coarse[s])
        {
          block.Min += std::min(0.0, lo[s]);
          block.Max += std::max(0.0, hi[s]);
        }
        else if (!kept[s] && coarse[s])
        {
          block.Min -= std::max(0.0, hi[s]);
          block.Max -= std::min(0.0, lo[s]);
        }
      }
      // Rounding of the corner values and of the walker's sums.
      const double margin = 1e-12 * (std::abs(block.Min) + std::abs(block.Max)) + 1e-300;
      block.Min -= margin;
      block.Max += margin;
    }
  });
  std::map<std::vector<int>, std::pair<std::int64_t, std::int64_t>> ranges;
  for (std::size_t b = 0; b < blocks; ++b)
  {
    Block& block = this->Blocks[b];
    if (truncation == Truncation::Global)
    {
      block.KeptBegin = 0;
      block.KeptEnd = static_cast<std::int64_t>(this->Kept.size());
      continue;
    }
    // Blocks with the same terms share one range, so the walker goes on across them.
    auto found = ranges.find(blockKept[b]);
    if (found == ranges.end())
    {
      const std::int64_t begin = static_cast<std::int64_t>(this->Kept.size());
      this->Kept.insert(this->Kept.end(), blockKept[b].begin(), blockKept[b].end());
      found = ranges.emplace(blockKept[b], std::make_pair(begin, static_cast<std::int64_t>(this->Kept.size()))).first;
    }
    block.KeptBegin = found->second.first;
    block.KeptEnd = found->second.second;
  }
}

//------------------------------------------------------------------------------
double BlockTable::GetDroppedBound() const
{
  double largest = 0.0;
  for (const Block& block : this->Blocks)
    largest = std::max(largest, block.DroppedBound);
  return largest;
}

//------------------------------------------------------------------------------
double BlockTable::GetMeanKeptSubspaces() const
{
  double sum = 0.0;
  for (const Block& block : this->Blocks)
    sum += static_cast<double>(block.KeptEnd - block.KeptBegin);
  return sum / static_cast<double>(this->Blocks.size());
}

} // namespace sparsegrid
