#include "sgProxyGrid.h"

#include "sgMemory.h"
#include "sgParallel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sparsegrid
{

//------------------------------------------------------------------------------
ProxyGrid::ProxyGrid(const SparseGrid& grid, int level, int threads)
  : Level(std::min(level, grid.GetLayout().GetFinestLevel()))
  , Box(grid.GetBounds())
{
  if (level < 1 || level > 10)
    throw std::invalid_argument(
      "the proxy's level must be within 1..10, got " + std::to_string(level));
  this->Nodes = (std::int64_t(1) << this->Level) + 1;
  for (int a = 0; a < 3; ++a)
    this->Scale[a] = std::ldexp(1.0, this->Level) / (this->Box[2 * a + 1] - this->Box[2 * a]);
  const double count = static_cast<double>(this->Nodes) * this->Nodes * this->Nodes;
  RequireMemory(4.0 * count, "the level-" + std::to_string(this->Level) + " preview proxy");
  this->Values.assign(static_cast<std::size_t>(count), 0.0f);
  this->Scatter(grid);
  for (int axis = 0; axis < 3; ++axis)
    this->DehierarchizeAxis(axis, threads);
  this->BoundBricks(threads);
}

//------------------------------------------------------------------------------
void ProxyGrid::BoundBricks(int threads)
{
  const std::int64_t cells = this->Nodes - 1, n = this->Nodes;
  this->BricksPerAxis = std::max<std::int64_t>(1, cells / BrickCells);
  const std::int64_t bricks = this->BricksPerAxis, side = cells / bricks;
  this->Bricks.assign(static_cast<std::size_t>(bricks * bricks * bricks), BlockTable::Block{});
  ParallelFor(bricks * bricks * bricks, threads, 64,
    [&](std::int64_t first, std::int64_t last)
    {
      for (std::int64_t b = first; b < last; ++b)
      {
        const auto [bi, bj, bk] = BlockCoordinates(b, bricks);
        float lo = this->Values[static_cast<std::size_t>(side * (bi + n * (bj + n * bk)))], hi = lo;
        for (std::int64_t k = bk * side; k <= (bk + 1) * side; ++k)
          for (std::int64_t j = bj * side; j <= (bj + 1) * side; ++j)
            for (std::int64_t i = bi * side; i <= (bi + 1) * side; ++i)
            {
              const float v = this->Values[static_cast<std::size_t>(i + n * (j + n * k))];
              lo = std::min(lo, v);
              hi = std::max(hi, v);
            }
        this->Bricks[static_cast<std::size_t>(b)].Min = lo;
        this->Bricks[static_cast<std::size_t>(b)].Max = hi;
      }
    });
}

//------------------------------------------------------------------------------
const BlockTable::Block& ProxyGrid::BrickAt(const double xyz[3]) const
{
  const std::array<std::int64_t, 3> c = BlockOfPoint(this->Box, this->BricksPerAxis, xyz);
  return this->Bricks[static_cast<std::size_t>(
    c[0] + this->BricksPerAxis * (c[1] + this->BricksPerAxis * c[2]))];
}

//------------------------------------------------------------------------------
Bounds ProxyGrid::BrickBox(const double xyz[3]) const
{
  const std::array<std::int64_t, 3> c = BlockOfPoint(this->Box, this->BricksPerAxis, xyz);
  const double bricks = static_cast<double>(this->BricksPerAxis);
  Bounds box;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = this->Box[2 * a], extent = this->Box[2 * a + 1] - lo;
    box[2 * a] = lo + extent * static_cast<double>(c[a]) / bricks;
    box[2 * a + 1] = lo + extent * static_cast<double>(c[a] + 1) / bricks;
  }
  return box;
}

