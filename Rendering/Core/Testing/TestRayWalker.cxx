// The incremental walker against direct evaluation on hard rays, and the per-block level of
// detail and value bounds against brute force.
#include "sgBlockTable.h"
#include "sgCubic.h"
#include "sgEvaluator.h"
#include "sgRayWalker.h"
#include "sgScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

using namespace sparsegrid;

namespace
{
struct RayCheck
{
  double MaxError = 0.0; ///< largest |cubic - direct| over the checked points
  std::int64_t Pieces = 0;
  double Covered = 0.0; ///< total length of the pieces
};

/// Walks the ray and compares each piece with direct evaluation at its ends and 3 inner points.
RayCheck CheckRay(const SparseGrid& grid, const WalkTerms& terms, const Evaluator& direct,
  const double o[3], const double d[3], double s0, double s1)
{
  RayWalker walker(grid, terms);
  RayCheck check;
  double expected = s0;
  auto never = [](const BlockTable::Block&) { return false; };
  check.Pieces = walker.Walk(o, d, s0, s1, never,
    [&](double s, double h, const Cubic& c)
    {
      EXPECT_NEAR(s, expected, 1e-12 * (1.0 + std::abs(s1))) << "pieces must be contiguous";
      expected = s + h;
      check.Covered += h;
      for (double f : { 0.0, 0.2, 0.5, 0.8, 1.0 })
      {
        const double t = s + f * h;
        const double p[3] = { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] };
        check.MaxError = std::max(
          check.MaxError, std::abs(EvaluateCubic(c, f * h) - direct.Evaluate(p[0], p[1], p[2])));
      }
      return true;
    });
  return check;
}

/// A grid with random surpluses on [-1, 1]^3 (every subspace matters; values of order 1).
SparseGrid RandomGrid(int level, bool boundary, unsigned seed)
{
  SparseGrid grid(level, { -1, 1, -1, 1, -1, 1 }, boundary);
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const auto& subspaces = grid.GetLayout().GetSubspaces();
  for (const Subspace& sub : subspaces)
  {
    const double scale = std::ldexp(1.0, -(sub.Level[0] + sub.Level[1] + sub.Level[2]) / 2);
    for (std::int64_t k = 0; k < sub.Size; ++k)
      grid.GetCoefficients()[sub.Offset + k] = scale * uniform(random);
  }
  return grid;
}

void Normalize(double d[3])
{
  const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int k = 0; k < 3; ++k)
    d[k] /= n;
}

/// Clips o + s d to [-1, 1]^3; false when it misses.
bool Clip(const double o[3], const double d[3], double& s0, double& s1)
{
  s0 = -1e300;
  s1 = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0.0)
    {
      if (o[a] < -1 || o[a] > 1)
        return false;
      continue;
    }
    double ta = (-1 - o[a]) / d[a], tb = (1 - o[a]) / d[a];
    if (ta > tb)
      std::swap(ta, tb);
    s0 = std::max(s0, ta);
    s1 = std::min(s1, tb);
  }
  return s1 > s0;
}
} // namespace

class WalkerRays : public ::testing::TestWithParam<std::tuple<int, bool>>
{
};

