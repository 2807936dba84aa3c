#include "ReferenceEvaluator.h"
#include "sgEvaluator.h"
#include "sgMemory.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace sparsegrid;

namespace
{
/// Max |interpolant - f| over random points and over the nodes.
struct Errors
{
  double Random = 0.0;
  double Nodes = 0.0;
};

template <typename F>
Errors Measure(int n, F f, bool boundary, std::int64_t samples = 20000)
{
  const SparseGrid grid = SparseGrid::FromFunction(n, f, UnitBounds, boundary);
  const Evaluator eval(grid);
  Errors errors;
  const std::vector<double> xyz = reference::RandomPoints(samples, 101);
  std::vector<double> got(samples), want(samples);
  eval.Evaluate(xyz.data(), samples, got.data());
  f(xyz.data(), samples, want.data());
  for (std::int64_t k = 0; k < samples; ++k)
    errors.Random = std::max(errors.Random, std::abs(got[k] - want[k]));
  const std::int64_t count = grid.GetNumberOfPoints();
  std::vector<double> nodes(3 * count);
  grid.WorldPoints(0, count, nodes.data());
  got.resize(count);
  want.resize(count);
  eval.Evaluate(nodes.data(), count, got.data());
  f(nodes.data(), count, want.data());
  for (std::int64_t k = 0; k < count; ++k)
    errors.Nodes = std::max(errors.Nodes, std::abs(got[k] - want[k]));
  return errors;
}
} // namespace

TEST(HardCases, SmoothFunctionConvergesBetterThanSixFoldPerTwoLevels)
{
  double previous = Measure(6, reference::SmoothBump, false).Random;
  for (int n = 8; n <= 10; n += 2)
  {
    const double error = Measure(n, reference::SmoothBump, false).Random;
    EXPECT_LT(error * 6.0, previous) << "level " << n;
    previous = error;
  }
}

TEST(HardCases, StepIsExactAtNodesAndBoundedBetween)
{
  // A sphere of value 1 in a field of 0: the jump cannot be resolved, but nodes stay exact, values
  // between stay within the span of the surpluses' sum, and the L1 error shrinks with the level.
  auto step = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
    {
      const double dx = xyz[3 * k] - 0.5, dy = xyz[3 * k + 1] - 0.5, dz = xyz[3 * k + 2] - 0.5;
      values[k] = dx * dx + dy * dy + dz * dz < 0.09 ? 1.0 : 0.0;
    }
  };
  double previousL1 = 1e300;
  for (int n : { 6, 9, 12 })
  {
    const Errors errors = Measure(n, step, false, 1);
    EXPECT_EQ(errors.Nodes, 0.0) << "level " << n;
    const SparseGrid grid = SparseGrid::FromFunction(n, step);
    const Evaluator eval(grid);
    const std::int64_t samples = 20000;
    const std::vector<double> xyz = reference::RandomPoints(samples, 7);
    std::vector<double> got(samples), want(samples);
    eval.Evaluate(xyz.data(), samples, got.data());
    step(xyz.data(), samples, want.data());
    double l1 = 0.0, bound = 0.0;
    for (double m : grid.SubspaceMaxAbs())
      bound += m;
    for (std::int64_t k = 0; k < samples; ++k)
    {
      l1 += std::abs(got[k] - want[k]) / samples;
      ASSERT_LE(std::abs(got[k]), bound);
    }
    EXPECT_LT(l1, previousL1) << "level " << n;
    previousL1 = l1;
  }
}

TEST(HardCases, SteepTanhConverges)
{
  auto steep = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
    {
      const double x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
      values[k] = std::tanh(200 * (x - 0.5)) * 16 * y * (1 - y) * z * (1 - z);
    }
  };
  const Errors coarse = Measure(8, steep, true);
  const Errors fine = Measure(13, steep, true);
  EXPECT_LE(coarse.Nodes, 1e-14);
  EXPECT_LE(fine.Nodes, 1e-14);
  EXPECT_LT(fine.Random * 10, coarse.Random);
}

TEST(HardCases, LargeOffsetKeepsRelativeAccuracy)
{
  // 1e9 + small wave with a boundary grid: the constant lives in the boundary hats, the wave in
  // the surpluses, so the error relative to 1e9 stays at 1e-14 (a few dozen roundings).
  auto offset = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
      values[k] = 1e9 + std::sin(3 * xyz[3 * k]) * std::cos(2 * xyz[3 * k + 1]) + xyz[3 * k + 2];
  };
  auto wave = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
      values[k] = std::sin(3 * xyz[3 * k]) * std::cos(2 * xyz[3 * k + 1]) + xyz[3 * k + 2];
  };
  const Errors big = Measure(9, offset, true);
  const Errors small = Measure(9, wave, true);
  const double relative = 1e-14 * 1e9;
  EXPECT_LE(big.Nodes, relative);
  EXPECT_LE(big.Random, small.Random + relative);
}

TEST(HardCases, TinyValuesAroundTenToMinus300)
{
  auto tiny = [](const double* xyz, std::int64_t count, double* values)
  {
    reference::SmoothBump(xyz, count, values);
    for (std::int64_t k = 0; k < count; ++k)
      values[k] *= 1e-300;
  };
  const SparseGrid small = SparseGrid::FromFunction(8, tiny);
  const SparseGrid unit = SparseGrid::FromFunction(8, reference::SmoothBump);
  const std::vector<double> xyz = reference::RandomPoints(5000, 11);
  std::vector<double> a(5000), b(5000);
  Evaluator(small).Evaluate(xyz.data(), 5000, a.data());
  Evaluator(unit).Evaluate(xyz.data(), 5000, b.data());
  for (int k = 0; k < 5000; ++k)
  {
    ASSERT_TRUE(std::isnormal(a[k]) || a[k] == 0.0);
    ASSERT_NEAR(a[k] / 1e-300, b[k], 1e-13 * std::max(1.0, std::abs(b[k])));
  }
}

