#include "sgSparseGrid.h"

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
  std::int64_t rest = begin - subspaces[s].Offset;
  for (int d = 0; d < 3; ++d)
  {
    j[d] = rest % subspaces[s].Extent[d];
    rest /= subspaces[s].Extent[d];
  }
  for (std::int64_t k = begin; k < end; ++k)
  {
    const Subspace& sub = subspaces[s];
    for (int d = 0; d < 3; ++d)
    {
      const double unit =
        std::ldexp(static_cast<double>(NodeIndex(sub.Level[d], j[d])), -sub.Level[d]);
      const double lo = this->WorldBounds[2 * d];
      const double hi = this->WorldBounds[2 * d + 1];
      xyz[3 * (k - begin) + d] = unit == 1.0 ? hi : lo + unit * (hi - lo);
    }
    // Advance the x-fastest counter, moving to the next subspace at the end of this one.
    if (++j[0] == sub.Extent[0])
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

} // namespace

//------------------------------------------------------------------------------
void SparseGrid::Hierarchize(int threads)
{
  TransformPoles(*this->GridLayout, this->GetCoefficients(), false, threads);
}

//------------------------------------------------------------------------------
void SparseGrid::Dehierarchize(int threads)
{
  TransformPoles(*this->GridLayout, this->GetCoefficients(), true, threads);
}

//------------------------------------------------------------------------------
SparseGrid SparseGrid::NodalGrid(int threads) const
{
  SparseGrid nodal(this->GetLevel(), this->WorldBounds, this->HasBoundary(), this->ValueName);
  std::copy_n(this->GetCoefficients(), this->GetNumberOfPoints(), nodal.GetCoefficients());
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
