#include "TestSizes.h"
#include "sgPixelOrder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

using namespace sparsegrid;

TEST(PixelOrder, IsAPermutationForEverySize)
{
  for (auto [w, h] : TestSizes())
  {
    const PixelOrder order(w, h);
    std::vector<std::int64_t> sorted = order.GetOrder();
    ASSERT_EQ(static_cast<int>(sorted.size()), w * h);
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < w * h; ++k)
      ASSERT_EQ(sorted[k], k) << w << "x" << h;
  }
}

TEST(PixelOrder, FirstRaysOfASquareAreItsCoarseGrids)
{
  for (int m = 0; m <= 7; ++m)
  {
    const int side = 1 << m;
    const PixelOrder order(side, side);
    for (int k = 0; k <= m; ++k)
    {
      const int step = side >> k;
      std::set<std::int64_t> coarse, first;
      for (int y = 0; y < side; y += step)
        for (int x = 0; x < side; x += step)
          coarse.insert(static_cast<std::int64_t>(y) * side + x);
      first.insert(order.GetOrder().begin(), order.GetOrder().begin() + (1 << (2 * k)));
      ASSERT_EQ(first, coarse) << "m " << m << " k " << k;
    }
  }
}

TEST(PixelOrder, CroppingKeepsTheSquareOrder)
{
  for (auto [w, h] : TestSizes())
  {
    const PixelOrder order(w, h);
    const int m = order.GetExponent();
    ASSERT_TRUE((1 << m) >= w && (1 << m) >= h && (m == 0 || (1 << (m - 1)) < std::max(w, h)));
    std::vector<std::pair<std::uint64_t, std::int64_t>> byIndex;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        byIndex.emplace_back(
          PixelOrder::SquareIndex(x, y, m), static_cast<std::int64_t>(y) * w + x);
    std::sort(byIndex.begin(), byIndex.end());
    for (std::size_t k = 0; k < byIndex.size(); ++k)
      ASSERT_EQ(order.GetOrder()[k], byIndex[k].second) << w << "x" << h << " position " << k;
  }
}

TEST(PixelOrder, PositionOfAndPixelAtMatchTheList)
{
  for (auto [w, h] : TestSizes())
  {
    const PixelOrder order(w, h);
    for (std::int64_t k = 0; k < order.GetNumberOfPixels(); ++k)
      ASSERT_EQ(order.PixelAt(k), order.GetOrder()[static_cast<std::size_t>(k)]) << w << "x" << h;
    for (std::int64_t first :
      { std::int64_t(0), order.GetNumberOfPixels() / 3, order.GetNumberOfPixels() - 1 })
    {
      const std::int64_t count = std::min<std::int64_t>(50, order.GetNumberOfPixels() - first);
      std::vector<std::int64_t> run(static_cast<std::size_t>(count));
      order.PixelsAt(first, count, run.data());
      for (std::int64_t k = 0; k < count; ++k)
        ASSERT_EQ(run[k], order.GetOrder()[static_cast<std::size_t>(first + k)]) << w << "x" << h;
    }
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        ASSERT_EQ(order.PositionOf(x, y), order.GetPositions()[static_cast<std::size_t>(y) * w + x])
          << w << "x" << h << " at " << x << "," << y;
  }
  const PixelOrder big(1920, 1080);
  EXPECT_EQ(big.PositionOf(1919, 1079), big.GetPositions().back());
  EXPECT_EQ(big.PositionOf(0, 0), 0);
}

TEST(PixelOrder, IdenticalAcrossCallsAndCached)
{
  const PixelOrder a(100, 75), b(100, 75);
  EXPECT_EQ(a.GetOrder(), b.GetOrder());
  auto c = PixelOrder::Get(100, 75);
  auto d = PixelOrder::Get(100, 75);
  EXPECT_EQ(c.get(), d.get());
  EXPECT_EQ(c->GetOrder(), a.GetOrder());
}

TEST(PixelOrder, BadSizesAreRejected)
{
  EXPECT_THROW(PixelOrder(0, 5), std::invalid_argument);
  EXPECT_THROW(PixelOrder(5, -1), std::invalid_argument);
  EXPECT_THROW(PixelOrder((1 << 20) + 1, 1), std::invalid_argument);
  EXPECT_THROW(PixelOrder(1 << 20, 1 << 20), std::invalid_argument);
  const PixelOrder order(4, 4);
  EXPECT_THROW(order.PositionOf(4, 0), std::out_of_range);
  EXPECT_THROW(order.PixelAt(16), std::out_of_range);
}