TEST(HardCases, BoundaryOutsideAndNonFinitePoints)
{
  const SparseGrid zero = SparseGrid::FromFunction(7, reference::SmoothBump);
  const Evaluator eval(zero);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(eval.Evaluate(0.0, 0.4, 0.4), 0.0);
  EXPECT_EQ(eval.Evaluate(1.0, 0.4, 0.4), 0.0);
  EXPECT_EQ(eval.Evaluate(0.3, 1.0, 0.0), 0.0);
  EXPECT_EQ(eval.Evaluate(1.5, 0.5, 0.5), 0.0);
  EXPECT_EQ(eval.Evaluate(-1e300, 0.5, 0.5), 0.0);
  EXPECT_TRUE(std::isnan(eval.Evaluate(nan, 0.5, 0.5)));
  EXPECT_TRUE(std::isnan(eval.Evaluate(0.5, inf, 0.5)));
  EXPECT_TRUE(std::isnan(eval.Evaluate(2.0, 0.5, -inf)));
  const double points[6] = { nan, 0.5, 0.5, 0.5, 0.5, 7.0 };
  double gradients[6];
  eval.Gradient(points, 2, gradients);
  EXPECT_TRUE(std::isnan(gradients[0]) && std::isnan(gradients[2]));
  EXPECT_EQ(gradients[3], 0.0);
  EXPECT_EQ(gradients[5], 0.0);

  // With boundary hats the faces carry the function: a trilinear field is reproduced everywhere.
  auto trilinear = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
      values[k] = 2 + xyz[3 * k] - 3 * xyz[3 * k + 1] * xyz[3 * k + 2] +
        xyz[3 * k] * xyz[3 * k + 1] * xyz[3 * k + 2];
  };
  const Errors errors = Measure(4, trilinear, true);
  EXPECT_LE(errors.Random, 1e-14);
  const Evaluator boundary(SparseGrid::FromFunction(4, trilinear, UnitBounds, true));
  EXPECT_DOUBLE_EQ(boundary.Evaluate(1.0, 1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(boundary.Evaluate(0.0, 0.0, 0.0), 2.0);
}

TEST(HardCases, ValuesOnDyadicPlanesAreContinuous)
{
  const SparseGrid grid = SparseGrid::FromFunction(8, reference::SmoothBump);
  const Evaluator eval(grid);
  for (int m = 1; m < 256; m += 7)
  {
    const double plane = m / 256.0;
    const double on = eval.Evaluate(plane, 0.37, plane);
    const double expected =
      reference::Evaluate(grid, std::array<double, 3>{ plane, 0.37, plane }.data());
    EXPECT_NEAR(on, expected, 1e-14);
    EXPECT_NEAR(on, eval.Evaluate(std::nextafter(plane, 0.0), 0.37, plane), 1e-12);
    EXPECT_NEAR(on, eval.Evaluate(std::nextafter(plane, 1.0), 0.37, plane), 1e-12);
  }
}

TEST(HardCases, LevelOneIsOneHat)
{
  SparseGrid grid(1);
  ASSERT_EQ(grid.GetNumberOfPoints(), 1);
  grid.GetCoefficients()[0] = 2.5;
  const Evaluator eval(grid);
  EXPECT_DOUBLE_EQ(eval.Evaluate(0.5, 0.5, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(eval.Evaluate(0.25, 0.5, 0.75), 2.5 * 0.5 * 0.5);
}

TEST(HardCases, LevelTwentyBuildsAndEvaluates)
{
  // 209 M points (1.67 GB). The interpolation error keeps falling ~10x per two levels (3e-5 at
  // level 12), so a level-20 grid must be within 1e-8 of the function; the finest nodes stay exact.
  const SparseGrid grid =
    SparseGrid::FromFunction(20, reference::SmoothBump, UnitBounds, false, "bump", 0, 1 << 20);
  EXPECT_EQ(grid.GetNumberOfPoints(), (std::int64_t(1) << 19) * 382 - 1);
  const Evaluator eval(grid);
  const std::int64_t samples = 100000;
  std::vector<double> xyz = reference::RandomPoints(samples, 2020);
  std::vector<double> got(samples), want(samples);
  eval.Evaluate(xyz.data(), samples, got.data());
  reference::SmoothBump(xyz.data(), samples, want.data());
  double worst = 0.0;
  for (std::int64_t k = 0; k < samples; ++k)
    worst = std::max(worst, std::abs(got[k] - want[k]));
  EXPECT_LT(worst, 1e-8);
  grid.WorldPoints(grid.GetNumberOfPoints() - samples, grid.GetNumberOfPoints(), xyz.data());
  eval.Evaluate(xyz.data(), samples, got.data());
  reference::SmoothBump(xyz.data(), samples, want.data());
  for (std::int64_t k = 0; k < samples; ++k)
    ASSERT_NEAR(got[k], want[k], 1e-13) << k;
}

TEST(HardCases, HugePageAdviceKeepsEveryValue)
{
  // MADV_COLLAPSE copies pages into huge ones: every value must survive, on unaligned ranges too.
  std::vector<double> values(3 << 20);
  for (std::size_t k = 0; k < values.size(); ++k)
    values[k] = static_cast<double>(k) * 0.5 - 7.0;
  AdviseHugePages(values.data() + 3, (values.size() - 10) * sizeof(double));
  AdviseHugePages(nullptr, 1 << 30);
  AdviseHugePages(values.data(), 100);
  for (std::size_t k = 0; k < values.size(); ++k)
    ASSERT_EQ(values[k], static_cast<double>(k) * 0.5 - 7.0) << "at " << k;
}
