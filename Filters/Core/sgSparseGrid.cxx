#include "sgSparseGrid.h"

#include "sgEvaluator.h"
#include "sgMemory.h"
#include "sgParallel.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace sparsegrid
{

//------------------------------------------------------------------------------
void CheckBounds(const Bounds& bounds)
{
  const char* axes = "xyz";
  for (int d = 0; d < 3; ++d)
  {
    const double lo = bounds[2 * d];
    const double hi = bounds[2 * d + 1];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || !std::isfinite(hi - lo))
    {
      std::ostringstream message;
      message << "bounds along " << axes[d] << " must be finite with max > min, got [" << lo << ", "
              << hi << "]";
      throw std::invalid_argument(message.str());
    }
  }
}

//------------------------------------------------------------------------------
double SparseGrid::CoefficientBytes(int level, bool boundary)
{
  return 8.0 * static_cast<double>(Layout::CountPoints(level, boundary));
}

//------------------------------------------------------------------------------
SparseGrid::SparseGrid(int level, const Bounds& bounds, bool boundary, std::string valueName)
  : WorldBounds(bounds)
  , ValueName(std::move(valueName))
{
  CheckBounds(bounds);
  std::ostringstream what;
  what << "a level " << level << (boundary ? " boundary" : "") << " sparse grid ("
       << Layout::CountPoints(level, boundary) << " coefficients)";
  RequireMemory(CoefficientBytes(level, boundary), what.str());
  this->GridLayout = std::make_shared<const Layout>(level, boundary);
  this->Coefficients = std::shared_ptr<double>(
    new double[this->GridLayout->GetNumberOfPoints()](), std::default_delete<double[]>());
  this->AdviseCoefficientPages();
}

//------------------------------------------------------------------------------
SparseGrid::SparseGrid(int level, const Bounds& bounds, bool boundary, std::string valueName,
  std::shared_ptr<double> coefficients)
  : GridLayout(std::make_shared<const Layout>(level, boundary))
  , WorldBounds(bounds)
  , ValueName(std::move(valueName))
  , Coefficients(std::move(coefficients))
{
  CheckBounds(bounds);
  if (!this->Coefficients)
  {
    throw std::invalid_argument("sparse grid coefficient buffer is null");
  }
  this->AdviseCoefficientPages();
}

//------------------------------------------------------------------------------
SparseGrid::SparseGrid(std::shared_ptr<const Layout> layout, const Bounds& bounds,
  std::string valueName, std::shared_ptr<double> coefficients)
  : GridLayout(std::move(layout))
  , WorldBounds(bounds)
  , ValueName(std::move(valueName))
  , Coefficients(std::move(coefficients))
{
  CheckBounds(bounds);
  if (!this->GridLayout || !this->Coefficients)
  {
    throw std::invalid_argument("sparse grid layout or coefficient buffer is null");
  }
  this->AdviseCoefficientPages();
}

//------------------------------------------------------------------------------
void SparseGrid::AdviseCoefficientPages() const
{
  AdviseHugePages(this->Coefficients.get(),
    static_cast<std::size_t>(this->GridLayout->GetNumberOfPoints()) * sizeof(double));
}

//------------------------------------------------------------------------------
SparseGrid SparseGrid::FromPoints(const std::vector<HierarchicalPoint>& points,
  const std::vector<double>& surpluses, const Bounds& bounds, bool boundary, std::string valueName)
{
  CheckBounds(bounds);
  if (points.size() != surpluses.size())
  {
    throw std::invalid_argument(std::to_string(points.size()) + " points but " +
      std::to_string(surpluses.size()) + " surpluses");
  }
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    if (!std::isfinite(surpluses[k]))
    {
      throw std::invalid_argument("the surplus of point " + std::to_string(k) + ' ' +
        DescribePoint(points[k]) + " is " + (std::isnan(surpluses[k]) ? "NaN" : "infinite"));
    }
  }
  // Sorting keys and positions, hat numbers and table, coefficients: at most 64 bytes a point.
  RequireMemory(64.0 * static_cast<double>(points.size()),
    "a sparse grid of " + std::to_string(points.size()) + " points");
  std::vector<std::int64_t> position;
  auto layout = std::make_shared<const Layout>(Layout::FromPoints(points, boundary, position));
  std::shared_ptr<double> alpha(
    new double[layout->GetNumberOfPoints()], std::default_delete<double[]>());
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    alpha.get()[position[k]] = surpluses[k];
  }
  return SparseGrid(std::move(layout), bounds, std::move(valueName), std::move(alpha));
}

