#include "ReferenceEvaluator.h"
#include "sgEvaluator.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace sparsegrid;

namespace
{
void Trig(const double* xyz, std::int64_t count, double* values)
{
  for (std::int64_t k = 0; k < count; ++k)
  {
    values[k] = std::sin(7 * xyz[3 * k]) + std::cos(5 * xyz[3 * k + 1] * xyz[3 * k + 2]) - 0.3;
  }
}
} // namespace

TEST(Evaluator, EqualsReferenceAtRandomPoints)
{
  for (bool boundary : { false, true })
  {
    for (int n = 2; n <= 10; ++n)
    {
      const SparseGrid grid = SparseGrid::FromFunction(n,
        boundary ? FieldFunction(Trig) : FieldFunction(reference::SmoothBump), UnitBounds,
        boundary);
      const std::int64_t count = n <= 8 ? 300 : 40;
      const std::vector<double> xyz = reference::RandomPoints(count, 17 + n);
      std::vector<double> got(count);
      Evaluator(grid).Evaluate(xyz.data(), count, got.data());
      for (std::int64_t k = 0; k < count; ++k)
      {
        const double expected = reference::Evaluate(grid, &xyz[3 * k]);
        ASSERT_NEAR(got[k], expected, 1e-12 * std::max(1.0, std::abs(expected)))
          << "level " << n << " boundary " << boundary << " point " << k;
      }
    }
  }
}

TEST(Evaluator, WorldBoundsMapAffinely)
{
  const Bounds bounds = { -5.0, 5.0, 100.0, 101.0, -1e-3, 1e-3 };
  auto f = [&](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
    {
      double unit[3];
      for (int d = 0; d < 3; ++d)
        unit[d] = (xyz[3 * k + d] - bounds[2 * d]) / (bounds[2 * d + 1] - bounds[2 * d]);
      reference::SmoothBump(unit, 1, values + k);
    }
  };
  const SparseGrid world = SparseGrid::FromFunction(8, f, bounds);
  const SparseGrid unit = SparseGrid::FromFunction(8, reference::SmoothBump);
  const Evaluator worldEval(world), unitEval(unit);
  const std::vector<double> xyz = reference::RandomPoints(500, 3);
  for (int k = 0; k < 500; ++k)
  {
    const double* u = &xyz[3 * k];
    const double w = worldEval.Evaluate(-5 + 10 * u[0], 100 + u[1], -1e-3 + 2e-3 * u[2]);
    ASSERT_NEAR(w, unitEval.Evaluate(u[0], u[1], u[2]), 1e-12);
  }
}

TEST(Evaluator, ResultsAreIndependentOfThreadsAndBatching)
{
  const SparseGrid grid = SparseGrid::FromFunction(10, Trig, UnitBounds, true);
  const std::int64_t count = 100003;
  const std::vector<double> xyz = reference::RandomPoints(count, 5);
  std::vector<double> one(count), three(count);
  Evaluator(grid, 0.0, 1).Evaluate(xyz.data(), count, one.data());
  Evaluator(grid, 0.0, 3).Evaluate(xyz.data(), count, three.data());
  EXPECT_EQ(std::memcmp(one.data(), three.data(), 8 * count), 0);
  const Evaluator single(grid);
  for (std::int64_t k = 0; k < count; k += 997)
  {
    ASSERT_EQ(single.Evaluate(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]), one[k]) << k;
  }
}

TEST(Evaluator, GradientMatchesDifferencesInsideCells)
{
  const Bounds bounds = { 0.0, 2.0, -1.0, 1.0, 0.0, 0.5 };
  const SparseGrid grid = SparseGrid::FromFunction(7, Trig, bounds, true);
  const Evaluator eval(grid);
  const std::vector<double> unit = reference::RandomPoints(200, 9);
  const double h = 1e-7;
  for (int k = 0; k < 200; ++k)
  {
    double p[3];
    for (int d = 0; d < 3; ++d)
      p[d] = bounds[2 * d] + unit[3 * k + d] * (bounds[2 * d + 1] - bounds[2 * d]) * 0.999;
    double g[3];
    eval.Gradient(p, 1, g);
    for (int d = 0; d < 3; ++d)
    {
      // Skip the rare sample within h of a plane x_d = m 2^-7, where the gradient jumps.
      const double cell =
        std::ldexp((p[d] - bounds[2 * d]) / (bounds[2 * d + 1] - bounds[2 * d]), 7);
      if (cell - std::floor(cell) > 1 - 1e-4)
        continue;
      double q[3] = { p[0], p[1], p[2] };
      q[d] += h;
      const double forward =
        (eval.Evaluate(q[0], q[1], q[2]) - eval.Evaluate(p[0], p[1], p[2])) / h;
      ASSERT_NEAR(g[d], forward, 1e-5 * std::max(1.0, std::abs(forward))) << k << " dim " << d;
    }
  }
}

