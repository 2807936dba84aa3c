#include "TestSizes.h"
#include "sgPixelOrder.h"
#include "sgRayDistribution.h"

#include <gtest/gtest.h>

#include <algorithm>

using namespace sparsegrid;

namespace
{
const Selection AllSelections[] = { Selection::Constant, Selection::Linear, Selection::TileCounting,
  Selection::GoldenRatio, Selection::Random };
}

TEST(RayDistribution, RanksPartitionThePixelsOneRayPerSlot)
{
  for (auto [w, h] : TestSizes())
  {
    const auto order = PixelOrder::Get(w, h);
    const std::int64_t pixels = order->GetNumberOfPixels();
    for (int n : { 1, 2, 3, 4, 5, 7, 16, 96, 1000 })
    {
      for (Selection selection : AllSelections)
      {
        const RayDistribution distribution(order->GetOrder(), w, h, n, selection);
        std::vector<int> owner(static_cast<std::size_t>(pixels), -1);
        for (int r = 0; r < n; ++r)
        {
          const auto positions = distribution.PositionsOf(r);
          ASSERT_TRUE(std::is_sorted(positions.begin(), positions.end()));
          // Exactly one ray in every full slot, at most one in the partial one.
          const std::int64_t fullSlots = pixels / n;
          ASSERT_GE(static_cast<std::int64_t>(positions.size()), fullSlots);
          ASSERT_LE(static_cast<std::int64_t>(positions.size()), fullSlots + 1);
          for (std::size_t k = 0; k < positions.size(); ++k)
          {
            ASSERT_EQ(positions[k] / n, static_cast<std::int64_t>(k)) << "slot of ray " << k;
            ASSERT_EQ(owner[static_cast<std::size_t>(positions[k])], -1) << "claimed twice";
            owner[static_cast<std::size_t>(positions[k])] = r;
            ASSERT_EQ(distribution.OwnerOf(positions[k]), r);
          }
        }
        ASSERT_EQ(std::count(owner.begin(), owner.end(), -1), 0)
          << w << "x" << h << " n " << n << " " << SelectionName(selection);
      }
    }
  }
}

TEST(RayDistribution, RankPixelsAreDeterministicAndMatchTheDistribution)
{
  for (Selection selection : AllSelections)
  {
    const auto a = RankPixels(100, 75, 5, 3, selection);
    const auto b = RankPixels(100, 75, 5, 3, selection);
    EXPECT_EQ(a, b);
    const auto order = PixelOrder::Get(100, 75);
    const RayDistribution distribution(order->GetOrder(), 100, 75, 5, selection);
    const auto positions = distribution.PositionsOf(3);
    ASSERT_EQ(a.size(), positions.size());
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_EQ(a[k], order->GetOrder()[static_cast<std::size_t>(positions[k])]);
  }
}

TEST(RayDistribution, ConstantAndLinearSelectionsAreTheirFormulas)
{
  const auto order = PixelOrder::Get(10, 10);
  const RayDistribution constant(order->GetOrder(), 10, 10, 7, Selection::Constant);
  const RayDistribution linear(order->GetOrder(), 10, 10, 7, Selection::Linear);
  for (std::int64_t t = 0; t < constant.GetNumberOfSlots(); ++t)
  {
    EXPECT_EQ(constant.ShiftOf(t), 0);
    EXPECT_EQ(linear.ShiftOf(t), t % 7);
  }
  EXPECT_EQ(constant.PositionsOf(2)[3], 3 * 7 + 2);
}

TEST(RayDistribution, ThreadsSplitARanksShareTheSameWay)
{
  const auto order = PixelOrder::Get(64, 64);
  const auto mine = RankPixels(64, 64, 3, 1);
  const RayDistribution threads(mine, 64, 64, 4);
  std::vector<std::int64_t> merged;
  for (int t = 0; t < 4; ++t)
    for (auto x : threads.PositionsOf(t))
      merged.push_back(mine[static_cast<std::size_t>(x)]);
  std::sort(merged.begin(), merged.end());
  std::vector<std::int64_t> expected = mine;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(merged, expected);
}

TEST(RayDistribution, BadArgumentsAreRejected)
{
  const auto order = PixelOrder::Get(8, 8);
  EXPECT_THROW(RayDistribution(order->GetOrder(), 8, 8, 0), std::invalid_argument);
  EXPECT_THROW(RayDistribution(order->GetOrder(), 8, 8, (1 << 20) + 1), std::invalid_argument);
  EXPECT_THROW(SelectionFromName("best"), std::invalid_argument);
  EXPECT_EQ(SelectionFromName("default"), DefaultSelection);
  const RayDistribution d(order->GetOrder(), 8, 8, 3);
  EXPECT_THROW(d.PositionsOf(3), std::out_of_range);
  EXPECT_THROW(d.OwnerOf(64), std::out_of_range);
}

TEST(RayDistribution, OnDemandSlotsEqualTheWholeTable)
{
  const auto order = PixelOrder::Get(123, 77);
  for (Selection selection : AllSelections)
  {
    const RayDistribution whole(order->GetOrder(), 123, 77, 6, selection);
    const RayDistribution lazy(order, 6, selection);
    for (int part = 0; part < 6; ++part)
    {
      std::vector<std::int64_t> pieces;
      for (std::int64_t first = 0; first < lazy.GetNumberOfSlots(); first += 97)
      {
        const auto piece = lazy.PositionsOf(part, first, first + 97);
        pieces.insert(pieces.end(), piece.begin(), piece.end());
      }
      ASSERT_EQ(pieces, whole.PositionsOf(part)) << SelectionName(selection) << " part " << part;
    }
  }
}