//------------------------------------------------------------------------------
void SparseGrid::WorldPoints(std::int64_t begin, std::int64_t end, double* xyz) const
{
  const Layout& layout = *this->GridLayout;
  if (begin < 0 || end > layout.GetNumberOfPoints() || begin > end)
  {
    throw std::out_of_range("node range is outside the grid");
  }
  if (begin == end)
  {
    return;
  }
  const auto& subspaces = layout.GetSubspaces();
  int s = layout.SubspaceOf(begin);
  std::int64_t j[3];
  const HatNumbers first = layout.NumbersOf(s, begin - subspaces[s].Offset);
  std::copy(first.begin(), first.end(), j);
  for (std::int64_t k = begin; k < end; ++k)
  {
    const Subspace& sub = subspaces[s];
    if (!sub.IsComplete())
    {
      const HatNumbers& hat = sub.Hats->GetHats()[k - sub.Offset];
      std::copy(hat.begin(), hat.end(), j);
    }
    for (int d = 0; d < 3; ++d)
    {
      const double unit =
        std::ldexp(static_cast<double>(NodeIndex(sub.Level[d], j[d])), -sub.Level[d]);
      const double lo = this->WorldBounds[2 * d];
      const double hi = this->WorldBounds[2 * d + 1];
      xyz[3 * (k - begin) + d] = unit == 1.0 ? hi : lo + unit * (hi - lo);
    }
    // Advance the x-fastest counter, moving to the next subspace at the end of this one.
    if (!sub.IsComplete())
    {
      if (k + 1 == sub.Offset + sub.Size)
      {
        j[0] = j[1] = j[2] = 0;
        ++s;
      }
    }
    else if (++j[0] == sub.Extent[0])
    {
      j[0] = 0;
      if (++j[1] == sub.Extent[1])
      {
        j[1] = 0;
        if (++j[2] == sub.Extent[2])
        {
          j[2] = 0;
          ++s;
        }
      }
    }
  }
}

