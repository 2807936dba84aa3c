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

/// The coefficient of hat numbers j (x, y, z) in an incomplete subspace; 0 when it is absent.
double HeldCoefficient(
  const double* alpha, std::int64_t offset, const HatSet& hats, const std::int64_t j[3])
{
  const std::int64_t k = hats.Find(static_cast<std::uint32_t>(j[0]),
    static_cast<std::uint32_t>(j[1]), static_cast<std::uint32_t>(j[2]));
  return k < 0 ? 0.0 : alpha[offset + k];
}

/// Smallest and largest hat number of an incomplete subspace per axis (x, y, z as pairs).
std::array<std::uint32_t, 6> HatRange(const Subspace& sub)
{
  std::array<std::uint32_t, 6> range = { 0, 0, 0, 0, 0, 0 };
  if (sub.IsComplete())
    return range;
  for (int d = 0; d < 3; ++d)
    range[2 * d] = std::numeric_limits<std::uint32_t>::max();
  for (const HatNumbers& j : sub.Hats->GetHats())
    for (int d = 0; d < 3; ++d)
    {
      range[2 * d] = std::min(range[2 * d], j[d]);
      range[2 * d + 1] = std::max(range[2 * d + 1], j[d]);
    }
  return range;
}

/// Whether hat number j lies in [range[k], range[k + 1]].
inline bool InRange(const std::array<std::uint32_t, 6>& range, int k, std::int64_t j)
{
  return j >= range[k] && j <= range[k + 1];
}

/// Adds c times the product of three linear factors (value v, slope g in t) to the cubic sums.
inline void AddProduct(double c, double vx, double gx, double vy, double gy, double vz, double gz,
  double& c0, double& c1, double& c2, double& c3)
{
  const double p0 = vy * vz, p1 = vy * gz + gy * vz, p2 = gy * gz;
  c0 += c * (vx * p0);
  c1 += c * (vx * p1 + gx * p0);
  c2 += c * (vx * p2 + gx * p1);
  c3 += c * (gx * p2);
}

/// Adds a slope change a1 (the term a1 t) times two linear factors to the cubic sums.
inline void AddSlopeChange(
  double a1, double v1, double g1, double v2, double g2, double& c1, double& c2, double& c3)
{
  c1 += a1 * (v1 * v2);
  c2 += a1 * (v1 * g2 + g1 * v2);
  c3 += a1 * (g1 * g2);
}

/// Sorts each axis's terms finest level of that axis first and counts them, and the slots of the
/// other axes they use, by level.
void OrderTerms(WalkTerms::TermList& list, const std::vector<std::array<int, 3>>& termLevel,
  const std::array<WalkTerms::Arrays, 3>& byAxis)
{
  for (int d = 0; d < 3; ++d)
  {
    std::vector<std::int32_t>& terms = list.Terms[d];
    std::stable_sort(terms.begin(), terms.end(),
      [&](std::int32_t a, std::int32_t b) { return termLevel[a][d] > termLevel[b][d]; });
    list.Changed[d].fill(0);
    list.Slots[d].fill({ 0, 0 });
    for (std::int32_t t : terms)
    {
      const WalkTerms::Term& term = byAxis[d].Terms[static_cast<std::size_t>(t)];
      for (int L = 0; L <= termLevel[t][d]; ++L)
      {
        ++list.Changed[d][static_cast<std::size_t>(L)];
        std::array<int, 2>& slots = list.Slots[d][static_cast<std::size_t>(L)];
        slots = { std::max(slots[0], term.Slot1 + 1), std::max(slots[1], term.Slot2 + 1) };
      }
    }
  }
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
    const std::array<std::uint32_t, 6> range = HatRange(sub);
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
            a.Terms.push_back(
              { sub.Offset, stride[d], stride[e1], stride[e2], slot[d], slot[e1], slot[e2] });
            a.Hats.push_back(sub.Hats);
            a.Range.push_back({ range[2 * d], range[2 * d + 1], range[2 * e1], range[2 * e1 + 1],
              range[2 * e2], range[2 * e2 + 1] });
          }
          termLevel.push_back(sub.Level);
        }
  }
  const auto& kept = this->Table->GetKept();
  for (const auto& range : this->Table->GetKeptSets())
  {
    Set set;
    set.Finest = { 0, 0, 0 };
    for (std::int64_t k = range.first; k < range.second; ++k)
    {
      const int s = kept[static_cast<std::size_t>(k)];
      const Subspace& sub = subspaces[static_cast<std::size_t>(s)];
      TermList& list = sub.IsComplete() ? set.Complete : set.Incomplete;
      const auto [first, count] = termsOf[static_cast<std::size_t>(s)];
      for (int d = 0; d < 3; ++d)
      {
        set.Finest[d] = std::max(set.Finest[d], sub.Level[d]);
        for (std::int32_t t = first; t < first + count; ++t)
          list.Terms[d].push_back(t);
      }
    }
    OrderTerms(set.Complete, termLevel, this->ByAxis);
    OrderTerms(set.Incomplete, termLevel, this->ByAxis);
    this->Sets.push_back(std::move(set));
  }
  this->FindKinks(grid);
}

