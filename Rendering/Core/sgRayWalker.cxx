#include "sgRayWalker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sparsegrid
{

namespace
{
/// 2^l for the hat slopes, without a call per crossing.
struct PowersOfTwo
{
  double Value[MaxLevel + 2];
  PowersOfTwo()
  {
    for (int l = 0; l <= MaxLevel + 1; ++l)
      this->Value[l] = std::ldexp(1.0, l);
  }
};
const PowersOfTwo Powers;

/// Linear piece of the level-l hat over cell q of level l (l >= 1): the hat of odd index q | 1,
/// rising on even q, falling on odd q; value k0 + k1 u.
void PieceOfCell(int l, std::int64_t q, double& k0, double& k1, std::int64_t& j)
{
  const std::int64_t i = q | 1;
  const double sign = (q & 1) ? -1.0 : 1.0;
  k1 = sign * Powers.Value[l];
  k0 = 1.0 - sign * static_cast<double>(i);
  j = i >> 1;
}

int TrailingZeros(std::int64_t m)
{
  return __builtin_ctzll(static_cast<unsigned long long>(m));
}
} // namespace

//------------------------------------------------------------------------------
RayWalker::RayWalker(const SparseGrid& grid, const BlockTable& table)
  : Alpha(grid.GetCoefficients())
  , Subspaces(grid.GetLayout().GetSubspaces())
  , Table(table)
  , GridBounds(grid.GetBounds())
  , KeptFlag(grid.GetLayout().GetSubspaces().size(), 0)
{
  for (int d = 0; d < 3; ++d)
  {
    std::vector<int>& order = this->SubspacesByLevel[d];
    order.resize(this->Subspaces.size());
    for (std::size_t s = 0; s < order.size(); ++s)
      order[s] = static_cast<int>(s);
    std::stable_sort(order.begin(), order.end(),
      [&](int a, int b) { return this->Subspaces[a].Level[d] > this->Subspaces[b].Level[d]; });
  }
}

//------------------------------------------------------------------------------
void RayWalker::UseBlock(const BlockTable::Block& block)
{
  this->Finest = block.FinestLevel;
  if (block.KeptBegin == this->CurrentKeptBegin && block.KeptEnd == this->CurrentKeptEnd)
    return;
  this->CurrentKeptBegin = block.KeptBegin;
  this->CurrentKeptEnd = block.KeptEnd;
  const std::vector<int>& kept = this->Table.GetKept();
  for (std::int64_t k = block.KeptBegin; k < block.KeptEnd; ++k)
    this->KeptFlag[static_cast<std::size_t>(kept[static_cast<std::size_t>(k)])] = 1;
  for (int d = 0; d < 3; ++d)
  {
    std::vector<Term>& terms = this->TermsByAxis[d];
    terms.clear();
    this->ChangedTerms[d].fill(0);
    for (int s : this->SubspacesByLevel[d])
    {
      if (!this->KeptFlag[static_cast<std::size_t>(s)])
        continue;
      const Subspace& sub = this->Subspaces[static_cast<std::size_t>(s)];
      const std::array<std::int64_t, 3> stride = { 1, sub.Extent[0], sub.Extent[0] * sub.Extent[1] };
      // A boundary level splits into its two hats, so one hat per axis is active everywhere.
      std::array<int, 3> first, count;
      for (int e = 0; e < 3; ++e)
      {
        first[e] = sub.Level[e] == 0 ? 0 : sub.Level[e] + 1;
        count[e] = sub.Level[e] == 0 ? 2 : 1;
      }
      for (int z = 0; z < count[2]; ++z)
        for (int y = 0; y < count[1]; ++y)
          for (int x = 0; x < count[0]; ++x)
          {
            Term term;
            term.Offset = sub.Offset;
            term.Stride = stride;
            term.Slot = { static_cast<std::uint8_t>(first[0] + x), static_cast<std::uint8_t>(first[1] + y),
              static_cast<std::uint8_t>(first[2] + z) };
            term.Level = { static_cast<std::uint8_t>(sub.Level[0]), static_cast<std::uint8_t>(sub.Level[1]),
              static_cast<std::uint8_t>(sub.Level[2]) };
            terms.push_back(term);
          }
      for (int L = 0; L <= sub.Level[d]; ++L)
        this->ChangedTerms[d][static_cast<std::size_t>(L)] += count[0] * count[1] * count[2];
    }
  }
  for (std::int64_t k = block.KeptBegin; k < block.KeptEnd; ++k)
    this->KeptFlag[static_cast<std::size_t>(kept[static_cast<std::size_t>(k)])] = 0;
}

//------------------------------------------------------------------------------
void RayWalker::SetCells(const std::array<std::int64_t, 3>& cells)
{
  this->Cell = cells;
  for (int d = 0; d < 3; ++d)
  {
    this->Slots[d][0] = { 1.0, -1.0, 0 };
    this->Slots[d][1] = { 0.0, 1.0, 1 };
    const int L = this->Finest[d];
    for (int l = 1; l <= L; ++l)
    {
      SlotState& slot = this->Slots[d][static_cast<std::size_t>(l + 1)];
      PieceOfCell(l, cells[d] >> (L - l), slot.K0, slot.K1, slot.J);
    }
  }
}

//------------------------------------------------------------------------------
Cubic RayWalker::Seed(const double u[3]) const
{
  Cubic c = { 0.0, 0.0, 0.0, 0.0 };
  for (const Term& term : this->TermsByAxis[0])
  {
    double v[3], g[3];
    std::int64_t index = term.Offset;
    for (int d = 0; d < 3; ++d)
    {
      const SlotState& slot = this->Slots[d][term.Slot[d]];
      v[d] = slot.K0 + slot.K1 * u[d];
      g[d] = slot.K1 * this->B[d];
      index += term.Stride[d] * slot.J;
    }
    const double a = this->Alpha[index];
    const double p0 = v[1] * v[2], p1 = v[1] * g[2] + g[1] * v[2], p2 = g[1] * g[2];
    c[0] += a * (v[0] * p0);
    c[1] += a * (v[0] * p1 + g[0] * p0);
    c[2] += a * (v[0] * p2 + g[0] * p1);
    c[3] += a * (g[0] * p2);
  }
  return c;
}

//------------------------------------------------------------------------------
double RayWalker::NextCrossing(int d) const
{
  const int L = this->Finest[d];
  std::int64_t plane;
  if (this->B[d] > 0.0 && this->Cell[d] < this->CellMax[d])
    plane = this->Cell[d] + 1;
  else if (this->B[d] < 0.0 && this->Cell[d] > this->CellMin[d])
    plane = this->Cell[d];
  else
    return std::numeric_limits<double>::infinity();
  return (static_cast<double>(plane) / Powers.Value[L] - this->A[d]) / this->B[d];
}

//------------------------------------------------------------------------------
void RayWalker::Cross(int d, double s, Cubic& c)
{
  const int L = this->Finest[d];
  const std::int64_t from = this->Cell[d];
  const std::int64_t to = from + (this->B[d] > 0.0 ? 1 : -1);
  const std::int64_t plane = std::max(from, to);
  const int planeLevel = L - TrailingZeros(plane);

  // The pieces after the crossing, for the levels that change.
  std::array<SlotState, MaxSlots> after;
  for (int l = planeLevel; l <= L; ++l)
  {
    SlotState& slot = after[static_cast<std::size_t>(l + 1)];
    PieceOfCell(l, to >> (L - l), slot.K0, slot.K1, slot.J);
  }
  const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
  const double u1 = this->A[e1] + s * this->B[e1];
  const double u2 = this->A[e2] + s * this->B[e2];
  const double b = this->B[d];
  const std::vector<Term>& terms = this->TermsByAxis[d];
  const int changed = this->ChangedTerms[d][static_cast<std::size_t>(planeLevel)];
  for (int k = 0; k < changed; ++k)
  {
    const Term& term = terms[static_cast<std::size_t>(k)];
    const int l = term.Level[d];
    const SlotState& before = this->Slots[d][term.Slot[d]];
    const SlotState& now = after[term.Slot[d]];
    const SlotState& s1 = this->Slots[e1][term.Slot[e1]];
    const SlotState& s2 = this->Slots[e2][term.Slot[e2]];
    const std::int64_t base = term.Offset + term.Stride[e1] * s1.J + term.Stride[e2] * s2.J;
    const double alphaBefore = this->Alpha[base + term.Stride[d] * before.J];
    const double alphaNow = this->Alpha[base + term.Stride[d] * now.J];
    // On the plane the changing hats are exactly 1 (the level-L peak) or 0 (support edges).
    const double v = l == planeLevel ? 1.0 : 0.0;
    const double a0 = (alphaNow - alphaBefore) * v;
    const double a1 = (alphaNow * now.K1 - alphaBefore * before.K1) * b;
    const double v1 = s1.K0 + s1.K1 * u1, g1 = s1.K1 * this->B[e1];
    const double v2 = s2.K0 + s2.K1 * u2, g2 = s2.K1 * this->B[e2];
    const double p0 = v1 * v2, p1 = v1 * g2 + g1 * v2, p2 = g1 * g2;
    c[0] += a0 * p0;
    c[1] += a0 * p1 + a1 * p0;
    c[2] += a0 * p2 + a1 * p1;
    c[3] += a1 * p2;
  }
  for (int l = planeLevel; l <= L; ++l)
    this->Slots[d][static_cast<std::size_t>(l + 1)] = after[static_cast<std::size_t>(l + 1)];
  this->Cell[d] = to;
}

} // namespace sparsegrid
