// The incremental walker against direct evaluation on hard rays, and the per-block level of
// detail and value bounds against brute force; on regular grids and on adaptive point sets.
#include "TestGrids.h"
#include "sgBlockTable.h"
#include "sgCubic.h"
#include "sgEvaluator.h"
#include "sgRayWalker.h"
#include "sgScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <string>

using namespace sparsegrid;
using testgrids::AdaptiveGrid;
using testgrids::RandomGrid;

namespace
{
struct RayCheck
{
  /// Largest |cubic - direct| over the checked points, in units of what rounding allows there:
  /// 1e-12 (1 + |f|), plus the steepest |grad f| on the ray times the rounding of positions. The
  /// walker and the direct evaluator round p = o + s d differently, and each crossing's rounded
  /// position shifts the walk by its slope change until the next seed; near deep hats f is steep.
  double MaxError = 0.0;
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
  std::vector<double> xyz, walked, along;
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
        xyz.insert(xyz.end(), { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] });
        walked.push_back(EvaluateCubic(c, f * h));
        along.push_back(t);
      }
      return true;
    });
  const std::int64_t n = static_cast<std::int64_t>(walked.size());
  std::vector<double> values(walked.size()), gradients(xyz.size());
  direct.Evaluate(xyz.data(), n, values.data());
  direct.Gradient(xyz.data(), n, gradients.data());
  double steepest = 0.0;
  for (std::size_t k = 0; k < gradients.size(); k += 3)
    steepest = std::max(
      steepest, std::abs(gradients[k]) + std::abs(gradients[k + 1]) + std::abs(gradients[k + 2]));
  const double reach = std::max({ std::abs(o[0]), std::abs(o[1]), std::abs(o[2]) });
  for (std::size_t k = 0; k < walked.size(); ++k)
  {
    const double allowed = 1e-12 * (1.0 + std::abs(values[k])) +
      16.0 * std::numeric_limits<double>::epsilon() * (reach + std::abs(along[k])) * steepest;
    check.MaxError = std::max(check.MaxError, std::abs(walked[k] - values[k]) / allowed);
  }
  return check;
}

/// The walk of the ray covers [s0, s1] with pieces that equal direct evaluation (see RayCheck).
void ExpectWalkEqualsDirect(const SparseGrid& grid, const WalkTerms& terms, const Evaluator& direct,
  const double o[3], const double d[3], double s0, double s1, const std::string& name)
{
  const RayCheck check = CheckRay(grid, terms, direct, o, d, s0, s1);
  EXPECT_LE(check.MaxError, 1.0) << name;
  EXPECT_NEAR(check.Covered, s1 - s0, 1e-12 + 1e-15 * static_cast<double>(check.Pieces)) << name;
  EXPECT_GT(check.Pieces, 0) << name;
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
    ExpectWalkEqualsDirect(grid, terms, direct, c.O, c.D, s0, s1, c.Name);
  }
}

INSTANTIATE_TEST_SUITE_P(Levels, WalkerRays,
  ::testing::Values(std::make_tuple(1, false), std::make_tuple(3, true), std::make_tuple(6, false),
    std::make_tuple(8, true), std::make_tuple(10, false)));

class AdaptiveWalkerRays : public ::testing::TestWithParam<std::tuple<bool, bool>>
{
};