namespace
{

/// Runs the 1D (de)hierarchization along every pole of every dimension, in place.
void TransformPoles(const Layout& layout, double* alpha, bool inverse, int threads)
{
  const int n = layout.GetLevel();
  const int lmin = layout.GetMinLevel();
  for (int d = 0; d < 3; ++d)
  {
    const int a = (d + 1) % 3;
    const int b = (d + 2) % 3;
    for (int la = lmin; la <= n; ++la)
    {
      for (int lb = lmin; lb <= n; ++lb)
      {
        const int m = n + 2 - SelectionLevel(la) - SelectionLevel(lb);
        if (m < 1)
        {
          continue;
        }
        // The subspaces of this pole family, from the coarsest level along d to the finest.
        struct Member
        {
          int Level;
          std::int64_t Extent, Offset, StrideD, StrideA, StrideB;
        };
        std::vector<Member> members;
        for (int ld = lmin; ld <= m; ++ld)
        {
          int l[3];
          l[d] = ld;
          l[a] = la;
          l[b] = lb;
          const Subspace& s = layout.GetSubspaces()[layout.Find(l[0], l[1], l[2])];
          const std::int64_t stride[3] = { 1, s.Extent[0], s.Extent[0] * s.Extent[1] };
          members.push_back({ ld, s.Extent[d], s.Offset, stride[d], stride[a], stride[b] });
        }
        const std::int64_t extentA = FunctionsOfLevel(la);
        const std::int64_t poles = extentA * FunctionsOfLevel(lb);
        const std::int64_t width = std::int64_t(1) << m;
        ParallelFor(poles, threads, std::max<std::int64_t>(1, 8192 / width),
          [&](std::int64_t first, std::int64_t last)
          {
            std::vector<double> u(width + 1, 0.0);
            for (std::int64_t pole = first; pole < last; ++pole)
            {
              const std::int64_t ja = pole % extentA;
              const std::int64_t jb = pole / extentA;
              for (const Member& mem : members)
              {
                const double* src = alpha + mem.Offset + ja * mem.StrideA + jb * mem.StrideB;
                for (std::int64_t j = 0; j < mem.Extent; ++j)
                {
                  u[NodeIndex(mem.Level, j) << (m - mem.Level)] = src[j * mem.StrideD];
                }
              }
              if (inverse)
              {
                for (int l = 1; l <= m; ++l)
                {
                  const std::int64_t h = std::int64_t(1) << (m - l);
                  for (std::int64_t p = h; p < width; p += 2 * h)
                  {
                    u[p] += 0.5 * (u[p - h] + u[p + h]);
                  }
                }
              }
              else
              {
                for (int l = m; l >= 1; --l)
                {
                  const std::int64_t h = std::int64_t(1) << (m - l);
                  for (std::int64_t p = h; p < width; p += 2 * h)
                  {
                    u[p] -= 0.5 * (u[p - h] + u[p + h]);
                  }
                }
              }
              for (const Member& mem : members)
              {
                double* dst = alpha + mem.Offset + ja * mem.StrideA + jb * mem.StrideB;
                for (std::int64_t j = 0; j < mem.Extent; ++j)
                {
                  dst[j * mem.StrideD] = u[NodeIndex(mem.Level, j) << (m - mem.Level)];
                }
              }
            }
          });
      }
    }
  }
}

/// The hat with node m / 2^l along one dimension: its level and hat number. Level -1 for a
/// boundary node of a grid without boundary, where every hat is zero.
std::pair<int, std::uint32_t> HatAtNode(std::int64_t m, int l, bool boundary)
{
  if (m == 0 || m == (std::int64_t(1) << l))
  {
    return { boundary ? 0 : -1, m == 0 ? 0u : 1u };
  }
  while (m % 2 == 0)
  {
    m /= 2;
    --l;
  }
  return { l, static_cast<std::uint32_t>((m - 1) / 2) };
}

/// The unidirectional principle on a hierarchically closed point set: along each dimension, a
/// hat's two neighbour nodes at distance 2^-l are coarser hats of the same pole, all present.
void TransformClosedPoints(const Layout& layout, double* alpha, bool inverse, int threads)
{
  const auto& subspaces = layout.GetSubspaces();
  for (int d = 0; d < 3; ++d)
  {
    const int top = layout.GetMaxLevels()[d];
    for (int step = 0; step < top; ++step)
    {
      // Subspaces of one level along d read only coarser levels along d: one step at a time.
      const int l = inverse ? 1 + step : top - step;
      for (int s = 0; s < static_cast<int>(subspaces.size()); ++s)
      {
        const Subspace& sub = subspaces[s];
        if (sub.Level[d] != l)
        {
          continue;
        }
        ParallelFor(sub.Size, threads, 4096,
          [&](std::int64_t first, std::int64_t last)
          {
            for (std::int64_t local = first; local < last; ++local)
            {
              const HatNumbers j = layout.NumbersOf(s, local);
              const std::int64_t m = NodeIndex(l, j[d]);
              double neighbours = 0.0;
              for (const std::int64_t side : { m - 1, m + 1 })
              {
                const auto hat = HatAtNode(side, l, layout.HasBoundary());
                std::array<int, 3> level = sub.Level;
                HatNumbers at = j;
                level[d] = hat.first;
                at[d] = hat.second;
                const int t = hat.first < 0 ? -1 : layout.Find(level[0], level[1], level[2]);
                const std::int64_t k = t < 0 ? -1 : layout.Coefficient(t, at[0], at[1], at[2]);
                neighbours += k < 0 ? 0.0 : alpha[k];
              }
              alpha[sub.Offset + local] += (inverse ? 0.5 : -0.5) * neighbours;
            }
          });
      }
    }
  }
}

/// Subspace indices grouped by their level sum l1 + l2 + l3, coarsest first. A hat is zero at
/// the node of every other hat of the same or a smaller level sum.
std::vector<std::vector<int>> SubspacesByLevelSum(const Layout& layout)
{
  std::vector<std::vector<int>> groups(3 * MaxLevel + 1);
  const auto& subspaces = layout.GetSubspaces();
  for (int s = 0; s < static_cast<int>(subspaces.size()); ++s)
  {
    const auto& l = subspaces[s].Level;
    groups[l[0] + l[1] + l[2]].push_back(s);
  }
  return groups;
}

/// Values of the unit-bounds grid `unit` at the nodes of subspace s.
std::vector<double> NodeValues(const SparseGrid& unit, const Evaluator& evaluator, int s)
{
  const Subspace& sub = unit.GetLayout().GetSubspaces()[s];
  std::vector<double> xyz(3 * static_cast<std::size_t>(sub.Size));
  std::vector<double> values(static_cast<std::size_t>(sub.Size));
  unit.WorldPoints(sub.Offset, sub.Offset + sub.Size, xyz.data());
  evaluator.Evaluate(xyz.data(), sub.Size, values.data());
  return values;
}

/// Any point set, closed or not: level sum by level sum, a hat's surplus is its nodal value
/// minus the interpolant of the coarser hats at its node (the hat matrix is unit triangular).
void TransformBySums(const SparseGrid& grid, bool inverse, int threads)
{
  const SparseGrid unit(
    grid.GetLayoutPointer(), UnitBounds, grid.GetValueName(), grid.GetCoefficientBuffer());
  double* alpha = unit.GetCoefficientBuffer().get();
  const std::int64_t count = unit.GetNumberOfPoints();
  const auto groups = SubspacesByLevelSum(unit.GetLayout());
  const auto& subspaces = unit.GetLayout().GetSubspaces();
  if (inverse)
  {
    const Evaluator evaluator(unit, 0.0, threads);
    std::vector<double> nodal(static_cast<std::size_t>(count));
    for (int s = 0; s < static_cast<int>(subspaces.size()); ++s)
    {
      const std::vector<double> values = NodeValues(unit, evaluator, s);
      std::copy(values.begin(), values.end(), nodal.begin() + subspaces[s].Offset);
    }
    std::copy(nodal.begin(), nodal.end(), alpha);
    return;
  }
  const std::vector<double> nodal(alpha, alpha + count);
  std::fill_n(alpha, count, 0.0);
  for (const auto& group : groups)
  {
    // A point set's Evaluator reads the coefficients when it is built: the surpluses so far.
    const Evaluator evaluator(unit, 0.0, threads);
    std::vector<std::vector<double>> coarser;
    for (int s : group)
    {
      coarser.push_back(NodeValues(unit, evaluator, s));
    }
    for (std::size_t g = 0; g < group.size(); ++g)
    {
      const Subspace& sub = subspaces[group[g]];
      for (std::int64_t k = 0; k < sub.Size; ++k)
      {
        alpha[sub.Offset + k] = nodal[sub.Offset + k] - coarser[g][k];
      }
    }
  }
}

/// Hierarchization (or its inverse) by the fastest method that is exact for the layout.
void Transform(const SparseGrid& grid, bool inverse, int threads)
{
  const Layout& layout = grid.GetLayout();
  double* alpha = grid.GetCoefficientBuffer().get();
  if (layout.IsRegular())
    TransformPoles(layout, alpha, inverse, threads);
  else if (layout.IsClosed())
    TransformClosedPoints(layout, alpha, inverse, threads);
  else
    TransformBySums(grid, inverse, threads);
}

} // namespace