//------------------------------------------------------------------------------
void ProxyGrid::Scatter(const SparseGrid& grid)
{
  // Each node is the node of exactly one hat of each subspace's level combination, so every
  // surplus lands on its own node.
  const Layout& layout = grid.GetLayout();
  const double* coefficients = grid.GetCoefficients();
  const auto& subspaces = layout.GetSubspaces();
  for (int s = 0; s < static_cast<int>(subspaces.size()); ++s)
  {
    const Subspace& sub = subspaces[static_cast<std::size_t>(s)];
    if (std::max({ sub.Level[0], sub.Level[1], sub.Level[2] }) > this->Level)
      continue;
    std::int64_t spacing[3];
    for (int a = 0; a < 3; ++a) // level 0's nodes 0 and 1 are 2^Level cells apart
      spacing[a] = std::int64_t(1) << (this->Level - sub.Level[a]);
    for (std::int64_t local = 0; local < sub.Size; ++local)
    {
      const HatNumbers j = layout.NumbersOf(s, local);
      std::int64_t node[3];
      for (int a = 0; a < 3; ++a)
        node[a] = NodeIndex(sub.Level[a], j[a]) * spacing[a];
      this->Values[static_cast<std::size_t>(
        node[0] + this->Nodes * (node[1] + this->Nodes * node[2]))] =
        static_cast<float>(coefficients[sub.Offset + local]);
    }
  }
}

//------------------------------------------------------------------------------
void ProxyGrid::DehierarchizeAxis(int axis, int threads)
{
  const std::int64_t n = this->Nodes;
  const std::int64_t stride = axis == 0 ? 1 : axis == 1 ? n : n * n;
  const std::int64_t cells = n - 1;
  ParallelFor(n * n, threads, 64,
    [&](std::int64_t first, std::int64_t last)
    {
      std::vector<double> line(static_cast<std::size_t>(n));
      for (std::int64_t l = first; l < last; ++l)
      {
        // Line l runs along `axis` through the other two axes' nodes (l % n, l / n).
        const std::int64_t a = l % n, b = l / n;
        const std::int64_t start = axis == 0 ? n * (a + n * b)
          : axis == 1                        ? a + n * n * b
                                             : a + n * b;
        float* values = this->Values.data() + start;
        for (std::int64_t i = 0; i < n; ++i)
          line[static_cast<std::size_t>(i)] = values[i * stride];
        // Coarse to fine: a node's two parents are nodal already when it is reached.
        for (std::int64_t h = cells / 2; h >= 1; h /= 2)
          for (std::int64_t i = h; i < cells; i += 2 * h)
            line[static_cast<std::size_t>(i)] +=
              0.5 * (line[static_cast<std::size_t>(i - h)] + line[static_cast<std::size_t>(i + h)]);
        for (std::int64_t i = 0; i < n; ++i)
          values[i * stride] = static_cast<float>(line[static_cast<std::size_t>(i)]);
      }
    });
}

//------------------------------------------------------------------------------
double ProxyGrid::At(double x, double y, double z) const
{
  const double cells = static_cast<double>(this->Nodes - 1);
  const double p[3] = { x, y, z };
  std::int64_t cell[3];
  double f[3];
  for (int a = 0; a < 3; ++a)
  {
    const double u = std::min(cells, std::max(0.0, (p[a] - this->Box[2 * a]) * this->Scale[a]));
    cell[a] = std::min(static_cast<std::int64_t>(u), this->Nodes - 2);
    f[a] = u - static_cast<double>(cell[a]);
  }
  const std::int64_t n = this->Nodes;
  const float* c = this->Values.data() + cell[0] + n * (cell[1] + n * cell[2]);
  auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
  const double c00 = lerp(c[0], c[1], f[0]), c10 = lerp(c[n], c[n + 1], f[0]);
  const double c01 = lerp(c[n * n], c[n * n + 1], f[0]);
  const double c11 = lerp(c[n * n + n], c[n * n + n + 1], f[0]);
  return lerp(lerp(c00, c10, f[1]), lerp(c01, c11, f[1]), f[2]);
}

//------------------------------------------------------------------------------
void ProxyGrid::Evaluate(const double* xyz, std::int64_t count, double* values) const
{
  for (std::int64_t k = 0; k < count; ++k)
    values[k] = this->At(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
}

//------------------------------------------------------------------------------
void ProxyGrid::Gradient(const double* xyz, std::int64_t count, double* gradients) const
{
  for (std::int64_t k = 0; k < count; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      double lo[3] = { xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2] };
      double hi[3] = { lo[0], lo[1], lo[2] };
      const double h = 1.0 / this->Scale[a];
      lo[a] = std::max(this->Box[2 * a], lo[a] - h);
      hi[a] = std::min(this->Box[2 * a + 1], hi[a] + h);
      gradients[3 * k + a] = hi[a] > lo[a]
        ? (this->At(hi[0], hi[1], hi[2]) - this->At(lo[0], lo[1], lo[2])) / (hi[a] - lo[a])
        : 0.0;
    }
  }
}

} // namespace sparsegrid
