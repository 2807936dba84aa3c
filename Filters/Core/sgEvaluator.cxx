#include "sgEvaluator.h"

#include "sgHatTree.h"
#include "sgMemory.h"
#include "sgParallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace sparsegrid
{

namespace
{
constexpr int MaxSlots = MaxLevel + 2;

/// Slots of a 1D level: the two boundary hats of level 0, or the one slot l + 1.
std::pair<int, int> SlotsOfLevel(int l)
{
  return l == 0 ? std::make_pair(0, 2) : std::make_pair(l + 1, l + 2);
}

enum PointKind : unsigned char
{
  Inside,
  Outside,
  NotFinite
};
} // namespace

//------------------------------------------------------------------------------
std::vector<bool> TruncateSubspaces(const std::vector<double>& maxAbs, double eps, double& dropped)
{
  std::vector<bool> kept(maxAbs.size(), true);
  dropped = 0.0;
  std::vector<int> order(maxAbs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return maxAbs[a] < maxAbs[b]; });
  for (int s : order)
  {
    if (dropped + maxAbs[s] > eps)
    {
      break;
    }
    dropped += maxAbs[s];
    kept[s] = false;
  }
  return kept;
}

//------------------------------------------------------------------------------
Evaluator::Evaluator(const SparseGrid& grid, double eps, int threads)
  : Coefficients(grid.GetCoefficientBuffer())
  , GridLayout(grid.GetLayoutPointer())
  , WorldBounds(grid.GetBounds())
  , Levels(grid.GetLayout().GetMaxLevels())
  , Threads(threads)
  , Epsilon(eps)
{
  if (!(eps >= 0.0))
  {
    throw std::invalid_argument(
      "truncation tolerance eps must be >= 0, got " + std::to_string(eps));
  }
  const std::vector<bool> kept = eps > 0.0
    ? TruncateSubspaces(grid.SubspaceMaxAbs(threads), eps, this->DroppedBound)
    : std::vector<bool>(grid.GetLayout().GetSubspaces().size(), true);
  this->Keep(grid.GetLayout(), kept);
}

//------------------------------------------------------------------------------
Evaluator::Evaluator(
  const SparseGrid& grid, const std::vector<bool>& kept, double droppedBound, int threads)
  : Coefficients(grid.GetCoefficientBuffer())
  , GridLayout(grid.GetLayoutPointer())
  , WorldBounds(grid.GetBounds())
  , Levels(grid.GetLayout().GetMaxLevels())
  , Threads(threads)
  , Epsilon(droppedBound)
  , DroppedBound(droppedBound)
{
  this->Keep(grid.GetLayout(), kept);
}

//------------------------------------------------------------------------------
Evaluator::Evaluator(const Evaluator& other, const std::vector<bool>& kept, double droppedBound)
  : Coefficients(other.Coefficients)
  , GridLayout(other.GridLayout)
  , WorldBounds(other.WorldBounds)
  , Levels(other.Levels)
  , Threads(other.Threads)
  , Epsilon(droppedBound)
  , DroppedBound(droppedBound)
  , TreeCoefficients(other.TreeCoefficients)
{
  this->Keep(*this->GridLayout, kept);
}

//------------------------------------------------------------------------------
void Evaluator::KeepSlots(const Layout& layout, const std::vector<bool>& kept)
{
  // A path raises one slot at a time (none from slot 0, the boundary hat 1 - x): what a slot
  // triple reaches is its own subspace and what its successors reach, found from the top down.
  const int sx = this->Levels[0] + 2, sy = this->Levels[1] + 2, sz = this->Levels[2] + 2;
  this->KeptSlots.assign(static_cast<std::size_t>(sx) * sy * sz, 0);
  auto at = [&](int x, int y, int z) -> unsigned char&
  { return this->KeptSlots[(static_cast<std::size_t>(z) * sy + y) * sx + x]; };
  auto level = [](int slot) { return slot < 2 ? 0 : slot - 1; };
  for (int z = sz - 1; z >= 0; --z)
    for (int y = sy - 1; y >= 0; --y)
      for (int x = sx - 1; x >= 0; --x)
      {
        const int s = layout.Find(level(x), level(y), level(z));
        unsigned char bits = s >= 0 && kept[static_cast<std::size_t>(s)] ? 3 : 0;
        if (x > 0 && x + 1 < sx)
          bits |= at(x + 1, y, z) & 2;
        if (y > 0 && y + 1 < sy)
          bits |= at(x, y + 1, z) & 2;
        if (z > 0 && z + 1 < sz)
          bits |= at(x, y, z + 1) & 2;
        at(x, y, z) = bits;
      }
}

