#include "sgBlockTable.h"

#include "sgEvaluator.h"
#include "sgParallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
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

/// Replaces the hats of one axis by its `m` block entries: each takes the range of the hats whose
/// support meets its block (m = 2^B for a level above B; 1 for the boundary level, whose two hats
/// meet every block).
void ReduceAxis(const BlockRanges& in, int axis, int level, int B, std::int64_t m, BlockRanges& out)
{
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

/// The ranges of a subspace per block of level B, finest axis first, so the work is about the
/// subspace's size: axes of levels above B become 2^B blocks, the boundary level one entry for
/// all, and axes of levels 1..B keep their hats, each the only one meeting its blocks
/// (RangeIndex).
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
    const int l = sub.Level[axis];
    if (l >= 1 && l <= B)
      continue;
    ReduceAxis(result, axis, l, B, l == 0 ? 1 : std::int64_t(1) << B, scratch);
    std::swap(result, scratch);
  }
}

/// Where block k (of 2^B) of an axis of level l finds its range in SubspaceRanges' result.
std::int64_t RangeIndex(int l, std::int64_t k, int B)
{
  return l == 0 ? 0 : l <= B ? (k >> (B - l)) >> 1 : k;
}

/// Blocks [first, last] of 2^B per axis whose interior the support of hat j of 1D level l meets.
std::pair<std::int64_t, std::int64_t> BlocksOfHat(int l, std::int64_t j, int B)
{
  if (l == 0)
    return { 0, (std::int64_t(1) << B) - 1 };
  return { (2 * j << B) >> l, (((2 * j + 2) << B) - 1) >> l };
}

/// One thread's scratch space for ForEachBlockRange.
struct RangeScratch
{
  BlockRanges Ranges, Reduced;
  std::vector<double> Lo, Hi; ///< per block; +inf and -inf where no hat met it yet
  std::vector<std::size_t> Touched;
};

/// Calls visit(b, lo, hi) with the smallest and largest coefficient of a subspace over its hats
/// that meet block b (of 2^B per axis, x fastest): every block for a complete subspace; for an
/// incomplete one only the blocks its held hats meet, as it is 0 on the others.
template <class Visit>
void ForEachBlockRange(
  const double* alpha, const Subspace& sub, int B, RangeScratch& scratch, Visit&& visit)
{
  const std::int64_t m = std::int64_t(1) << B;
  if (sub.IsComplete())
  {
    const BlockRanges& r = scratch.Ranges;
    SubspaceRanges(alpha, sub, B, scratch.Ranges, scratch.Reduced);
    std::array<std::vector<std::int64_t>, 3> index; // per axis: block -> entry of r, strided
    const std::int64_t stride[3] = { 1, r.Dims[0], r.Dims[0] * r.Dims[1] };
    for (int d = 0; d < 3; ++d)
      for (std::int64_t k = 0; k < m; ++k)
        index[d].push_back(RangeIndex(sub.Level[d], k, B) * stride[d]);
    for (std::int64_t z = 0, b = 0; z < m; ++z)
      for (std::int64_t y = 0; y < m; ++y)
      {
        const std::int64_t yz =
          index[1][static_cast<std::size_t>(y)] + index[2][static_cast<std::size_t>(z)];
        for (std::int64_t x = 0; x < m; ++x, ++b)
        {
          const std::size_t k =
            static_cast<std::size_t>(yz + index[0][static_cast<std::size_t>(x)]);
          visit(static_cast<std::size_t>(b), r.Lo[k], r.Hi[k]);
        }
      }
    return;
  }
  const double none = std::numeric_limits<double>::infinity();
  if (scratch.Lo.size() != static_cast<std::size_t>(m * m * m))
  {
    scratch.Lo.assign(static_cast<std::size_t>(m * m * m), none);
    scratch.Hi.assign(scratch.Lo.size(), -none);
  }
  const std::vector<HatNumbers>& hats = sub.Hats->GetHats();
  for (std::size_t k = 0; k < hats.size(); ++k)
  {
    const double a = alpha[sub.Offset + static_cast<std::int64_t>(k)];
    std::array<std::pair<std::int64_t, std::int64_t>, 3> range;
    for (int d = 0; d < 3; ++d)
      range[d] = BlocksOfHat(sub.Level[d], hats[k][d], B);
    for (std::int64_t z = range[2].first; z <= range[2].second; ++z)
      for (std::int64_t y = range[1].first; y <= range[1].second; ++y)
        for (std::int64_t x = range[0].first; x <= range[0].second; ++x)
        {
          const std::size_t b = static_cast<std::size_t>((z * m + y) * m + x);
          if (scratch.Lo[b] == none)
            scratch.Touched.push_back(b);
          scratch.Lo[b] = std::min(scratch.Lo[b], a);
          scratch.Hi[b] = std::max(scratch.Hi[b], a);
        }
  }
  for (std::size_t b : scratch.Touched)
  {
    visit(b, scratch.Lo[b], scratch.Hi[b]);
    scratch.Lo[b] = none;
    scratch.Hi[b] = -none;
  }
  scratch.Touched.clear();
}