TEST_P(AdaptiveWalkerRays, HardRaysThroughRefinedRegionsEqualDirectEvaluation)
{
  const auto [boundary, region] = GetParam();
  const double spot[3] = { 0.3141, 0.5926, 0.5358 };
  const SparseGrid grid = AdaptiveGrid(boundary, region, spot, 11);
  ASSERT_FALSE(grid.IsRegular());
  ASSERT_EQ(grid.GetLayout().GetFinestLevel(), 20);
  ASSERT_EQ(grid.GetLayout().IsClosed(), !region);
  const Evaluator direct(grid);
  const WalkTerms terms(grid,
    std::make_shared<const BlockTable>(
      grid, 0.0, Truncation::Global, BlockTable::DefaultBlockLevel(20)));
  // The spot in world units, and the nearest planes of the finest (level-20) mesh.
  double at[3], plane[3];
  for (int a = 0; a < 3; ++a)
  {
    at[a] = 2 * spot[a] - 1;
    plane[a] = 2 * std::ldexp(std::round(std::ldexp(spot[a], 20)), -20) - 1;
  }
  struct Case
  {
    std::string Name;
    double O[3], D[3];
  };
  std::vector<Case> cases = {
    { "along x through the spot", { -1, at[1], at[2] }, { 1, 0, 0 } },
    { "along z through the spot", { at[0], at[1], -1 }, { 0, 0, 1 } },
    { "diagonal through the spot", { at[0] - 1, at[1] - 1, at[2] - 1 }, { 1, 1, 1 } },
    { "on two finest planes by the spot", { -1, plane[1], plane[2] }, { 1, 0, 0 } },
    { "in a finest plane, oblique", { at[0] - 0.5, plane[1], -1 }, { 0.5, 0, 1 } },
    { "backwards through the spot", { at[0] + 0.7, at[1] + 0.2, at[2] - 0.4 },
      { -0.7, -0.2, 0.4 } },
    { "in the region's face x = 0", { 0, -1, 0.1 }, { 0, 1, 0.2 } },
    { "in the region's face z = 0.4", { -1, -0.3, 0.4 }, { 1, 0.2, 0 } },
    { "along the region's edge", { 0.6, -0.4, -1 }, { 0, 0, 1 } },
    { "across the region's corner", { -0.5, -1.3, -0.5 }, { 1, 1.8, 1 } },
    { "grazing the region's face", { -1, -0.25, 0.4 - 1e-9 }, { 1, 0.1, 1e-9 } },
    { "through the region", { -1, -0.7, 0.1 }, { 1, 0.5, 0.3 } },
  };
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 8; ++k)
  {
    // Rays near the spot in random directions, and random rays.
    const double spread = k < 5 ? std::ldexp(1.0, -4 * k) : 2.0;
    Case c{ "random",
      { at[0] + spread * uniform(random), at[1] + spread * uniform(random),
        at[2] + spread * uniform(random) },
      { uniform(random), uniform(random), uniform(random) } };
    cases.push_back(c);
  }
  for (Case& c : cases)
  {
    Normalize(c.D);
    double s0, s1;
    if (!Clip(c.O, c.D, s0, s1))
    {
      ASSERT_EQ(c.Name, "random") << "misses the grid";
      continue;
    }
    ExpectWalkEqualsDirect(grid, terms, direct, c.O, c.D, s0, s1, c.Name);
  }
}

INSTANTIATE_TEST_SUITE_P(PointSets, AdaptiveWalkerRays,
  ::testing::Values(std::make_tuple(false, false), std::make_tuple(true, false),
    std::make_tuple(false, true), std::make_tuple(true, true)));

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
  EXPECT_LE(check.MaxError, 1.0);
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

/// The point at s on the ray, kept inside [-1, 1]^3 (where the grid is 0 outside) against
/// rounding at the faces.
std::array<double, 3> Inside(const double o[3], const double d[3], double s)
{
  std::array<double, 3> p;
  for (int a = 0; a < 3; ++a)
    p[a] = std::clamp(o[a] + s * d[a], -1.0, 1.0);
  return p;
}

/// Whether a hat's support (unit coordinates, open) meets the open block [k, k + 1] 2^-B along
/// every axis: the brute-force definition of "the subspace is present in the block".
bool HatMeetsBlock(const HierarchicalPoint& p, const std::array<std::int64_t, 3>& block, int B)
{
  for (int d = 0; d < 3; ++d)
  {
    const double lo = std::ldexp(static_cast<double>(block[d]), -B);
    const double hi = std::ldexp(static_cast<double>(block[d] + 1), -B);
    const double width = p.Level[d] == 0 ? 1.0 : std::ldexp(1.0, -p.Level[d]);
    const double node =
      p.Level[d] == 0 ? 0.5 : std::ldexp(static_cast<double>(p.Index[d]), -p.Level[d]);
    if (!(node - width < hi && node + width > lo))
      return false;
  }
  return true;
}

TEST(BlockTable, PointSetsKeepTheSubspacesPresentInEachBlock)
{
  const double spot[3] = { 0.3141, 0.5926, 0.5358 };
  const SparseGrid grid = AdaptiveGrid(true, true, spot, 2);
  const int B = 3;
  const BlockTable table(grid, 0.0, Truncation::Global, B);
  const Layout& layout = grid.GetLayout();
  const std::int64_t n = table.GetBlocksPerAxis();
  for (std::int64_t bz = 0; bz < n; ++bz)
    for (std::int64_t by = 0; by < n; ++by)
      for (std::int64_t bx = 0; bx < n; ++bx)
      {
        std::set<int> present;
        std::array<int, 3> finest = { 0, 0, 0 };
        ForEachPoint(layout,
          [&](std::int64_t k, const HierarchicalPoint& p)
          {
            if (!HatMeetsBlock(p, { bx, by, bz }, B))
              return;
            present.insert(layout.SubspaceOf(k));
            for (int d = 0; d < 3; ++d)
              finest[d] = std::max(finest[d], p.Level[d]);
          });
        const BlockTable::Block& block = table.GetBlock(bx, by, bz);
        const auto& range = table.GetKeptSets()[static_cast<std::size_t>(block.KeptSet)];
        const std::set<int> kept(
          table.GetKept().begin() + range.first, table.GetKept().begin() + range.second);
        ASSERT_EQ(kept, present) << "block " << bx << " " << by << " " << bz;
        ASSERT_EQ(block.FinestLevel, finest) << "block " << bx << " " << by << " " << bz;
      }
  EXPECT_LT(table.GetMeanKeptSubspaces(), 0.5 * static_cast<double>(layout.GetSubspaces().size()));
}

