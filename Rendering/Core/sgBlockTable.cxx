#include "sgBlockTable.h"

#include "sgEvaluator.h"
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
constexpr int MaxDetailLevel = 4; // blocks of the level-of-detail choice: at most 16^3

/// Hats j in [first, last] of 1D level l whose support meets the interior of block k of 2^B.
std::pair<std::int64_t, std::int64_t> HatsInBlock(int l, std::int64_t k, int B)
{
  if (l == 0)
    return { 0, 1 };
  if (l <= B)
  {
    const std::int64_t j = (k >> (B - l)) >> 1; // the hat over the level-l cell holding the block
    return { j, j };
  }
  return { (k << (l - B)) >> 1, (((k + 1) << (l - B)) >> 1) - 1 };
}

/// Smallest and largest coefficient of a subspace over its hats meeting a block of level B.
void CoefficientRange(const double* alpha, const Subspace& sub, const std::array<std::int64_t, 3>& block,
  int B, double& lo, double& hi)
{
  std::pair<std::int64_t, std::int64_t> r[3];
  for (int d = 0; d < 3; ++d)
    r[d] = HatsInBlock(sub.Level[d], block[d], B);
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (std::int64_t jz = r[2].first; jz <= r[2].second; ++jz)
    for (std::int64_t jy = r[1].first; jy <= r[1].second; ++jy)
    {
      const double* row = alpha + sub.Offset + (jz * sub.Extent[1] + jy) * sub.Extent[0];
      for (std::int64_t jx = r[0].first; jx <= r[0].second; ++jx)
      {
        lo = std::min(lo, row[jx]);
        hi = std::max(hi, row[jx]);
      }
    }
}

std::array<std::int64_t, 3> BlockCoordinates(std::int64_t b, std::int64_t perAxis)
{
  return { b % perAxis, (b / perAxis) % perAxis, b / (perAxis * perAxis) };
}
} // namespace

//------------------------------------------------------------------------------
int BlockTable::DefaultBlockLevel(int gridLevel)
{
  // Finer blocks skip more empty space; building them costs (subspaces x blocks).
  return std::min(6, std::max(0, gridLevel - 4));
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
  const double* alpha = grid.GetCoefficients();

  // The choice of subspaces, on blocks of at most 16^3 (each a cube of 2^(B - D) blocks).
  const int D = std::min(blockLevel, MaxDetailLevel);
  const std::int64_t detailPerAxis = std::int64_t(1) << D;
  const std::size_t detailBlocks = static_cast<std::size_t>(detailPerAxis * detailPerAxis * detailPerAxis);
  std::vector<std::vector<bool>> detailKept(truncation == Truncation::Blockwise ? detailBlocks : 1);
  std::vector<double> detailDropped(detailKept.size(), 0.0);
  if (truncation == Truncation::Global)
    detailKept[0] = eps > 0.0 ? TruncateSubspaces(grid.SubspaceMaxAbs(threads), eps, detailDropped[0])
                              : std::vector<bool>(S, true);
  else
    ParallelFor(static_cast<std::int64_t>(detailBlocks), threads, 1, [&](std::int64_t first, std::int64_t last) {
      std::vector<double> maxAbs(S);
      for (std::int64_t b = first; b < last; ++b)
      {
        const auto block = BlockCoordinates(b, detailPerAxis);
        for (std::size_t s = 0; s < S; ++s)
        {
          double lo, hi;
          CoefficientRange(alpha, subspaces[s], block, D, lo, hi);
          maxAbs[s] = std::max(std::abs(lo), std::abs(hi));
        }
        detailKept[static_cast<std::size_t>(b)] = eps > 0.0
          ? TruncateSubspaces(maxAbs, eps, detailDropped[static_cast<std::size_t>(b)])
          : std::vector<bool>(S, true);
      }
    });
  // Kept lists; detail blocks with the same subspaces share one range, so the walker goes on
  // across them.
  std::map<std::vector<bool>, std::pair<std::int64_t, std::int64_t>> ranges;
  std::vector<std::pair<std::int64_t, std::int64_t>> detailRange(detailKept.size());
  std::vector<std::array<int, 3>> detailFinest(detailKept.size(), { 0, 0, 0 });
  for (std::size_t b = 0; b < detailKept.size(); ++b)
  {
    auto found = ranges.find(detailKept[b]);
    if (found == ranges.end())
    {
      const std::int64_t begin = static_cast<std::int64_t>(this->Kept.size());
      for (std::size_t s = 0; s < S; ++s)
        if (detailKept[b][s])
          this->Kept.push_back(static_cast<int>(s));
      found = ranges.emplace(detailKept[b], std::make_pair(begin, static_cast<std::int64_t>(this->Kept.size()))).first;
    }
    detailRange[b] = found->second;
    for (std::size_t s = 0; s < S; ++s)
      if (detailKept[b][s])
        for (int d = 0; d < 3; ++d)
          detailFinest[b][d] = std::max(detailFinest[b][d], subspaces[s].Level[d]);
  }

  // Value bounds on the (finer) walker blocks. The grid at the block corners equals its part of
  // levels <= B in every axis, trilinear inside a block.
  const int B = blockLevel;
  const std::int64_t perAxis = std::int64_t(1) << B;
  const std::size_t blocks = static_cast<std::size_t>(perAxis * perAxis * perAxis);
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

  this->Blocks.resize(blocks);
  ParallelFor(static_cast<std::int64_t>(blocks), threads, 64, [&](std::int64_t first, std::int64_t last) {
    for (std::int64_t b = first; b < last; ++b)
    {
      const auto block = BlockCoordinates(b, perAxis);
      const std::size_t parent = truncation == Truncation::Global
        ? 0
        : static_cast<std::size_t>(((block[2] >> (B - D)) * detailPerAxis + (block[1] >> (B - D))) * detailPerAxis +
            (block[0] >> (B - D)));
      const std::vector<bool>& kept = detailKept[parent];
      Block& info = this->Blocks[static_cast<std::size_t>(b)];
      info.KeptBegin = detailRange[parent].first;
      info.KeptEnd = detailRange[parent].second;
      info.FinestLevel = detailFinest[parent];
      info.DroppedBound = detailDropped[parent];
      info.Min = std::numeric_limits<double>::infinity();
      info.Max = -info.Min;
      for (int c = 0; c < 8; ++c)
      {
        const std::int64_t at = ((block[2] + (c >> 2 & 1)) * corners + block[1] + (c >> 1 & 1)) * corners +
          block[0] + (c & 1);
        info.Min = std::min(info.Min, cornerValue[static_cast<std::size_t>(at)]);
        info.Max = std::max(info.Max, cornerValue[static_cast<std::size_t>(at)]);
      }
      // Kept fine subspaces add their range; dropped coarse ones (inside the corner values) are
      // taken out again.
      for (std::size_t s = 0; s < S; ++s)
      {
        if (kept[s] == coarse[s])
          continue;
        double lo, hi;
        CoefficientRange(alpha, subspaces[s], block, B, lo, hi);
        if (kept[s])
        {
          info.Min += std::min(0.0, lo);
          info.Max += std::max(0.0, hi);
        }
        else
        {
          info.Min -= std::max(0.0, hi);
          info.Max -= std::min(0.0, lo);
        }
      }
      // Rounding of the corner values and of the walker's sums.
      const double margin = 1e-12 * (std::abs(info.Min) + std::abs(info.Max)) + 1e-300;
      info.Min -= margin;
      info.Max += margin;
    }
  });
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
