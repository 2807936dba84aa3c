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
WalkTerms::WalkTerms(const SparseGrid& grid, std::shared_ptr<const BlockTable> table)
  : Table(std::move(table))
{
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  // Terms of every subspace, in Layout order; the same order in all three orientations.
  std::vector<std::pair<std::int32_t, std::int32_t>> termsOf(subspaces.size()); // first, count
  std::vector<std::array<int, 3>> termLevel;
  for (std::size_t s = 0; s < subspaces.size(); ++s)
  {
    const Subspace& sub = subspaces[s];
    const std::array<std::int64_t, 3> stride = { 1, sub.Extent[0], sub.Extent[0] * sub.Extent[1] };
    std::array<int, 3> first, count;
    for (int e = 0; e < 3; ++e)
    {
      first[e] = sub.Level[e] == 0 ? 0 : sub.Level[e] + 1;
      count[e] = sub.Level[e] == 0 ? 2 : 1;
    }
    termsOf[s] = { static_cast<std::int32_t>(termLevel.size()), count[0] * count[1] * count[2] };
    for (int z = 0; z < count[2]; ++z)
      for (int y = 0; y < count[1]; ++y)
        for (int x = 0; x < count[0]; ++x)
        {
          const std::array<int, 3> slot = { first[0] + x, first[1] + y, first[2] + z };
          for (int d = 0; d < 3; ++d)
          {
            const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
            Arrays& a = this->ByAxis[d];
            a.Offset.push_back(sub.Offset);
            a.StrideD.push_back(stride[d]);
            a.Stride1.push_back(stride[e1]);
            a.Stride2.push_back(stride[e2]);
            a.SlotD.push_back(slot[d]);
            a.Slot1.push_back(slot[e1]);
            a.Slot2.push_back(slot[e2]);
          }
          termLevel.push_back(sub.Level);
        }
  }
  const auto& kept = this->Table->GetKept();
  for (const auto& range : this->Table->GetKeptSets())
  {
    Set set;
    for (int d = 0; d < 3; ++d)
    {
      std::vector<std::int32_t>& terms = set.Terms[d];
      for (std::int64_t k = range.first; k < range.second; ++k)
      {
        const auto [first, count] =
          termsOf[static_cast<std::size_t>(kept[static_cast<std::size_t>(k)])];
        for (std::int32_t t = first; t < first + count; ++t)
          terms.push_back(t);
      }
      std::stable_sort(terms.begin(), terms.end(),
        [&](std::int32_t a, std::int32_t b) { return termLevel[a][d] > termLevel[b][d]; });
      set.Changed[d].fill(0);
      for (std::int32_t t : terms)
        for (int L = 0; L <= termLevel[t][d]; ++L)
          ++set.Changed[d][static_cast<std::size_t>(L)];
    }
    this->Sets.push_back(std::move(set));
  }
}

//------------------------------------------------------------------------------
RayWalker::RayWalker(const SparseGrid& grid, const WalkTerms& terms)
  : Alpha(grid.GetCoefficients())
  , Terms(terms)
  , Table(terms.GetTable())
  , GridBounds(grid.GetBounds())
{
}

//------------------------------------------------------------------------------
void RayWalker::SetCells(const std::array<std::int64_t, 3>& cells)
{
  this->Cell = cells;
  for (int d = 0; d < 3; ++d)
  {
    this->K0[d][0] = 1.0;
    this->K1[d][0] = -1.0;
    this->J[d][0] = 0;
    this->K0[d][1] = 0.0;
    this->K1[d][1] = 1.0;
    this->J[d][1] = 1;
    const int L = this->Finest[d];
    for (int l = 1; l <= L; ++l)
      PieceOfCell(
        l, cells[d] >> (L - l), this->K0[d][l + 1], this->K1[d][l + 1], this->J[d][l + 1]);
  }
}

//------------------------------------------------------------------------------
Cubic RayWalker::Seed(const double u[3]) const
{
  // Value at u and slope of every slot of every axis.
  double v[3][MaxSlots], g[3][MaxSlots];
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k < this->Finest[d] + 2; ++k)
    {
      v[d][k] = this->K0[d][k] + this->K1[d][k] * u[d];
      g[d][k] = this->K1[d][k] * this->B[d];
    }
  const WalkTerms::Arrays& a = this->Terms.GetArrays(0);
  const std::vector<std::int32_t>& terms = this->Current->Terms[0];
  const std::int64_t *offset = a.Offset.data(), *sx = a.StrideD.data(), *sy = a.Stride1.data(),
                     *sz = a.Stride2.data();
  const std::int32_t *slotX = a.SlotD.data(), *slotY = a.Slot1.data(), *slotZ = a.Slot2.data();
  const std::int64_t *jx = this->J[0].data(), *jy = this->J[1].data(), *jz = this->J[2].data();
  const double* alpha = this->Alpha;
  const int n = static_cast<int>(terms.size());
  const std::int32_t* index = terms.data();
  double c0 = 0.0, c1 = 0.0, c2 = 0.0, c3 = 0.0;