TEST(Evaluator, GradientIsOneSidedFromAboveOnDyadicPlanes)
{
  const SparseGrid grid = SparseGrid::FromFunction(6, Trig, UnitBounds, true);
  const Evaluator eval(grid);
  const double h = 1e-6;
  for (double plane : { 0.0, 0.25, 0.5, 0.703125, 3.0 / 64 })
  {
    const double p[3] = { plane, 0.3, 0.6 };
    double g[3];
    eval.Gradient(p, 1, g);
    const double above = (eval.Evaluate(plane + h, 0.3, 0.6) - eval.Evaluate(plane, 0.3, 0.6)) / h;
    EXPECT_NEAR(g[0], above, 1e-6 * std::max(1.0, std::abs(above))) << plane;
  }
  // On the upper bound the derivative is that of the piece below.
  const double p[3] = { 1.0, 0.3, 0.6 };
  double g[3];
  eval.Gradient(p, 1, g);
  const double below = (eval.Evaluate(1.0, 0.3, 0.6) - eval.Evaluate(1.0 - h, 0.3, 0.6)) / h;
  EXPECT_NEAR(g[0], below, 1e-6 * std::max(1.0, std::abs(below)));
}

TEST(Evaluator, TruncationBoundHolds)
{
  const SparseGrid grid = SparseGrid::FromFunction(10, Trig, UnitBounds, true);
  const std::int64_t count = 20000;
  const std::vector<double> xyz = reference::RandomPoints(count, 77);
  std::vector<double> exact(count), cut(count);
  const Evaluator full(grid);
  full.Evaluate(xyz.data(), count, exact.data());
  int previousKept = full.GetNumberOfKeptSubspaces();
  for (double eps : { 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 1e-1 })
  {
    const Evaluator truncated(grid, eps);
    EXPECT_LE(truncated.GetDroppedBound(), eps);
    EXPECT_LE(truncated.GetNumberOfKeptSubspaces(), previousKept);
    previousKept = truncated.GetNumberOfKeptSubspaces();
    truncated.Evaluate(xyz.data(), count, cut.data());
    double worst = 0.0;
    for (std::int64_t k = 0; k < count; ++k)
      worst = std::max(worst, std::abs(cut[k] - exact[k]));
    EXPECT_LE(worst, truncated.GetDroppedBound() + 1e-13) << "eps " << eps;
  }
  EXPECT_LT(previousKept, full.GetNumberOfKeptSubspaces() / 2);
  EXPECT_THROW(Evaluator(grid, -1.0), std::invalid_argument);
  EXPECT_THROW(Evaluator(grid, std::nan("")), std::invalid_argument);
}

TEST(Evaluator, AKeptMaskOfTheWrongLengthIsRefused)
{
  const SparseGrid grid = SparseGrid::FromFunction(4, Trig, UnitBounds, false);
  const std::size_t subspaces = grid.GetLayout().GetSubspaces().size();
  const Evaluator full(grid);
  for (std::size_t length : { std::size_t(0), subspaces - 1, subspaces + 1 })
  {
    const std::vector<bool> mask(length, true);
    EXPECT_THROW(Evaluator(grid, mask, 0.0), std::invalid_argument) << length;
    EXPECT_THROW(Evaluator(full, mask, 0.0), std::invalid_argument) << length;
  }
  EXPECT_NO_THROW(Evaluator(full, std::vector<bool>(subspaces, true), 0.0));
}
