#include "sgBlockTable.h"

#include "sgEvaluator.h"
#include "sgParallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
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

/// Smallest and largest coefficient of one subspace over the hats meeting each block, on an array
/// whose axes are hats (before reduction) or blocks (after), x fastest.
struct BlockRanges
{
  std::array<std::int64_t, 3> Dims;
  std::vector<double> Lo, Hi;
};

/// Replaces the hats of one axis by the 2^B blocks: each block takes the range of the hats whose
/// support meets it.
void ReduceAxis(const BlockRanges& in, int axis, int level, int B, BlockRanges& out)
{
  const std::int64_t m = std::int64_t(1) << B;
  out.Dims = in.Dims;
  out.Dims[axis] = m;
  const std::size_t total = static_cast<std::size_t>(out.Dims[0] * out.Dims[1] * out.Dims[2]);
  out.Lo.resize(total);
  out.Hi.resize(total);
  const std::int64_t inStride[3] = { 1, in.Dims[0], in.Dims[0] * in.Dims[1] };
  const std::int64_t outStride[3] = { 1, out.Dims[0], out.Dims[0] * out.Dims[1] };
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  for (std::int64_t i2 = 0; i2 < out.Dims[a2]; ++i2)
    for (std::int64_t i1 = 0; i1 < out.Dims[a1]; ++i1)
    {
      const std::int64_t from = i1 * inStride[a1] + i2 * inStride[a2];
      const std::int64_t to = i1 * outStride[a1] + i2 * outStride[a2];
      for (std::int64_t b = 0; b < m; ++b)
      {
        const auto hats = HatsInBlock(level, b, B);
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::int64_t j = hats.first; j <= hats.second; ++j)
        {
          const std::size_t k = static_cast<std::size_t>(from + j * inStride[axis]);
          lo = std::min(lo, in.Lo[k]);
          hi = std::max(hi, in.Hi[k]);
        }
        out.Lo[static_cast<std::size_t>(to + b * outStride[axis])] = lo;
        out.Hi[static_cast<std::size_t>(to + b * outStride[axis])] = hi;
      }
    }
}

