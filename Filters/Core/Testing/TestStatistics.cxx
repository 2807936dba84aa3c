#include "sgStatistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace sparsegrid;

TEST(Statistics, TheSampleStartsAtTheCentreAndStaysInTheBox)
{
  const Bounds box = { -1.0, 3.0, 0.0, 1.0, 10.0, 12.0 };
  const std::array<double, 3> centre = SamplePoint(box, 0);
  EXPECT_DOUBLE_EQ(centre[0], 1.0);
  EXPECT_DOUBLE_EQ(centre[1], 0.5);
  EXPECT_DOUBLE_EQ(centre[2], 11.0);
  // Point k is frac(1/2 + k / p^(d+1)) of each side, p^3 = p + 1.
  const double p = 1.324717957244746025960908854;
  const std::array<double, 3> tenth = SamplePoint(box, 10);
  EXPECT_NEAR(tenth[0], -1.0 + 4.0 * std::fmod(0.5 + 10.0 / p, 1.0), 1e-12);
  EXPECT_NEAR(tenth[2], 10.0 + 2.0 * std::fmod(0.5 + 10.0 / (p * p * p), 1.0), 1e-12);
  for (int k = 0; k < 1000; ++k)
  {
    const std::array<double, 3> point = SamplePoint(box, k);
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_GE(point[d], box[2 * d]);
      EXPECT_LT(point[d], box[2 * d + 1]);
    }
  }
}

TEST(Statistics, SampleValuesOfALinearFieldAreItsValuesThere)
{
  // A boundary grid interpolates a linear field exactly.
  const Bounds box = { 0.0, 2.0, 0.0, 1.0, 0.0, 1.0 };
  auto linear = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
      values[k] = 1.0 + xyz[3 * k] - 2.0 * xyz[3 * k + 1] + 0.5 * xyz[3 * k + 2];
  };
  const SparseGrid grid = SparseGrid::FromFunction(4, linear, box, true);
  const std::vector<double> values = SampleValues(grid, 257, 2);
  std::vector<double> expected(257);
  for (int k = 0; k < 257; ++k)
  {
    const std::array<double, 3> point = SamplePoint(box, k);
    linear(point.data(), 1, &expected[k]);
  }
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(values.size(), expected.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    EXPECT_NEAR(values[k], expected[k], 1e-13);
  EXPECT_EQ(values, SampleValues(grid, 257, 1)); // threads do not matter
  EXPECT_THROW(SampleValues(grid, 0), std::invalid_argument);
}

TEST(Statistics, QuantilesInterpolateBetweenOrderStatistics)
{
  EXPECT_EQ(Quantiles({ 1.0, 2.0, 3.0, 4.0, 5.0 }, 3), (std::vector<double>{ 1.0, 3.0, 5.0 }));
  EXPECT_EQ(Quantiles({ 0.0, 10.0 }, 5), (std::vector<double>{ 0.0, 2.5, 5.0, 7.5, 10.0 }));
  EXPECT_EQ(Quantiles({ 7.0 }, 2), (std::vector<double>{ 7.0, 7.0 }));
  EXPECT_THROW(Quantiles({}, 3), std::invalid_argument);
  EXPECT_THROW(Quantiles({ 1.0 }, 1), std::invalid_argument);
}