/// The subspaces kept on each detail block (2^D per axis, x fastest) and the bound of those
/// dropped there: a subspace is kept where it holds a hat meeting the block and the truncation
/// keeps it. One entry serves the whole grid when every subspace is complete and no block
/// truncates on its own (global truncation, or eps = 0).
struct DetailChoice
{
  std::vector<std::vector<bool>> Kept;
  std::vector<double> Dropped;
};

DetailChoice ChooseSubspaces(
  const SparseGrid& grid, double eps, Truncation truncation, int D, int threads)
{
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  const std::size_t S = subspaces.size();
  const double* alpha = grid.GetCoefficients();
  std::vector<bool> global(S, true);
  double globalDropped = 0.0;
  if (truncation == Truncation::Global && eps > 0.0)
    global = TruncateSubspaces(grid.SubspaceMaxAbs(threads), eps, globalDropped);
  const bool blockwise = truncation == Truncation::Blockwise && eps > 0.0;
  // Complete subspaces meet every block: without a per-block truncation the choice is global.
  const bool complete = std::all_of(
    subspaces.begin(), subspaces.end(), [](const Subspace& sub) { return sub.IsComplete(); });
  if (complete && !blockwise)
    return { { global }, { globalDropped } };

  const std::int64_t perAxis = std::int64_t(1) << D;
  const std::size_t blocks = static_cast<std::size_t>(perAxis * perAxis * perAxis);
  std::vector<double> maxAbs(blockwise ? blocks * S : 0, 0.0); // [block][subspace]
  std::vector<std::uint8_t> present(blocks * S, 0);            // [block][subspace]
  ParallelFor(static_cast<std::int64_t>(S), threads, 1,
    [&](std::int64_t first, std::int64_t last)
    {
      RangeScratch scratch;
      for (std::int64_t s = first; s < last; ++s)
        ForEachBlockRange(alpha, subspaces[static_cast<std::size_t>(s)], D, scratch,
          [&](std::size_t b, double lo, double hi)
          {
            const std::size_t at = b * S + static_cast<std::size_t>(s);
            present[at] = 1;
            if (blockwise)
              maxAbs[at] = std::max(std::abs(lo), std::abs(hi));
          });
    });
  DetailChoice choice{ std::vector<std::vector<bool>>(blocks),
    std::vector<double>(blocks, globalDropped) };
  ParallelFor(static_cast<std::int64_t>(blocks), threads, 16,
    [&](std::int64_t first, std::int64_t last)
    {
      for (std::int64_t b = first; b < last; ++b)
      {
        const std::size_t row = static_cast<std::size_t>(b) * S;
        std::vector<bool>& kept = choice.Kept[static_cast<std::size_t>(b)];
        kept = blockwise
          ? TruncateSubspaces(std::vector<double>(maxAbs.begin() + static_cast<std::ptrdiff_t>(row),
                                maxAbs.begin() + static_cast<std::ptrdiff_t>(row + S)),
              eps, choice.Dropped[static_cast<std::size_t>(b)])
          : global;
        for (std::size_t s = 0; s < S; ++s)
          kept[s] = kept[s] && present[row + s];
      }
    });
  return choice;
}

/// The part of a point set whose hats have levels <= B in every axis (null when it has none):
/// the others vanish at the corners of blocks of level B, and it is cheaper to evaluate.
std::unique_ptr<SparseGrid> CoarsePart(const SparseGrid& grid, int B)
{
  std::vector<HierarchicalPoint> points;
  std::vector<double> surpluses;
  ForEachPoint(grid.GetLayout(),
    [&](std::int64_t k, const HierarchicalPoint& point)
    {
      if (std::max({ point.Level[0], point.Level[1], point.Level[2] }) <= B)
      {
        points.push_back(point);
        surpluses.push_back(grid.GetCoefficients()[k]);
      }
    });
  if (points.empty())
    return nullptr;
  return std::make_unique<SparseGrid>(
    SparseGrid::FromPoints(points, surpluses, grid.GetBounds(), grid.GetLayout().HasBoundary()));
}