//------------------------------------------------------------------------------
void Evaluator::Keep(const Layout& layout, const std::vector<bool>& kept)
{
  const auto& subspaces = layout.GetSubspaces();
  if (kept.size() != subspaces.size())
    throw std::invalid_argument("the kept subspaces need one entry per subspace of the grid");
  this->KeptSubspaces = static_cast<int>(std::count(kept.begin(), kept.end(), true));
  if (!layout.IsRegular())
  {
    this->Descending = true;
    if (!this->TreeCoefficients)
    {
      // Gathered once, so that a descent reads its coefficients in the order it visits nodes.
      const std::vector<std::int64_t>& index = layout.GetHatTree().GetCoefficientIndices();
      auto values = std::make_shared<std::vector<double>>(index.size());
      for (std::size_t n = 0; n < index.size(); ++n)
        (*values)[n] = index[n] < 0 ? 0.0 : this->Coefficients.get()[index[n]];
      AdviseHugePages(values->data(), values->size() * sizeof(double));
      this->TreeCoefficients = std::move(values);
    }
    if (this->KeptSubspaces < static_cast<int>(subspaces.size()))
      this->KeepSlots(layout, kept);
    return;
  }

  // Terms grouped by their (x, y) slots in ascending order, each group's terms in Layout order:
  // one pass counts them per slot pair, a second places them.
  constexpr int Pairs = MaxSlots * MaxSlots;
  std::vector<int> begin(Pairs + 1, 0);
  std::vector<std::int64_t> extentX(Pairs), extentXY(Pairs);
  auto forEachTerm = [&](auto&& visit)
  {
    for (std::size_t s = 0; s < subspaces.size(); ++s)
    {
      if (!kept[s])
        continue;
      const Subspace& sub = subspaces[s];
      const auto sx = SlotsOfLevel(sub.Level[0]);
      const auto sy = SlotsOfLevel(sub.Level[1]);
      const auto sz = SlotsOfLevel(sub.Level[2]);
      for (int x = sx.first; x < sx.second; ++x)
        for (int y = sy.first; y < sy.second; ++y)
          for (int z = sz.first; z < sz.second; ++z)
            visit(sub, x, y, z);
    }
  };
  forEachTerm([&](const Subspace&, int x, int y, int) { ++begin[x * MaxSlots + y + 1]; });
  for (int k = 0; k < Pairs; ++k)
    begin[k + 1] += begin[k];
  this->Terms.resize(static_cast<std::size_t>(begin[Pairs]));
  std::vector<int> next(begin.begin(), begin.end() - 1);
  forEachTerm(
    [&](const Subspace& sub, int x, int y, int z)
    {
      const int pair = x * MaxSlots + y;
      extentX[pair] = sub.Extent[0];
      extentXY[pair] = sub.Extent[0] * sub.Extent[1];
      this->Terms[static_cast<std::size_t>(next[pair]++)] = { z, sub.Offset };
    });
  for (int pair = 0; pair < Pairs; ++pair)
    if (begin[pair + 1] > begin[pair])
      this->Groups.push_back({ pair / MaxSlots, pair % MaxSlots, extentX[pair], extentXY[pair],
        begin[pair], begin[pair + 1] });
}

