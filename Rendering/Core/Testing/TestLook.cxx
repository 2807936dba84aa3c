#include "sgLook.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace sparsegrid;

namespace
{
/// Quantiles of `count` + 1 equal steps over [lo, hi]: a uniform distribution.
std::vector<double> Uniform(double lo, double hi, int count = 32)
{
  std::vector<double> q(count + 1);
  for (int k = 0; k <= count; ++k)
    q[k] = lo + (hi - lo) * k / count;
  return q;
}
} // namespace

TEST(Look, AnObjectStartsAtOtsusThreshold)
{
  // Uniform on [0, 1]: Otsu splits it in the middle, half of it above.
  EXPECT_NEAR(OpacityStart(Uniform(0.0, 1.0)), 0.5, 1.0 / 256);
  // Two equal clusters, [0, 1] and [9, 10]: the threshold lies between them.
  std::vector<double> clusters = Uniform(0.0, 1.0, 16);
  for (double v : Uniform(9.0, 10.0, 16))
    clusters.push_back(v);
  clusters.erase(clusters.begin() + 16); // 33 quantiles: 1 then 9 in the middle
  const double start = OpacityStart(clusters);
  EXPECT_GE(start, 1.0);
  EXPECT_LE(start, 9.0);
}

TEST(Look, ASparseFeatureStartsAtTheMedian)
{
  // 31/32 of the values in [0, 0.01], 1/32 in [0.01, 1]: Otsu would keep only part of that 1/32.
  std::vector<double> q = Uniform(0.0, 0.01, 31);
  q.push_back(1.0);
  ASSERT_EQ(q.size(), 33u);
  EXPECT_DOUBLE_EQ(OpacityStart(q), q[16]);
}

TEST(Look, ThePeakGivesTheRequestedOpticalDepth)
{
  // Uniform on [0, 1], start 1/2: the mean of -ln(1 - a r) over r uniform on [0, 1], halved, is
  // (a + (1 - a) ln(1 - a)) / (2a).
  const double ray = 2.0, unit = 0.05, samples = ray / unit;
  const std::vector<std::array<double, 2>> points =
    BalancedOpacityPoints(Uniform(0.0, 1.0), 0.0, 1.0, ray, unit);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0][0], 0.0);
  EXPECT_EQ(points[0][1], 0.0);
  EXPECT_EQ(points[1][1], 0.0);
  EXPECT_EQ(points[2][0], 1.0);
  const double a = points[2][1], start = points[1][0];
  const double depth = samples * (1.0 - start) * (a + (1.0 - a) * std::log1p(-a)) / a;
  EXPECT_NEAR(depth, DefaultOpticalDepth, 2e-3);
  // A level finer (half the unit distance) halves the peak's share of each step.
  const double finer = BalancedOpacityPoints(Uniform(0.0, 1.0), 0.0, 1.0, ray, unit / 2)[2][1];
  EXPECT_LT(finer, a);
}

TEST(Look, ThePeakStopsAtTheMaximumOpacity)
{
  // A short ray through a faint volume cannot reach the depth: the peak is capped.
  const auto points = BalancedOpacityPoints(Uniform(0.0, 1.0), 0.0, 1.0, 0.01, 1.0);
  EXPECT_EQ(points.back()[1], MaxOpacity);
  // A constant field: the unit range of LevelsOfValues.
  const auto constant = BalancedOpacityPoints({ 3.0, 3.0 }, 3.0, 3.0, 1.0, 1.0);
  EXPECT_EQ(constant, (std::vector<std::array<double, 2>>{ { 3.0, 0.0 }, { 4.0, MaxOpacity } }));
}

TEST(Look, BadArgumentsAreRefused)
{
  EXPECT_THROW(BalancedOpacityPoints({ 1.0 }, 0.0, 1.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(BalancedOpacityPoints({ -1.0, 1.0 }, 0.0, 1.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(BalancedOpacityPoints({ 0.0, 1.0 }, 0.0, 1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(BalancedOpacityPoints({ 0.0, 1.0 }, 0.0, 1.0, 1.0, -1.0), std::invalid_argument);
}