//------------------------------------------------------------------------------
void SparseGrid::Hierarchize(int threads)
{
  Transform(*this, false, threads);
}

//------------------------------------------------------------------------------
void SparseGrid::Dehierarchize(int threads)
{
  Transform(*this, true, threads);
}

//------------------------------------------------------------------------------
SparseGrid SparseGrid::NodalGrid(int threads) const
{
  const std::int64_t count = this->GetNumberOfPoints();
  RequireMemory(8.0 * static_cast<double>(count), "a copy of the grid's coefficients");
  SparseGrid nodal(this->GridLayout, this->WorldBounds, this->ValueName,
    std::shared_ptr<double>(new double[count], std::default_delete<double[]>()));
  std::copy_n(this->GetCoefficients(), count, nodal.GetCoefficients());
  nodal.Dehierarchize(threads);
  return nodal;
}

//------------------------------------------------------------------------------
std::vector<double> SparseGrid::SubspaceMaxAbs(int threads) const
{
  const auto& subspaces = this->GridLayout->GetSubspaces();
  std::vector<double> result(subspaces.size(), 0.0);
  const double* alpha = this->GetCoefficients();
  ParallelFor(static_cast<std::int64_t>(subspaces.size()), threads, 1,
    [&](std::int64_t first, std::int64_t last)
    {
      for (std::int64_t s = first; s < last; ++s)
      {
        double largest = 0.0;
        const double* block = alpha + subspaces[s].Offset;
        for (std::int64_t k = 0; k < subspaces[s].Size; ++k)
        {
          largest = std::max(largest, std::abs(block[k]));
        }
        result[s] = largest;
      }
    });
  return result;
}