/// The grid's values at the corners of the blocks of 2^B per axis, x fastest.
std::vector<double> CornerValues(const SparseGrid& grid, int B, int threads)
{
  const std::int64_t perAxis = std::int64_t(1) << B;
  const std::int64_t corners = perAxis + 1;
  const Bounds& wb = grid.GetBounds();
  std::vector<double> xyz(static_cast<std::size_t>(3 * corners * corners * corners));
  for (std::int64_t z = 0, k = 0; z < corners; ++z)
    for (std::int64_t y = 0; y < corners; ++y)
      for (std::int64_t x = 0; x < corners; ++x, ++k)
      {
        const std::int64_t c[3] = { x, y, z };
        for (int d = 0; d < 3; ++d)
          xyz[static_cast<std::size_t>(3 * k + d)] = c[d] == perAxis
            ? wb[2 * d + 1]
            : wb[2 * d] + (wb[2 * d + 1] - wb[2 * d]) * std::ldexp(static_cast<double>(c[d]), -B);
      }
  std::vector<double> values(static_cast<std::size_t>(corners * corners * corners), 0.0);
  const std::int64_t count = static_cast<std::int64_t>(values.size());
  if (grid.IsRegular())
  {
    // Only the subspaces of levels <= B in every axis: the others vanish at the corners.
    const auto& subspaces = grid.GetLayout().GetSubspaces();
    std::vector<bool> coarse(subspaces.size());
    for (std::size_t s = 0; s < subspaces.size(); ++s)
      coarse[s] =
        std::max({ subspaces[s].Level[0], subspaces[s].Level[1], subspaces[s].Level[2] }) <= B;
    Evaluator(grid, coarse, 0.0, threads).Evaluate(xyz.data(), count, values.data());
  }
  else if (const std::unique_ptr<SparseGrid> coarse = CoarsePart(grid, B))
    Evaluator(*coarse, 0.0, threads).Evaluate(xyz.data(), count, values.data());
  return values;
}

/// What the subspaces outside the corner values add to each block of 2^B per axis (kept fine
/// subspaces add their range, dropped coarse ones are taken out again), and the finest levels of
/// the kept incomplete subspaces that hold hats meeting the block.
struct BlockSums
{
  std::vector<double> Low, High;
  std::vector<std::array<int, 3>> Finest;
};

BlockSums SumBlockRanges(const SparseGrid& grid, const std::vector<std::vector<bool>>& detailKept,
  const std::vector<std::uint32_t>& parentOf, int B, int threads)
{
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  const double* alpha = grid.GetCoefficients();
  const std::size_t blocks = parentOf.size();
  BlockSums sums{ std::vector<double>(blocks, 0.0), std::vector<double>(blocks, 0.0),
    std::vector<std::array<int, 3>>(blocks, { 0, 0, 0 }) };
  std::mutex merge;
  // Summed per thread over its subspaces, then merged.
  ParallelFor(static_cast<std::int64_t>(subspaces.size()), threads, 1,
    [&](std::int64_t first, std::int64_t last)
    {
      BlockSums mine{ std::vector<double>(blocks, 0.0), std::vector<double>(blocks, 0.0),
        std::vector<std::array<int, 3>>(blocks, { 0, 0, 0 }) };
      RangeScratch scratch;
      std::vector<char> keptIn(detailKept.size()); // per detail block, for this subspace
      for (std::int64_t s = first; s < last; ++s)
      {
        const std::size_t si = static_cast<std::size_t>(s);
        const Subspace& sub = subspaces[si];
        const bool coarse = std::max({ sub.Level[0], sub.Level[1], sub.Level[2] }) <= B;
        bool matters = !sub.IsComplete();
        for (std::size_t d = 0; d < detailKept.size(); ++d)
        {
          keptIn[d] = detailKept[d][si];
          matters = matters || detailKept[d][si] != coarse;
        }
        if (!matters)
          continue;
        ForEachBlockRange(alpha, sub, B, scratch,
          [&](std::size_t b, double lo, double hi)
          {
            const bool kept = keptIn[parentOf[b]];
            if (kept && !coarse)
            {
              mine.Low[b] += std::min(0.0, lo);
              mine.High[b] += std::max(0.0, hi);
            }
            else if (!kept && coarse)
            {
              mine.Low[b] -= std::max(0.0, hi);
              mine.High[b] -= std::min(0.0, lo);
            }
            if (kept && !sub.IsComplete())
              for (int d = 0; d < 3; ++d)
                mine.Finest[b][d] = std::max(mine.Finest[b][d], sub.Level[d]);
          });
      }
      const std::lock_guard<std::mutex> lock(merge);
      for (std::size_t b = 0; b < blocks; ++b)
      {
        sums.Low[b] += mine.Low[b];
        sums.High[b] += mine.High[b];
        for (int d = 0; d < 3; ++d)
          sums.Finest[b][d] = std::max(sums.Finest[b][d], mine.Finest[b][d]);
      }
    });
  return sums;
}
} // namespace