TEST_P(WalkerRays, HardRaysEqualDirectEvaluation)
{
  const auto [level, boundary] = GetParam();
  const SparseGrid grid = RandomGrid(level, boundary, 7 + level);
  const Evaluator direct(grid);
  const WalkTerms terms(grid,
    std::make_shared<const BlockTable>(
      grid, 0.0, Truncation::Global, BlockTable::DefaultBlockLevel(level)));
  const double h = std::ldexp(2.0, -level); // finest mesh width in world units
  struct Case
  {
    const char* Name;
    double O[3], D[3];
  };
  std::vector<Case> cases = {
    { "axis on dyadic planes", { -1.0, 0.5, -0.25 }, { 1, 0, 0 } },
    { "axis on a finest plane", { 3 * h - 1, -1.0, 5 * h - 1 }, { 0, 1, 0 } },
    { "through grid corners", { -1, -1, -1 }, { 1, 1, 1 } },
    { "through edges", { -1, 0.0, -1 }, { 1, 0, 1 } },
    { "backwards diagonal", { 1, 1, -1 }, { -1, -1, 1 } },
    { "grazing a face", { -1, 1.0, 0.1 }, { 1, 0, 0.3 } },
    { "nearly parallel to a plane", { -1, 0.25, 0.0 }, { 1, 1e-9, 0.7 } },
    { "starting inside", { 0.1, 0.2, 0.3 }, { -0.3, 0.8, 0.5 } },
  };
  std::mt19937_64 random(level);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 20; ++k)
  {
    Case c{ "random", { 2 * uniform(random), 2 * uniform(random), 2 * uniform(random) },
      { uniform(random), uniform(random), uniform(random) } };
    cases.push_back(c);
  }
  for (Case& c : cases)
  {
    Normalize(c.D);
    double s0, s1;
    if (!Clip(c.O, c.D, s0, s1))
      continue;
    if (std::string(c.Name) == "starting inside")
      s0 = 0.0;
    const RayCheck check = CheckRay(grid, terms, direct, c.O, c.D, s0, s1);
    EXPECT_LE(check.MaxError, 1e-12) << c.Name;
    EXPECT_NEAR(check.Covered, s1 - s0, 1e-12) << c.Name;
    EXPECT_GT(check.Pieces, 0) << c.Name;
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, WalkerRays,
  ::testing::Values(std::make_tuple(1, false), std::make_tuple(3, true), std::make_tuple(6, false),
    std::make_tuple(8, true), std::make_tuple(10, false)));

TEST(RayWalker, ZeroLengthAndVeryLongRays)
{
  const SparseGrid grid = RandomGrid(7, false, 3);
  const Evaluator direct(grid);
  const WalkTerms terms(grid, std::make_shared<const BlockTable>(grid, 0.0, Truncation::Global, 4));
  RayWalker walker(grid, terms);
  double o[3] = { 0.1, 0.2, 0.3 }, d[3] = { 1, 2, 3 };
  Normalize(d);
  int calls = 0;
  auto never = [](const BlockTable::Block&) { return false; };
  walker.Walk(o, d, 0.5, 0.5, never, [&](double, double, const Cubic&) { return ++calls, true; });
  EXPECT_EQ(calls, 0);
  // A ray from far away: the walk starts at the box, many units along.
  double far[3] = { -1e6, 0.3, 0.2 };
  double along[3] = { 1, 1e-7, -2e-7 };
  Normalize(along);
  double s0, s1;
  ASSERT_TRUE(Clip(far, along, s0, s1));
  const RayCheck check = CheckRay(grid, terms, direct, far, along, s0, s1);
  // Positions far along the ray carry its absolute rounding: 1e6 * 1e-16 world units.
  EXPECT_LE(check.MaxError, 1e-8);
  EXPECT_GT(check.Pieces, 100);
}