TEST(BlockTable, PointSetsBoundTheirBlocksAndSkipOnlyWhatIsBelow)
{
  const double spot[3] = { 0.3141, 0.5926, 0.5358 };
  const SparseGrid grid = AdaptiveGrid(true, true, spot, 3);
  const Evaluator full(grid);
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const double eps : { 0.0, 1e-3 })
    for (Truncation mode : { Truncation::Global, Truncation::Blockwise })
    {
      const auto shared = std::make_shared<const BlockTable>(grid, eps, mode, 5);
      const BlockTable& table = *shared;
      const WalkTerms terms(grid, shared);
      EXPECT_LE(table.GetDroppedBound(), eps);
      // Skip the blocks below the median of their maxima.
      std::vector<double> maxima;
      for (const BlockTable::Block& block : table.GetBlocks())
        maxima.push_back(block.Max);
      std::nth_element(maxima.begin(), maxima.begin() + maxima.size() / 2, maxima.end());
      const double below = maxima[maxima.size() / 2];
      auto skip = [&](const BlockTable::Block& block) { return block.Max < below; };
      auto never = [](const BlockTable::Block&) { return false; };
      auto blockAt = [&](const std::array<double, 3>& p) -> const BlockTable::Block&
      {
        std::int64_t cell[3];
        for (int a = 0; a < 3; ++a)
          cell[a] = std::min<std::int64_t>(table.GetBlocksPerAxis() - 1,
            static_cast<std::int64_t>(
              (p[a] + 1) / 2 * static_cast<double>(table.GetBlocksPerAxis())));
        return table.GetBlock(cell[0], cell[1], cell[2]);
      };
      for (int k = 0; k < 36; ++k)
      {
        // Rays through the spot's neighbourhood, the refined region and anywhere.
        const double centre[3] = { k % 3 == 0 ? 2 * spot[0] - 1
            : k % 3 == 1                      ? 0.3
                                              : 0.0,
          k % 3 == 0     ? 2 * spot[1] - 1
            : k % 3 == 1 ? -0.25
                         : 0.0,
          k % 3 == 0     ? 2 * spot[2] - 1
            : k % 3 == 1 ? 0.2
                         : 0.0 };
        const double spread = k % 3 == 2 ? 1.0 : 0.1;
        double o[3], d[3] = { uniform(random), uniform(random), uniform(random) };
        for (int a = 0; a < 3; ++a)
          o[a] = centre[a] + spread * uniform(random);
        Normalize(d);
        double s0, s1;
        ASSERT_TRUE(Clip(o, d, s0, s1));
        // Every piece of f_eps is within eps of f and inside its block's bounds.
        std::vector<std::pair<double, double>> walked;
        RayWalker walker(grid, terms);
        walker.Walk(o, d, s0, s1, never,
          [&](double s, double h, const Cubic& c)
          {
            for (double f : { 0.1, 0.5, 0.9 })
            {
              const double t = s + f * h;
              const auto p = Inside(o, d, t);
              const double v = EvaluateCubic(c, f * h);
              EXPECT_LE(std::abs(v - full.Evaluate(p[0], p[1], p[2])), eps + 1e-11);
              EXPECT_GE(v, blockAt(p).Min);
              EXPECT_LE(v, blockAt(p).Max);
            }
            return true;
          });
        // With skipping, what is left out lies in blocks whose f_eps stays below the threshold.
        std::vector<std::pair<double, double>> kept;
        walker.Walk(o, d, s0, s1, skip,
          [&](double s, double h, const Cubic&)
          {
            kept.push_back({ s, s + h });
            return true;
          });
        const int samples = 200;
        std::size_t next = 0;
        for (int j = 0; j < samples; ++j)
        {
          // Fractions that no block face on a ray between two faces of the box falls on.
          const double t = s0 + (s1 - s0) * (j + 1 / M_PI) / samples;
          while (next < kept.size() && kept[next].second < t)
            ++next;
          if (next < kept.size() && kept[next].first <= t)
            continue;
          const auto p = Inside(o, d, t);
          EXPECT_LT(blockAt(p).Max, below) << k;
          EXPECT_LT(full.Evaluate(p[0], p[1], p[2]), below + eps + 1e-11);
        }
      }
    }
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