//------------------------------------------------------------------------------
int BlockTable::DefaultBlockLevel(int finestLevel)
{
  // Finer blocks skip more empty space; building them costs (subspaces x blocks).
  return std::min(6, std::max(0, finestLevel - 4));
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

  // The choice of subspaces, on blocks of at most 16^3 (each a cube of 2^(B - D) blocks).
  const int D = std::min(blockLevel, MaxDetailLevel);
  const DetailChoice choice = ChooseSubspaces(grid, eps, truncation, D, threads);
  // Kept lists; detail blocks with the same subspaces share one range, so the walker goes on
  // across them. The finest levels of complete kept subspaces hold on the whole detail block.
  std::map<std::vector<bool>, std::int32_t> sets;
  std::vector<std::int32_t> detailSet(choice.Kept.size());
  std::vector<std::array<int, 3>> detailFinest(choice.Kept.size(), { 0, 0, 0 });
  for (std::size_t b = 0; b < choice.Kept.size(); ++b)
  {
    const std::vector<bool>& kept = choice.Kept[b];
    auto found = sets.find(kept);
    if (found == sets.end())
    {
      const std::int64_t begin = static_cast<std::int64_t>(this->Kept.size());
      for (std::size_t s = 0; s < S; ++s)
        if (kept[s])
          this->Kept.push_back(static_cast<int>(s));
      this->KeptSets.emplace_back(begin, static_cast<std::int64_t>(this->Kept.size()));
      found = sets.emplace(kept, static_cast<std::int32_t>(this->KeptSets.size() - 1)).first;
    }
    detailSet[b] = found->second;
    for (std::size_t s = 0; s < S; ++s)
      if (kept[s] && subspaces[s].IsComplete())
        for (int d = 0; d < 3; ++d)
          detailFinest[b][d] = std::max(detailFinest[b][d], subspaces[s].Level[d]);
  }

  const int B = blockLevel;
  const std::int64_t perAxis = std::int64_t(1) << B;
  const std::size_t blocks = static_cast<std::size_t>(perAxis * perAxis * perAxis);
  std::vector<std::uint32_t> parentOf(blocks, 0); // the detail block holding each block
  if (choice.Kept.size() > 1)
    for (std::size_t b = 0; b < blocks; ++b)
    {
      const auto block = BlockCoordinates(static_cast<std::int64_t>(b), perAxis);
      parentOf[b] = static_cast<std::uint32_t>(
        ((block[2] >> (B - D)) * (perAxis >> (B - D)) + (block[1] >> (B - D))) *
          (perAxis >> (B - D)) +
        (block[0] >> (B - D)));
    }
  const BlockSums sums = SumBlockRanges(grid, choice.Kept, parentOf, B, threads);

  // Value bounds on the (finer) walker blocks. The grid at the block corners equals its part of
  // levels <= B in every axis, trilinear inside a block.
  const std::vector<double> cornerValue = CornerValues(grid, B, threads);
  const std::int64_t corners = perAxis + 1;
  this->Blocks.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b)
  {
    const auto block = BlockCoordinates(static_cast<std::int64_t>(b), perAxis);
    const std::size_t parent = parentOf[b];
    Block& info = this->Blocks[b];
    info.KeptSet = detailSet[parent];
    for (int d = 0; d < 3; ++d)
      info.FinestLevel[d] = std::max(detailFinest[parent][d], sums.Finest[b][d]);
    info.DroppedBound = choice.Dropped[parent];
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
    info.Min += sums.Low[b];
    info.Max += sums.High[b];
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
