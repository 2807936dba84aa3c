#include "sgLayout.h"
#include "sgMemory.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <set>
#include <tuple>

using namespace sparsegrid;

namespace
{
/// Level of the coordinate p / 2^n on the full grid: 0 on the boundary, n - (trailing zeros)
/// inside.
int CoordinateLevel(std::int64_t p, int n)
{
  if (p == 0 || p == (std::int64_t(1) << n))
  {
    return 0;
  }
  int level = n;
  while (p % 2 == 0)
  {
    p /= 2;
    --level;
  }
  return level;
}

/// Nodes of the sparse grid found by scanning the full grid (2^n + 1)^3 and keeping every node
/// whose levels satisfy the selection rule: independent of Layout's enumeration.
std::set<std::tuple<std::int64_t, std::int64_t, std::int64_t>> NodesByScan(int n, bool boundary)
{
  std::set<std::tuple<std::int64_t, std::int64_t, std::int64_t>> nodes;
  const std::int64_t side = std::int64_t(1) << n;
  for (std::int64_t a = 0; a <= side; ++a)
    for (std::int64_t b = 0; b <= side; ++b)
      for (std::int64_t c = 0; c <= side; ++c)
      {
        const int la = CoordinateLevel(a, n), lb = CoordinateLevel(b, n),
                  lc = CoordinateLevel(c, n);
        if (!boundary && (la == 0 || lb == 0 || lc == 0))
          continue;
        if (std::max(la, 1) + std::max(lb, 1) + std::max(lc, 1) <= n + 2)
          nodes.insert({ a, b, c });
      }
  return nodes;
}
} // namespace

TEST(Layout, PointCountsMatchClosedForm)
{
  for (int n = 1; n <= 14; ++n)
  {
    const std::int64_t closed = (std::int64_t(1) << (n - 1)) * (n * n - n + 2) - 1;
    EXPECT_EQ(Layout::CountPoints(n, false), closed) << "level " << n;
    EXPECT_EQ(Layout(n, false).GetNumberOfPoints(), closed) << "level " << n;
  }
  EXPECT_EQ(Layout::CountPoints(16, false), 7929855);
}

TEST(Layout, SubspaceCountsAreBinomial)
{
  for (int n = 1; n <= 16; ++n)
  {
    const std::size_t binomial = static_cast<std::size_t>((n + 2) * (n + 1) * n / 6);
    EXPECT_EQ(Layout(n, false).GetSubspaces().size(), binomial) << "level " << n;
  }
}

TEST(Layout, NodesEqualFullGridScan)
{
  for (bool boundary : { false, true })
  {
    for (int n = 1; n <= 5; ++n)
    {
      const Layout layout(n, boundary);
      std::set<std::tuple<std::int64_t, std::int64_t, std::int64_t>> nodes;
      for (std::int64_t k = 0; k < layout.GetNumberOfPoints(); ++k)
      {
        double xyz[3];
        layout.UnitPoint(k, xyz);
        std::int64_t p[3];
        for (int d = 0; d < 3; ++d)
        {
          p[d] = static_cast<std::int64_t>(std::ldexp(xyz[d], n));
          ASSERT_EQ(std::ldexp(static_cast<double>(p[d]), -n), xyz[d]) << "node is not dyadic";
        }
        nodes.insert({ p[0], p[1], p[2] });
      }
      EXPECT_EQ(static_cast<std::int64_t>(nodes.size()), layout.GetNumberOfPoints())
        << "duplicate nodes at level " << n;
      EXPECT_EQ(nodes, NodesByScan(n, boundary)) << "level " << n << " boundary " << boundary;
    }
  }
}

TEST(Layout, SubspacesAreContiguousAndFindable)
{
  const Layout layout(9, true);
  std::int64_t next = 0;
  for (std::size_t s = 0; s < layout.GetSubspaces().size(); ++s)
  {
    const Subspace& sub = layout.GetSubspaces()[s];
    EXPECT_EQ(sub.Offset, next);
    next += sub.Size;
    EXPECT_EQ(layout.Find(sub.Level[0], sub.Level[1], sub.Level[2]), static_cast<int>(s));
    EXPECT_EQ(layout.SubspaceOf(sub.Offset), static_cast<int>(s));
    EXPECT_EQ(layout.SubspaceOf(sub.Offset + sub.Size - 1), static_cast<int>(s));
  }
  EXPECT_EQ(next, layout.GetNumberOfPoints());
  EXPECT_EQ(layout.Find(9, 9, 9), -1);
  EXPECT_EQ(layout.Find(-1, 1, 1), -1);
  EXPECT_THROW(layout.SubspaceOf(-1), std::out_of_range);
  EXPECT_THROW(layout.SubspaceOf(layout.GetNumberOfPoints()), std::out_of_range);
}

TEST(Layout, LevelsOutsideRangeAreRejected)
{
  for (int level : { -3, 0, 31, 1000 })
  {
    EXPECT_THROW(Layout::CountPoints(level, false), std::invalid_argument) << level;
    EXPECT_THROW(Layout(level, false), std::invalid_argument) << level;
  }
  // The largest valid level can still be counted: its 64-bit count does not overflow.
  EXPECT_GT(Layout::CountPoints(30, true), Layout::CountPoints(30, false));
  EXPECT_GT(Layout::CountPoints(30, false), std::int64_t(400000000000));
}

TEST(Layout, OversizedGridIsRefusedBeforeAllocating)
{
  try
  {
    SparseGrid grid(26);
    FAIL() << "a level 26 grid cannot fit in this machine's memory";
  }
  catch (const OutOfMemory& error)
  {
    const std::string message = error.what();
    EXPECT_NE(message.find("level 26"), std::string::npos) << message;
    EXPECT_NE(message.find("bytes"), std::string::npos) << message;
    EXPECT_NE(
      message.find(std::to_string(static_cast<long long>(8 * Layout::CountPoints(26, false)))),
      std::string::npos)
      << message;
  }
  setenv("SPARSEGRID_MEMORY_LIMIT", "100000", 1);
  EXPECT_THROW(SparseGrid(10), OutOfMemory);
  EXPECT_NO_THROW(SparseGrid(6));
  unsetenv("SPARSEGRID_MEMORY_LIMIT");
}

TEST(Layout, BadBoundsAreRejected)
{
  const double nan = std::nan("");
  for (Bounds bounds :
    { Bounds{ 0, 0, 0, 1, 0, 1 }, Bounds{ 0, 1, 1, 0, 0, 1 }, Bounds{ 0, 1, 0, 1, nan, 1 },
      Bounds{ 0, INFINITY, 0, 1, 0, 1 }, Bounds{ -1e308, 1e308, 0, 1, 0, 1 } })
  {
    EXPECT_THROW(SparseGrid(3, bounds), std::invalid_argument);
  }
}
