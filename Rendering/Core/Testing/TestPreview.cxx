#include "TestSizes.h"
#include "sgPixelOrder.h"
#include "sgPreview.h"
#include "sgRayDistribution.h"

#include <gtest/gtest.h>

using namespace sparsegrid;

namespace
{
/// Straightforward preview: the rendered set is the first k positions; a pixel shows the nearest
/// rendered corner of the dyadic blocks that contain it, trying blocks from the smallest up, whose
/// ray (where depths are given) ended as the pixel's: both at the far plane or both on geometry.
std::vector<std::int64_t> ReferenceSources(
  int w, int h, std::int64_t k, const std::vector<float>& depth = {})
{
  const PixelOrder order(w, h);
  std::vector<std::int64_t> sources(static_cast<std::size_t>(w) * h, -1);
  auto rendered = [&](int x, int y) {
    return order.GetPositions()[static_cast<std::size_t>(y) * w + x] < k;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int s = 0; s <= order.GetExponent(); ++s)
      {
        const int cx = (x >> s) << s, cy = (y >> s) << s;
        const bool sameEnd = depth.empty() ||
          (depth[static_cast<std::size_t>(cy) * w + cx] == 1.0f) == (depth[static_cast<std::size_t>(y) * w + x] == 1.0f);
        if (rendered(cx, cy) && sameEnd)
        {
          sources[static_cast<std::size_t>(y) * w + x] = static_cast<std::int64_t>(cy) * w + cx;
          break;
        }
      }
  return sources;
}
} // namespace

TEST(Preview, EqualsTheStraightforwardReconstruction)
{
  for (auto [w, h] : TestSizes())
  {
    const PixelOrder order(w, h);
    const std::int64_t pixels = order.GetNumberOfPixels();
    for (std::int64_t k : { std::int64_t(0), std::int64_t(1), std::int64_t(2), std::int64_t(5),
           pixels / 64, pixels / 16, pixels / 3, pixels - 1, pixels })
    {
      if (k < 0 || k > pixels)
        continue;
      ASSERT_EQ(PreviewSources(order, k), ReferenceSources(w, h, k)) << w << "x" << h << " k " << k;
    }
  }
}

TEST(Preview, SourcesAreRenderedAndRenderedPixelsShowThemselves)
{
  const PixelOrder order(100, 75);
  for (std::int64_t k : { 1, 47, 468, 2000, 7499 })
  {
    const auto sources = PreviewSources(order, k);
    for (std::int64_t p = 0; p < order.GetNumberOfPixels(); ++p)
    {
      const std::int64_t source = sources[static_cast<std::size_t>(p)];
      ASSERT_LT(order.GetPositions()[static_cast<std::size_t>(source)], k);
      if (order.GetPositions()[static_cast<std::size_t>(p)] < k)
        ASSERT_EQ(source, p);
    }
  }
  EXPECT_THROW(PreviewSources(order, -1), std::invalid_argument);
  EXPECT_THROW(PreviewSources(order, 7501), std::invalid_argument);
}

TEST(Preview, RanksFillingTheirOwnBlocksComposeTheFullPreview)
{
  const PixelOrder order(64, 64);
  const RayDistribution distribution(order.GetOrder(), 64, 64, 5);
  const std::int64_t k = 5 * 40; // every rank has rendered 40 rays
  const auto sources = PreviewSources(order, k);
  std::vector<int> filledBy(sources.size(), -1);
  for (int rank = 0; rank < 5; ++rank)
    for (std::size_t p = 0; p < sources.size(); ++p)
      if (distribution.OwnerOf(order.GetPositions()[static_cast<std::size_t>(sources[p])]) == rank)
      {
        ASSERT_EQ(filledBy[p], -1);
        filledBy[p] = rank;
      }
  for (int f : filledBy)
    ASSERT_GE(f, 0);
}

namespace
{
/// Depth limits of a w x h frame with an outline drawn in it: two lines at nearer depths (one
/// horizontal, one diagonal, crossing), 1 elsewhere.
std::vector<float> OutlineDepths(int w, int h)
{
  std::vector<float> depth(static_cast<std::size_t>(w) * h, 1.0f);
  for (int x = 0; x < w; ++x)
  {
    depth[static_cast<std::size_t>(h / 3) * w + x] = 0.25f;
    const int y = h - 1 - x * h / w;
    depth[static_cast<std::size_t>(y) * w + x] = 0.5f;
  }
  return depth;
}
} // namespace

TEST(Preview, WithDepthsEqualsTheStraightforwardReconstruction)
{
  for (auto [w, h] : TestSizes())
  {
    const PixelOrder order(w, h);
    const std::vector<float> depth = OutlineDepths(w, h);
    const std::int64_t pixels = order.GetNumberOfPixels();
    for (std::int64_t k : { std::int64_t(1), std::int64_t(5), pixels / 64, pixels / 16, pixels / 3, pixels })
    {
      if (k < 1 || k > pixels)
        continue;
      ASSERT_EQ(PreviewSources(order, k, depth), ReferenceSources(w, h, k, depth))
        << w << "x" << h << " k " << k;
    }
  }
}

TEST(Preview, NoPixelShowsARayThatEndedOtherwiseThanItsOwn)
{
  const int w = 160, h = 120;
  const PixelOrder order(w, h);
  const std::vector<float> depth = OutlineDepths(w, h);
  const std::vector<float> open(depth.size(), 1.0f);
  for (std::int64_t k : { std::int64_t(30), std::int64_t(600), std::int64_t(1200), std::int64_t(4800) })
  {
    const auto plain = PreviewSources(order, k);
    const auto sources = PreviewSources(order, k, depth);
    int mixedBefore = 0;
    for (std::size_t p = 0; p < sources.size(); ++p)
    {
      mixedBefore += (depth[static_cast<std::size_t>(plain[p])] < 1.0f) != (depth[p] < 1.0f);
      if (sources[p] < 0)
      {
        ASSERT_LT(depth[p], 1.0f) << "an open pixel always has the open corner (0, 0) here";
        continue;
      }
      ASSERT_EQ(depth[static_cast<std::size_t>(sources[p])] < 1.0f, depth[p] < 1.0f) << "pixel " << p << " k " << k;
      ASSERT_LT(order.GetPositions()[static_cast<std::size_t>(sources[p])], k);
    }
    EXPECT_GT(mixedBefore, 0) << "the outline must meet preview blocks for the test to mean anything";
    // Where nothing stops a ray the depth-aware preview is the plain one.
    ASSERT_EQ(PreviewSources(order, k, open), plain);
  }
  // A rendered pixel always shows itself, so the final image is unchanged.
  const auto final = PreviewSources(order, order.GetNumberOfPixels(), depth);
  for (std::size_t p = 0; p < final.size(); ++p)
    ASSERT_EQ(final[p], static_cast<std::int64_t>(p));
  EXPECT_THROW(PreviewSources(order, 10, std::vector<float>(5, 1.0f)), std::invalid_argument);
}