#pragma omp simd reduction(+ : c0, c1, c2, c3)
  for (int k = 0; k < n; ++k)
  {
    const std::int32_t t = index[k];
    const int x = slotX[t], y = slotY[t], z = slotZ[t];
    const double c = alpha[offset[t] + sx[t] * jx[x] + sy[t] * jy[y] + sz[t] * jz[z]];
    const double p0 = v[1][y] * v[2][z], p1 = v[1][y] * g[2][z] + g[1][y] * v[2][z],
                 p2 = g[1][y] * g[2][z];
    c0 += c * (v[0][x] * p0);
    c1 += c * (v[0][x] * p1 + g[0][x] * p0);
    c2 += c * (v[0][x] * p2 + g[0][x] * p1);
    c3 += c * (g[0][x] * p2);
  }
  return { c0, c1, c2, c3 };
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
  double afterK0[MaxSlots], afterK1[MaxSlots];
  std::int64_t afterJ[MaxSlots];
  for (int l = planeLevel; l <= L; ++l)
    PieceOfCell(l, to >> (L - l), afterK0[l + 1], afterK1[l + 1], afterJ[l + 1]);
  const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
  // Value at s and slope of every slot of the two other axes.
  double v1[MaxSlots], g1[MaxSlots], v2[MaxSlots], g2[MaxSlots];
  const double u1 = this->A[e1] + s * this->B[e1];
  const double u2 = this->A[e2] + s * this->B[e2];
  for (int k = 0; k < this->Finest[e1] + 2; ++k)
  {
    v1[k] = this->K0[e1][k] + this->K1[e1][k] * u1;
    g1[k] = this->K1[e1][k] * this->B[e1];
  }
  for (int k = 0; k < this->Finest[e2] + 2; ++k)
  {
    v2[k] = this->K0[e2][k] + this->K1[e2][k] * u2;
    g2[k] = this->K1[e2][k] * this->B[e2];
  }
  const double b = this->B[d];
  const WalkTerms::Arrays& terms = this->Terms.GetArrays(d);
  const std::int32_t* index = this->Current->Terms[d].data();
  const int changed = this->Current->Changed[d][static_cast<std::size_t>(planeLevel)];
  const std::int64_t* offset = terms.Offset.data();
  const std::int64_t *strideD = terms.StrideD.data(), *stride1 = terms.Stride1.data(),
                     *stride2 = terms.Stride2.data();
  const std::int32_t *slotD = terms.SlotD.data(), *slot1 = terms.Slot1.data(),
                     *slot2 = terms.Slot2.data();
  const std::int64_t *jBefore = this->J[d].data(), *j1 = this->J[e1].data(),
                     *j2 = this->J[e2].data();
  const double* kBefore = this->K1[d].data();
  const double* alpha = this->Alpha;
  double c1 = 0.0, c2 = 0.0, c3 = 0.0;
  // On the plane the old and new pieces agree (both 1 at the level-L peak, same hat; both 0 at
  // support edges): only the slope changes, so the difference is a1 t times the other axes.
#pragma omp simd reduction(+ : c1, c2, c3)
  for (int k = 0; k < changed; ++k)
  {
    const std::int32_t t = index[k];
    const int sd = slotD[t], s1 = slot1[t], s2 = slot2[t];
    const std::int64_t base = offset[t] + stride1[t] * j1[s1] + stride2[t] * j2[s2];
    const double alphaBefore = alpha[base + strideD[t] * jBefore[sd]];
    const double alphaNow = alpha[base + strideD[t] * afterJ[sd]];
    const double a1 = (alphaNow * afterK1[sd] - alphaBefore * kBefore[sd]) * b;
    c1 += a1 * (v1[s1] * v2[s2]);
    c2 += a1 * (v1[s1] * g2[s2] + g1[s1] * v2[s2]);
    c3 += a1 * (g1[s1] * g2[s2]);
  }
  c[1] += c1;
  c[2] += c2;
  c[3] += c3;
  for (int l = planeLevel; l <= L; ++l)
  {
    this->K0[d][l + 1] = afterK0[l + 1];
    this->K1[d][l + 1] = afterK1[l + 1];
    this->J[d][l + 1] = afterJ[l + 1];
  }
  this->Cell[d] = to;
}

} // namespace sparsegrid