/// The ranges of a subspace on all blocks of level B (x fastest): finest axis first, so the work
/// is about the subspace's size plus the number of blocks.
void SubspaceRanges(
  const double* alpha, const Subspace& sub, int B, BlockRanges& result, BlockRanges& scratch)
{
  result.Dims = sub.Extent;
  result.Lo.assign(alpha + sub.Offset, alpha + sub.Offset + sub.Size);
  result.Hi = result.Lo;
  std::array<int, 3> axes = { 0, 1, 2 };
  std::sort(axes.begin(), axes.end(), [&](int a, int b) { return sub.Level[a] > sub.Level[b]; });
  for (int axis : axes)
  {
    ReduceAxis(result, axis, sub.Level[axis], B, scratch);
    std::swap(result, scratch);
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
    throw std::invalid_argument("the block level must be within 0.." +
      std::to_string(MaxBlockLevel) + ", got " + std::to_string(blockLevel));
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  const std::size_t S = subspaces.size();
  const double* alpha = grid.GetCoefficients();

  // The choice of subspaces, on blocks of at most 16^3 (each a cube of 2^(B - D) blocks).
  const int D = std::min(blockLevel, MaxDetailLevel);
  const std::int64_t detailPerAxis = std::int64_t(1) << D;
  const std::size_t detailBlocks =
    static_cast<std::size_t>(detailPerAxis * detailPerAxis * detailPerAxis);
  std::vector<std::vector<bool>> detailKept(truncation == Truncation::Blockwise ? detailBlocks : 1);
  std::vector<double> detailDropped(detailKept.size(), 0.0);
  if (truncation == Truncation::Global)
    detailKept[0] = eps > 0.0
      ? TruncateSubspaces(grid.SubspaceMaxAbs(threads), eps, detailDropped[0])
      : std::vector<bool>(S, true);
  else
  {
    std::vector<double> maxAbs(detailBlocks * S); // [block][subspace]
    ParallelFor(static_cast<std::int64_t>(S), threads, 1,
      [&](std::int64_t first, std::int64_t last)
      {
        BlockRanges ranges, scratch;
        for (std::int64_t s = first; s < last; ++s)
        {
          SubspaceRanges(alpha, subspaces[static_cast<std::size_t>(s)], D, ranges, scratch);
          for (std::size_t b = 0; b < detailBlocks; ++b)
            maxAbs[b * S + static_cast<std::size_t>(s)] =
              std::max(std::abs(ranges.Lo[b]), std::abs(ranges.Hi[b]));
        }
      });
    ParallelFor(static_cast<std::int64_t>(detailBlocks), threads, 16,
      [&](std::int64_t first, std::int64_t last)
      {
        for (std::int64_t b = first; b < last; ++b)
        {
          const std::vector<double> block(maxAbs.begin() + b * static_cast<std::int64_t>(S),
            maxAbs.begin() + (b + 1) * static_cast<std::int64_t>(S));
          detailKept[static_cast<std::size_t>(b)] = eps > 0.0
            ? TruncateSubspaces(block, eps, detailDropped[static_cast<std::size_t>(b)])
            : std::vector<bool>(S, true);
        }
      });
  }
  // Kept lists; detail blocks with the same subspaces share one range, so the walker goes on
  // across them.
  std::map<std::vector<bool>, std::int32_t> sets;
  std::vector<std::int32_t> detailSet(detailKept.size());
  std::vector<std::array<int, 3>> detailFinest(detailKept.size(), { 0, 0, 0 });
  for (std::size_t b = 0; b < detailKept.size(); ++b)
  {
    auto found = sets.find(detailKept[b]);
    if (found == sets.end())
    {
      const std::int64_t begin = static_cast<std::int64_t>(this->Kept.size());
      for (std::size_t s = 0; s < S; ++s)
        if (detailKept[b][s])
          this->Kept.push_back(static_cast<int>(s));
      this->KeptSets.emplace_back(begin, static_cast<std::int64_t>(this->Kept.size()));
      found =
        sets.emplace(detailKept[b], static_cast<std::int32_t>(this->KeptSets.size() - 1)).first;
    }
    detailSet[b] = found->second;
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
    coarse[s] =
      std::max({ subspaces[s].Level[0], subspaces[s].Level[1], subspaces[s].Level[2] }) <= B;

  std::vector<std::uint32_t> parentOf(blocks, 0); // the detail block holding each block
  if (truncation == Truncation::Blockwise)
    for (std::size_t b = 0; b < blocks; ++b)
    {
      const auto block = BlockCoordinates(static_cast<std::int64_t>(b), perAxis);
      parentOf[b] = static_cast<std::uint32_t>(
        ((block[2] >> (B - D)) * detailPerAxis + (block[1] >> (B - D))) * detailPerAxis +
        (block[0] >> (B - D)));
    }
  // Kept fine subspaces add their range; dropped coarse ones (inside the corner values) are taken
  // out again. Summed per thread over its subspaces, then merged.
  std::vector<double> low(blocks, 0.0), high(blocks, 0.0);
  std::mutex merge;
  ParallelFor(static_cast<std::int64_t>(S), threads, 1,
    [&](std::int64_t first, std::int64_t last)
    {
      std::vector<double> myLow(blocks, 0.0), myHigh(blocks, 0.0);
      BlockRanges ranges, scratch;
      for (std::int64_t s = first; s < last; ++s)
      {
        const std::size_t si = static_cast<std::size_t>(s);
        bool matters = false;
        for (const std::vector<bool>& kept : detailKept)
          matters = matters || kept[si] != coarse[si];
        if (!matters)
          continue;
        SubspaceRanges(alpha, subspaces[si], B, ranges, scratch);
        for (std::size_t b = 0; b < blocks; ++b)
        {
          const bool kept = detailKept[parentOf[b]][si];
          if (kept && !coarse[si])
          {
            myLow[b] += std::min(0.0, ranges.Lo[b]);
            myHigh[b] += std::max(0.0, ranges.Hi[b]);
          }
          else if (!kept && coarse[si])
          {
            myLow[b] -= std::max(0.0, ranges.Hi[b]);
            myHigh[b] -= std::min(0.0, ranges.Lo[b]);
          }
        }
      }
      const std::lock_guard<std::mutex> lock(merge);
      for (std::size_t b = 0; b < blocks; ++b)
      {
        low[b] += myLow[b];
        high[b] += myHigh[b];
      }
    });

  this->Blocks.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b)
  {
    const auto block = BlockCoordinates(static_cast<std::int64_t>(b), perAxis);
    const std::size_t parent = parentOf[b];
    Block& info = this->Blocks[b];
    info.KeptSet = detailSet[parent];
    info.FinestLevel = detailFinest[parent];
    info.DroppedBound = detailDropped[parent];
    info.Min = std::numeric_limits<double>::infinity();
    info.Max = -info.Min;
    for (int c = 0; c < 8; ++c)
    {
      const std::int64_t at =
        ((block[2] + (c >> 2 & 1)) * corners + block[1] + (c >> 1 & 1)) * corners + block[0] +
        (c & 1);
      info.Min = std::min(info.Min, cornerValue[static_cast<std::size_t>(at)]);
      info.Max = std::max(info.Max, cornerValue[static_cast<std::size_t>(at)]);
    }
    info.Min += low[b];
    info.Max += high[b];
    // Rounding of the corner values and of the walker's sums.
    const double margin = 1e-12 * (std::abs(info.Min) + std::abs(info.Max)) + 1e-300;
    info.Min -= margin;
    info.Max += margin;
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
  {
    const auto& range = this->KeptSets[static_cast<std::size_t>(block.KeptSet)];
    sum += static_cast<double>(range.second - range.first);
  }
  return sum / static_cast<double>(this->Blocks.size());
}

} // namespace sparsegrid