//------------------------------------------------------------------------------
void WalkTerms::FindKinks(const SparseGrid& grid)
{
  const Layout& layout = grid.GetLayout();
  for (int d = 0; d < 3; ++d)
  {
    // The 1D hats of each level that some subspace holds along axis d.
    std::array<bool, MaxLevel + 1> complete{};
    std::array<std::vector<std::int64_t>, MaxLevel + 1> held;
    for (const Subspace& sub : layout.GetSubspaces())
    {
      const int l = sub.Level[d];
      if (sub.IsComplete())
        complete[l] = true;
      else
        for (const HatNumbers& j : sub.Hats->GetHats())
          held[l].push_back(j[d]);
    }
    for (int l = 0; l <= MaxLevel; ++l)
    {
      std::sort(held[l].begin(), held[l].end());
      held[l].erase(std::unique(held[l].begin(), held[l].end()), held[l].end());
    }
    for (int L = 1; L <= layout.GetMaxLevels()[d]; ++L)
    {
      if (complete[L])
        continue; // every plane of level L is a kink of a level-L hat
      std::vector<std::int64_t>& kinks = this->Kinks[d][L];
      kinks = { 0, std::int64_t(1) << L };
      for (int l = 1; l <= L; ++l)
      {
        const int shift = L - l;
        if (complete[l])
          for (std::int64_t m = 0; m <= (std::int64_t(1) << l); ++m)
            kinks.push_back(m << shift);
        else
          for (std::int64_t j : held[l])
            for (std::int64_t m = 2 * j; m <= 2 * j + 2; ++m)
              kinks.push_back(m << shift);
      }
      std::sort(kinks.begin(), kinks.end());
      kinks.erase(std::unique(kinks.begin(), kinks.end()), kinks.end());
      if (kinks.size() == (std::size_t(1) << L) + 1)
        kinks.clear();
    }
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
void RayWalker::SetCell(int d, std::int64_t cell)
{
  const int L = this->Finest[d];
  for (int l = 1; l <= L; ++l)
    PieceOfCell(l, cell >> (L - l), this->K0[d][l + 1], this->K1[d][l + 1], this->J[d][l + 1]);
  this->Cell[d] = cell;
}

//------------------------------------------------------------------------------
void RayWalker::SetCells(const std::array<std::int64_t, 3>& cells)
{
  for (int d = 0; d < 3; ++d)
  {
    this->K0[d][0] = 1.0;
    this->K1[d][0] = -1.0;
    this->J[d][0] = 0;
    this->K0[d][1] = 0.0;
    this->K1[d][1] = 1.0;
    this->J[d][1] = 1;
    this->SetCell(d, cells[d]);
    // Levels of the set finer than the block's: no hat of theirs meets the block.
    for (int l = this->Finest[d] + 1; l <= this->Current->Finest[d]; ++l)
    {
      this->K0[d][l + 1] = 0.0;
      this->K1[d][l + 1] = 0.0;
      this->J[d][l + 1] = 0;
    }
  }
}

//------------------------------------------------------------------------------
void RayWalker::SlotValues(int d, int count, double u, double* v, double* g) const
{
  for (int k = 0; k < count; ++k)
  {
    v[k] = this->K0[d][k] + this->K1[d][k] * u;
    g[k] = this->K1[d][k] * this->B[d];
  }
}

//------------------------------------------------------------------------------
Cubic RayWalker::Seed(const double u[3]) const
{
  // Value at u and slope of every slot of every axis.
  double v[3][MaxSlots], g[3][MaxSlots];
  for (int d = 0; d < 3; ++d)
    this->SlotValues(d, this->Current->Finest[d] + 2, u[d], v[d], g[d]);
  const WalkTerms::Arrays& a = this->Terms.GetArrays(0);
  const WalkTerms::Term* term = a.Terms.data();
  const std::int64_t *jx = this->J[0].data(), *jy = this->J[1].data(), *jz = this->J[2].data();
  const double* alpha = this->Alpha;
  // Terms of x level above the block's are 0 here (they come first).
  const std::size_t above = static_cast<std::size_t>(this->Finest[0]) + 1;
  const WalkTerms::TermList& complete = this->Current->Complete;
  const int n = static_cast<int>(complete.Terms[0].size());
  const std::int32_t* index = complete.Terms[0].data();
  double c0 = 0.0, c1 = 0.0, c2 = 0.0, c3 = 0.0;
#pragma omp simd reduction(+ : c0, c1, c2, c3)
  for (int k = complete.Changed[0][above]; k < n; ++k)
  {
    const WalkTerms::Term& r = term[index[k]];
    const int x = r.SlotD, y = r.Slot1, z = r.Slot2;
    const double c = alpha[r.Offset + r.StrideD * jx[x] + r.Stride1 * jy[y] + r.Stride2 * jz[z]];
    AddProduct(c, v[0][x], g[0][x], v[1][y], g[1][y], v[2][z], g[2][z], c0, c1, c2, c3);
  }
  const WalkTerms::TermList& incomplete = this->Current->Incomplete;
  const std::size_t held = incomplete.Terms[0].size();
  for (std::size_t k = static_cast<std::size_t>(incomplete.Changed[0][above]); k < held; ++k)
  {
    const std::int32_t t = incomplete.Terms[0][k];
    const WalkTerms::Term& r = term[t];
    const int x = r.SlotD, y = r.Slot1, z = r.Slot2;
    const std::int64_t j[3] = { jx[x], jy[y], jz[z] };
    const auto& range = a.Range[t];
    if (!InRange(range, 0, j[0]) || !InRange(range, 2, j[1]) || !InRange(range, 4, j[2]))
      continue;
    const double c = HeldCoefficient(alpha, r.Offset, *a.Hats[t], j);
    AddProduct(c, v[0][x], g[0][x], v[1][y], g[1][y], v[2][z], g[2][z], c0, c1, c2, c3);
  }
  return { c0, c1, c2, c3 };
}

//------------------------------------------------------------------------------
double RayWalker::NextCrossing(int d)
{
  const int L = this->Finest[d];
  const double none = std::numeric_limits<double>::infinity();
  std::int64_t plane;
  if (this->Terms.EveryPlaneKinks(d, L))
  {
    if (this->B[d] > 0.0 && this->Cell[d] < this->CellMax[d])
      plane = this->Cell[d] + 1;
    else if (this->B[d] < 0.0 && this->Cell[d] > this->CellMin[d])
      plane = this->Cell[d];
    else
      return none;
  }
  else
  {
    // Plane m lies between cells m - 1 and m.
    const std::vector<std::int64_t>& kinks = this->Terms.GetKinks(d, L);
    auto after = std::upper_bound(kinks.begin(), kinks.end(), this->Cell[d]);
    if (this->B[d] > 0.0 && after != kinks.end() && *after <= this->CellMax[d])
      plane = *after;
    else if (this->B[d] < 0.0 && after != kinks.begin() && *(after - 1) > this->CellMin[d])
      plane = *(after - 1);
    else
      return none;
  }
  this->NextPlane[d] = plane;
  return (static_cast<double>(plane) / Powers.Value[L] - this->A[d]) / this->B[d];
}

//------------------------------------------------------------------------------
void RayWalker::Cross(int d, std::int64_t plane, double s, Cubic& c)
{
  const int L = this->Finest[d];
  const bool forward = this->B[d] > 0.0;
  const std::int64_t from = forward ? plane - 1 : plane;
  const std::int64_t to = forward ? plane : plane - 1;
  // Planes skipped since the last crossing changed only absent hats: catch them up.
  if (this->Cell[d] != from)
    this->SetCell(d, from);
  const int planeLevel = L - TrailingZeros(plane);

  // The pieces after the crossing, for the levels that change.
  double afterK0[MaxSlots], afterK1[MaxSlots];
  std::int64_t afterJ[MaxSlots];
  for (int l = planeLevel; l <= L; ++l)
    PieceOfCell(l, to >> (L - l), afterK0[l + 1], afterK1[l + 1], afterJ[l + 1]);
  const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
  // The changed terms: axis level >= the plane's, but not above the block's (0 here).
  const std::size_t above = static_cast<std::size_t>(L) + 1;
  const std::size_t changedLevel = static_cast<std::size_t>(planeLevel);
  const WalkTerms::TermList& complete = this->Current->Complete;
  const WalkTerms::TermList& incomplete = this->Current->Incomplete;
  // Value at s and slope of the slots of the two other axes that the changed terms use.
  const std::array<int, 2>& used = complete.Slots[d][changedLevel];
  const std::array<int, 2>& usedHeld = incomplete.Slots[d][changedLevel];
  double v1[MaxSlots], g1[MaxSlots], v2[MaxSlots], g2[MaxSlots];
  this->SlotValues(e1, std::max(used[0], usedHeld[0]), this->A[e1] + s * this->B[e1], v1, g1);
  this->SlotValues(e2, std::max(used[1], usedHeld[1]), this->A[e2] + s * this->B[e2], v2, g2);
  const double b = this->B[d];
  const WalkTerms::Arrays& terms = this->Terms.GetArrays(d);
  const WalkTerms::Term* term = terms.Terms.data();
  const std::int64_t *jBefore = this->J[d].data(), *j1 = this->J[e1].data(),
                     *j2 = this->J[e2].data();
  const double* kBefore = this->K1[d].data();
  const double* alpha = this->Alpha;
  const std::int32_t* index = complete.Terms[d].data();
  const int changed = complete.Changed[d][changedLevel];
  double c1 = 0.0, c2 = 0.0, c3 = 0.0;
  // On the plane the old and new pieces agree (both 1 at the level-L peak, same hat; both 0 at
  // support edges): only the slope changes, so the difference is a1 t times the other axes.
#pragma omp simd reduction(+ : c1, c2, c3)
  for (int k = complete.Changed[d][above]; k < changed; ++k)
  {
    const WalkTerms::Term& r = term[index[k]];
    const int sd = r.SlotD, s1 = r.Slot1, s2 = r.Slot2;
    const std::int64_t base = r.Offset + r.Stride1 * j1[s1] + r.Stride2 * j2[s2];
    const double alphaBefore = alpha[base + r.StrideD * jBefore[sd]];
    const double alphaNow = alpha[base + r.StrideD * afterJ[sd]];
    const double a1 = (alphaNow * afterK1[sd] - alphaBefore * kBefore[sd]) * b;
    AddSlopeChange(a1, v1[s1], g1[s1], v2[s2], g2[s2], c1, c2, c3);
  }
  const std::size_t last = static_cast<std::size_t>(incomplete.Changed[d][changedLevel]);
  for (std::size_t k = static_cast<std::size_t>(incomplete.Changed[d][above]); k < last; ++k)
  {
    const std::int32_t t = incomplete.Terms[d][k];
    const WalkTerms::Term& r = term[t];
    const int sd = r.SlotD, s1 = r.Slot1, s2 = r.Slot2;
    const auto& range = terms.Range[t];
    if (!InRange(range, 2, j1[s1]) || !InRange(range, 4, j2[s2]) ||
      (!InRange(range, 0, jBefore[sd]) && !InRange(range, 0, afterJ[sd])))
      continue;
    std::int64_t before[3], now[3];
    before[e1] = now[e1] = j1[s1];
    before[e2] = now[e2] = j2[s2];
    before[d] = jBefore[sd];
    now[d] = afterJ[sd];
    const HatSet& hats = *terms.Hats[t];
    const double a1 = (HeldCoefficient(alpha, r.Offset, hats, now) * afterK1[sd] -
                        HeldCoefficient(alpha, r.Offset, hats, before) * kBefore[sd]) *
      b;
    AddSlopeChange(a1, v1[s1], g1[s1], v2[s2], g2[s2], c1, c2, c3);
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