//------------------------------------------------------------------------------
template <bool WithGradient>
void Evaluator::EvaluateBatch(const double* xyz, int count, double* out) const
{
  constexpr int B = Batch;
  alignas(64) std::int64_t J[3][MaxSlots][B];
  alignas(64) double P[3][MaxSlots][B];
  alignas(64) double D[3][MaxSlots][B];
  PointKind kind[B];

  // 1D hats: for every slot, the index of the one hat whose support holds [u, u + h), its value
  // and its one-sided derivative in unit coordinates.
  for (int p = 0; p < B; ++p)
  {
    kind[p] = Outside;
    double unit[3] = { 0.0, 0.0, 0.0 };
    if (p < count)
    {
      kind[p] = Inside;
      for (int d = 0; d < 3; ++d)
      {
        const double x = xyz[3 * p + d];
        const double lo = this->WorldBounds[2 * d];
        const double hi = this->WorldBounds[2 * d + 1];
        if (!std::isfinite(x))
        {
          kind[p] = NotFinite;
        }
        else if (kind[p] == Inside && (x < lo || x > hi))
        {
          kind[p] = Outside;
        }
        else
        {
          unit[d] = std::min(1.0, std::max(0.0, (x - lo) / (hi - lo)));
        }
      }
    }
    const bool inside = kind[p] == Inside;
    for (int d = 0; d < 3; ++d)
    {
      const double u = unit[d];
      J[d][0][p] = 0;
      P[d][0][p] = inside ? 1.0 - u : 0.0;
      D[d][0][p] = inside ? -1.0 : 0.0;
      J[d][1][p] = 1;
      P[d][1][p] = inside ? u : 0.0;
      D[d][1][p] = inside ? 1.0 : 0.0;
      double scale = 1.0;
      for (int l = 1; l <= this->Levels[d]; ++l)
      {
        scale *= 2.0;
        const double t = u * scale;
        const std::int64_t last = (std::int64_t(1) << l) - 1;
        const std::int64_t i = std::min(static_cast<std::int64_t>(t) | 1, last);
        const double r = t - static_cast<double>(i);
        J[d][l + 1][p] = inside ? i >> 1 : 0;
        P[d][l + 1][p] = inside ? 1.0 - std::abs(r) : 0.0;
        D[d][l + 1][p] = inside ? (r < 0.0 ? scale : -scale) : 0.0;
      }
    }
  }

  alignas(64) double value[B] = {};
  alignas(64) double gx[B] = {};
  alignas(64) double gy[B] = {};
  alignas(64) double gz[B] = {};
  const double* alpha = this->Coefficients.get();
  if (this->Descending)
  {
    for (int p = 0; p < count; ++p)
    {
      if (kind[p] != Inside)
        continue;
      std::int64_t js[3][MaxSlots];
      double ps[3][MaxSlots], ds[3][MaxSlots];
      for (int d = 0; d < 3; ++d)
        for (int k = 0; k < this->Levels[d] + 2; ++k)
        {
          js[d][k] = J[d][k][p];
          ps[d][k] = P[d][k][p];
          ds[d][k] = D[d][k][p];
        }
      const std::int64_t* j[3] = { js[0], js[1], js[2] };
      const double* pp[3] = { ps[0], ps[1], ps[2] };
      const double* dd[3] = { ds[0], ds[1], ds[2] };
      double sum[4] = { 0.0, 0.0, 0.0, 0.0 };
      this->Descend<WithGradient>(j, pp, dd, sum);
      value[p] = sum[0];
      gx[p] = sum[1];
      gy[p] = sum[2];
      gz[p] = sum[3];
    }
  }
  for (const Group& group : this->Groups)
  {
    alignas(64) double w[B];
    alignas(64) double wdx[B];
    alignas(64) double wdy[B];
    alignas(64) std::int64_t base[B];
    const double* px = P[0][group.SlotX];
    const double* py = P[1][group.SlotY];
    for (int p = 0; p < B; ++p)
    {
      w[p] = px[p] * py[p];
      base[p] = J[0][group.SlotX][p] + group.ExtentX * J[1][group.SlotY][p];
      if (WithGradient)
      {
        wdx[p] = D[0][group.SlotX][p] * py[p];
        wdy[p] = px[p] * D[1][group.SlotY][p];
      }
    }
    const std::int64_t strideZ = group.ExtentXY;
    for (int t = group.TermBegin; t < group.TermEnd; ++t)
    {
      const double* a = alpha + this->Terms[t].Offset;
      const std::int64_t* jz = J[2][this->Terms[t].SlotZ];
      const double* pz = P[2][this->Terms[t].SlotZ];
      const double* dz = D[2][this->Terms[t].SlotZ];
#pragma omp simd
      for (int p = 0; p < B; ++p)
      {
        const double c = a[base[p] + strideZ * jz[p]];
        value[p] += c * (w[p] * pz[p]);
        if (WithGradient)
        {
          gx[p] += c * (wdx[p] * pz[p]);
          gy[p] += c * (wdy[p] * pz[p]);
          gz[p] += c * (w[p] * dz[p]);
        }
      }
    }
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int p = 0; p < count; ++p)
  {
    if (!WithGradient)
    {
      out[p] = kind[p] == Inside ? value[p] : (kind[p] == NotFinite ? nan : 0.0);
      continue;
    }
    const double g[3] = { gx[p], gy[p], gz[p] };
    for (int d = 0; d < 3; ++d)
    {
      const double extent = this->WorldBounds[2 * d + 1] - this->WorldBounds[2 * d];
      out[3 * p + d] = kind[p] == Inside ? g[d] / extent : (kind[p] == NotFinite ? nan : 0.0);
    }
  }
}