//------------------------------------------------------------------------------
void SparseGrid::Interpolate(const FieldFunction& f, int threads, std::int64_t chunk)
{
  if (chunk < 1)
  {
    throw std::invalid_argument("chunk size must be positive");
  }
  const std::int64_t total = this->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<std::size_t>(std::min(chunk, total)));
  double* values = this->GetCoefficients();
  for (std::int64_t begin = 0; begin < total; begin += chunk)
  {
    const std::int64_t end = std::min(total, begin + chunk);
    this->WorldPoints(begin, end, xyz.data());
    f(xyz.data(), end - begin, values + begin);
    for (std::int64_t k = begin; k < end; ++k)
    {
      if (!std::isfinite(values[k]))
      {
        const double* p = &xyz[3 * (k - begin)];
        std::ostringstream message;
        message << "the function returned " << values[k] << " at node (" << p[0] << ", " << p[1]
                << ", " << p[2] << "); sparse grid values must be finite";
        throw std::invalid_argument(message.str());
      }
    }
  }
  this->Hierarchize(threads);
}

//------------------------------------------------------------------------------
SparseGrid SparseGrid::FromFunction(int level, const FieldFunction& f, const Bounds& bounds,
  bool boundary, std::string valueName, int threads, std::int64_t chunk)
{
  SparseGrid grid(level, bounds, boundary, std::move(valueName));
  grid.Interpolate(f, threads, chunk);
  return grid;
}

//------------------------------------------------------------------------------
SparseGrid SparseGrid::FromNodalValues(int level, const std::vector<double>& values,
  const Bounds& bounds, bool boundary, std::string valueName, int threads)
{
  const std::int64_t expected = Layout::CountPoints(level, boundary);
  if (static_cast<std::int64_t>(values.size()) != expected)
  {
    throw std::invalid_argument("a level " + std::to_string(level) + " grid has " +
      std::to_string(expected) + " nodes but " + std::to_string(values.size()) +
      " nodal values were given");
  }
  return FromFunction(
    level,
    [&values, next = std::int64_t(0)](const double*, std::int64_t count, double* out) mutable
    {
      std::copy(values.begin() + next, values.begin() + next + count, out);
      next += count;
    },
    bounds, boundary, std::move(valueName), threads);
}

} // namespace sparsegrid