TEST(BlockTable, BoundsHoldAndTruncationKeepsTheErrorBound)
{
  const SparseGrid grid = MakeScene(Scene::Galaxy, 8);
  for (Truncation mode : { Truncation::Global, Truncation::Blockwise })
  {
    const double eps = std::getenv("EPS") ? std::atof(std::getenv("EPS")) : 1e-3;
    const auto shared = std::make_shared<const BlockTable>(grid, eps, mode, 3);
    const BlockTable& table = *shared;
    const WalkTerms terms(grid, shared);
    EXPECT_LE(table.GetDroppedBound(), eps);
    const Evaluator full(grid);
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const Bounds& b = grid.GetBounds();
    // Random points in random blocks: the block's f_eps (walked) stays within eps of f and inside
    // the block's bounds.
    for (int k = 0; k < 200; ++k)
    {
      double o[3], dir[3] = { uniform(random) - 0.5, uniform(random) - 0.5, uniform(random) - 0.5 };
      for (int a = 0; a < 3; ++a)
        o[a] = b[2 * a] + (b[2 * a + 1] - b[2 * a]) * uniform(random);
      Normalize(dir);
      RayWalker walker(grid, terms);
      auto never = [](const BlockTable::Block&) { return false; };
      walker.Walk(o, dir, 0.0, 1e-3, never,
        [&](double s, double h, const Cubic& c)
        {
          const double v = EvaluateCubic(c, 0.5 * h);
          const double t = s + 0.5 * h;
          const double p[3] = { o[0] + t * dir[0], o[1] + t * dir[1], o[2] + t * dir[2] };
          EXPECT_LE(std::abs(v - full.Evaluate(p[0], p[1], p[2])), eps * (1 + 1e-12));
          const std::int64_t n = table.GetBlocksPerAxis();
          std::int64_t cell[3];
          for (int a = 0; a < 3; ++a)
            cell[a] = std::min<std::int64_t>(n - 1,
              static_cast<std::int64_t>(
                (p[a] - b[2 * a]) / (b[2 * a + 1] - b[2 * a]) * static_cast<double>(n)));
          const auto& block = table.GetBlock(cell[0], cell[1], cell[2]);
          EXPECT_GE(v, block.Min);
          EXPECT_LE(v, block.Max);
          return true;
        });
    }
  }
  const BlockTable global(grid, 1e-3, Truncation::Global, 3);
  const BlockTable blockwise(grid, 1e-3, Truncation::Blockwise, 3);
  EXPECT_LT(blockwise.GetMeanKeptSubspaces(), global.GetMeanKeptSubspaces());
}

TEST(Cubic, RootsIntegralAndMaximum)
{
  // (t - 0.2)(t - 0.5)(t - 0.9) = t^3 - 1.6 t^2 + 0.73 t - 0.09
  const Cubic c = { -0.09, 0.73, -1.6, 1.0 };
  double roots[4];
  ASSERT_EQ(CubicRoots(c, 0.0, 1.0, c[0], roots), 3);
  EXPECT_NEAR(roots[0], 0.2, 1e-15);
  EXPECT_NEAR(roots[1], 0.5, 1e-15);
  EXPECT_NEAR(roots[2], 0.9, 1e-15);
  // A double root (tangential hit): (t - 0.5)^2 = t^2 - t + 0.25.
  const Cubic touch = { 0.25, -1.0, 1.0, 0.0 };
  ASSERT_EQ(CubicRoots(touch, 0.0, 1.0, 0.25, roots), 1);
  EXPECT_NEAR(roots[0], 0.5, 1e-12);
  // A crossing exactly at a piece boundary is found once: at the end of one piece, not again.
  const Cubic rising = { -0.5, 1.0, 0.0, 0.0 };
  ASSERT_EQ(CubicRoots(rising, 0.0, 0.5, -0.5, roots), 1);
  EXPECT_DOUBLE_EQ(roots[0], 0.5);
  const Cubic after = { 0.0, 1.0, 0.0, 0.0 };
  EXPECT_EQ(CubicRoots(after, 0.0, 0.5, 0.0, roots), 0);
  EXPECT_NEAR(IntegrateCubic(c, 1.0), 0.25 - 1.6 / 3 + 0.365 - 0.09, 1e-15);
  double where;
  EXPECT_NEAR(CubicMaximum(touch, 1.0, where), 0.25, 1e-15);
  const Cubic hump = { 0.0, 1.0, -1.0, 0.0 }; // t - t^2, max 1/4 at 1/2
  EXPECT_NEAR(CubicMaximum(hump, 1.0, where), 0.25, 1e-15);
  EXPECT_NEAR(where, 0.5, 1e-12);
}