//------------------------------------------------------------------------------
namespace
{
/// One point's descent of a hat tree. Slots as in EvaluateBatch; a node's slot along d rises by
/// one per step down along d. The hats along the last axis a path raised form a chain, walked as
/// a loop, with the subtrees along the later axes hanging from each of its hats.
template <bool WithGradient>
struct Descent
{
  const HatTree::Node* Nodes;
  const double* Alpha;                    ///< in node order
  const std::vector<unsigned char>& Kept; ///< Evaluator::KeptSlots
  const std::array<int, 3>& Levels;
  const std::int64_t* const* J;
  const double* const* P;
  const double* const* D;
  double Sum[4] = { 0.0, 0.0, 0.0, 0.0 }; ///< value and gradient, in registers while it runs
  int Slot[3] = { 0, 0, 0 };

  /// Evaluator::KeptSlots' bits for the current slots (3, both, when every subspace is kept).
  unsigned KeptBits() const
  {
    if (this->Kept.empty())
      return 3;
    const std::size_t sx = static_cast<std::size_t>(this->Levels[0]) + 2,
                      sy = static_cast<std::size_t>(this->Levels[1]) + 2;
    return this->Kept[(static_cast<std::size_t>(this->Slot[2]) * sy +
                        static_cast<std::size_t>(this->Slot[1])) *
        sx +
      static_cast<std::size_t>(this->Slot[0])];
  }

  void Add(std::int32_t n)
  {
    if (!(this->KeptBits() & 1))
      return;
    const double c = this->Alpha[n];
    const double px = this->P[0][this->Slot[0]], py = this->P[1][this->Slot[1]],
                 pz = this->P[2][this->Slot[2]];
    this->Sum[0] += c * (px * py * pz);
    if (WithGradient)
    {
      this->Sum[1] += c * (this->D[0][this->Slot[0]] * py * pz);
      this->Sum[2] += c * (px * this->D[1][this->Slot[1]] * pz);
      this->Sum[3] += c * (px * py * this->D[2][this->Slot[2]]);
    }
  }

  /// The child of node n along d on the point's side, or -1.
  std::int32_t Down(std::int32_t n, int d) const
  {
    const int slot = this->Slot[d];
    if (slot > this->Levels[d])
      return -1;
    const int side = slot < 2 ? 0 : static_cast<int>(this->J[d][slot + 1] & 1);
    return this->Nodes[n].Child[static_cast<std::size_t>(d)][static_cast<std::size_t>(side)];
  }

  /// Node n's subtrees along the axes after A, in order.
  template <int A>
  void Branches(std::int32_t n)
  {
    if constexpr (A < 2)
    {
      this->Chain<A + 1>(this->Down(n, A + 1));
      this->Branches<A + 1>(n);
    }
  }

  /// The chain along A from node n (one step down along A from its parent), with its branches.
  template <int A>
  void Chain(std::int32_t n)
  {
    if (n < 0)
      return;
    const int first = this->Slot[A]++;
    // Slots only rise along a chain: where nothing kept is within reach, nothing further is.
    for (; n >= 0 && (this->KeptBits() & 2); n = this->Down(n, A), ++this->Slot[A])
    {
      this->Add(n);
      this->Branches<A>(n);
    }
    this->Slot[A] = first;
  }
};
} // namespace

//------------------------------------------------------------------------------
template <bool WithGradient>
void Evaluator::Descend(
  const std::int64_t* j[3], const double* p[3], const double* dp[3], double sum[4]) const
{
  const Layout& layout = *this->GridLayout;
  const HatTree& tree = layout.GetHatTree();
  Descent<WithGradient> descent{ tree.GetNodes().data(), this->TreeCoefficients->data(),
    this->KeptSlots, this->Levels, j, p, dp };
  const std::vector<std::int32_t>& roots = tree.GetRoots();
  for (std::size_t r = 0; r < roots.size(); ++r)
  {
    if (roots[r] < 0)
      continue;
    // Roots in z, y, x order: the boundary slots 0 and 1 per axis, or level 1 (slot 2).
    for (int d = 0; d < 3; ++d)
      descent.Slot[d] = layout.HasBoundary() ? static_cast<int>((r >> d) & 1) : 2;
    if (!(descent.KeptBits() & 2))
      continue;
    descent.Add(roots[r]);
    descent.template Chain<0>(descent.Down(roots[r], 0));
    descent.template Branches<0>(roots[r]);
  }
  std::copy(descent.Sum, descent.Sum + 4, sum);
}

//------------------------------------------------------------------------------
void Evaluator::Evaluate(const double* xyz, std::int64_t count, double* values) const
{
  const std::int64_t batches = (count + Batch - 1) / Batch;
  ParallelFor(batches, this->Threads, 256,
    [&](std::int64_t first, std::int64_t last)
    {
      for (std::int64_t b = first; b < last; ++b)
      {
        const std::int64_t begin = b * Batch;
        const int n = static_cast<int>(std::min<std::int64_t>(Batch, count - begin));
        this->EvaluateBatch<false>(xyz + 3 * begin, n, values + begin);
      }
    });
}

//------------------------------------------------------------------------------
void Evaluator::Gradient(const double* xyz, std::int64_t count, double* gradients) const
{
  const std::int64_t batches = (count + Batch - 1) / Batch;
  ParallelFor(batches, this->Threads, 128,
    [&](std::int64_t first, std::int64_t last)
    {
      for (std::int64_t b = first; b < last; ++b)
      {
        const std::int64_t begin = b * Batch;
        const int n = static_cast<int>(std::min<std::int64_t>(Batch, count - begin));
        this->EvaluateBatch<true>(xyz + 3 * begin, n, gradients + 3 * begin);
      }
    });
}

//------------------------------------------------------------------------------
double Evaluator::Evaluate(double x, double y, double z) const
{
  const double xyz[3] = { x, y, z };
  double value = 0.0;
  this->EvaluateBatch<false>(xyz, 1, &value);
  return value;
}

} // namespace sparsegrid
