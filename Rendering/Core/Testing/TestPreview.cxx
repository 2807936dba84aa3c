#include "TestSizes.h"
#include "sgPixelOrder.h"
#include "sgPreview.h"
#include "sgRayCaster.h"
#include "sgRayDistribution.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace sparsegrid;

namespace
{
/// Straightforward preview: the rendered set is the first k positions; a pixel shows the nearest
/// rendered corner of the dyadic blocks that contain it, trying blocks from the smallest up, whose
/// ray (where ray ends are given) ended as the pixel's.
std::vector<std::int64_t> ReferenceSources(
  int w, int h, std::int64_t k, const std::vector<unsigned char>& ends = {})
{
  const PixelOrder order(w, h);
  std::vector<std::int64_t> sources(static_cast<std::size_t>(w) * h, -1);
  auto rendered = [&](int x, int y)
  { return order.GetPositions()[static_cast<std::size_t>(y) * w + x] < k; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int s = 0; s <= order.GetExponent(); ++s)
      {
        const int cx = (x >> s) << s, cy = (y >> s) << s;
        const bool sameEnd = ends.empty() ||
          ends[static_cast<std::size_t>(cy) * w + cx] == ends[static_cast<std::size_t>(y) * w + x];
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
      {
        ASSERT_EQ(source, p);
      }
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
/// Ray ends of a w x h image: the volume's silhouette is the middle of the image (rays outside miss
/// it), an outline stops the rays on two lines (one horizontal, one diagonal, crossing), the rest
/// cross the volume.
std::vector<unsigned char> OutlineEnds(int w, int h)
{
  std::vector<unsigned char> ends(static_cast<std::size_t>(w) * h, RayCrossesVolume);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (x < w / 5 || x >= w - w / 5 || y < h / 6)
        ends[static_cast<std::size_t>(y) * w + x] = RayMissesVolume;
  for (int x = w / 5; x < w - w / 5; ++x)
  {
    ends[static_cast<std::size_t>(h / 3) * w + x] = RayStoppedInVolume;
    const int y = h - 1 - x * h / w;
    ends[static_cast<std::size_t>(y) * w + x] = RayStoppedInVolume;
  }
  return ends;
}
} // namespace

TEST(Preview, WithRayEndsEqualsTheStraightforwardReconstruction)
{
  for (auto [w, h] : TestSizes())
  {
    const PixelOrder order(w, h);
    const std::vector<unsigned char> ends = OutlineEnds(w, h);
    const std::int64_t pixels = order.GetNumberOfPixels();
    for (std::int64_t k :
      { std::int64_t(1), std::int64_t(5), pixels / 64, pixels / 16, pixels / 3, pixels })
    {
      if (k < 1 || k > pixels)
        continue;
      ASSERT_EQ(PreviewSources(order, k, ends), ReferenceSources(w, h, k, ends))
        << w << "x" << h << " k " << k;
    }
  }
}

TEST(Preview, NoPixelShowsARayThatEndedOtherwiseThanItsOwn)
{
  const int w = 160, h = 120;
  const PixelOrder order(w, h);
  const std::vector<unsigned char> ends = OutlineEnds(w, h);
  const std::vector<unsigned char> open(ends.size(), RayCrossesVolume);
  for (std::int64_t k :
    { std::int64_t(30), std::int64_t(600), std::int64_t(1200), std::int64_t(4800) })
  {
    const auto plain = PreviewSources(order, k);
    const auto sources = PreviewSources(order, k, ends);
    int mixedBefore = 0;
    for (std::size_t p = 0; p < sources.size(); ++p)
    {
      mixedBefore += ends[static_cast<std::size_t>(plain[p])] != ends[p];
      if (sources[p] < 0)
        continue;
      ASSERT_EQ(ends[static_cast<std::size_t>(sources[p])], ends[p]) << "pixel " << p << " k " << k;
      ASSERT_LT(order.GetPositions()[static_cast<std::size_t>(sources[p])], k);
    }
    EXPECT_GT(mixedBefore, 0)
      << "the outline and silhouette must meet preview blocks for the test to mean anything";
    // Where every ray ends alike the preview is the plain one.
    ASSERT_EQ(PreviewSources(order, k, open), plain);
  }
  // A rendered pixel always shows itself, so the final image is unchanged.
  const auto final = PreviewSources(order, order.GetNumberOfPixels(), ends);
  for (std::size_t p = 0; p < final.size(); ++p)
    ASSERT_EQ(final[p], static_cast<std::int64_t>(p));
  EXPECT_THROW(PreviewSources(order, 10, std::vector<unsigned char>(5, 0)), std::invalid_argument);
}

TEST(Preview, RayEndsOfABoxSeenFromAbove)
{
  // Orthographic, looking down -z: the 64 x 64 image spans [-2, 2]^2, window depth 0 at z = 3 and
  // 1 at z = -3, so the box [-1, 1]^3 lies between depths 1/3 and 2/3 over the image's middle.
  RayCamera camera;
  camera.ViewProjection = { 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, -1.0 / 3.0, 0, 0, 0, 0, 1 };
  camera.Width = camera.Height = 64;
  const Bounds box = { -1, 1, -1, 1, -1, 1 };
  const auto inside = [](int x, int y) { return x >= 16 && x < 48 && y >= 16 && y < 48; };
  const auto open = RayEnds(camera, box, nullptr);
  std::vector<float> depth(64 * 64, 1.0f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
    {
      ASSERT_EQ(open[y * 64 + x], inside(x, y) ? RayCrossesVolume : RayMissesVolume)
        << x << "," << y;
      // Geometry in front of the box in the left third, inside it in the middle, behind on the
      // right.
      depth[y * 64 + x] = x < 24 ? 0.25f : (x < 40 ? 0.5f : 0.9f);
    }
  const auto stopped = RayEnds(camera, box, depth.data(), nullptr, 3); // threads share the rows
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
    {
      const unsigned char expected = !inside(x, y) || x < 24
        ? RayMissesVolume
        : (x < 40 ? RayStoppedInVolume : RayCrossesVolume);
      ASSERT_EQ(stopped[y * 64 + x], expected) << x << "," << y;
    }
  camera.ViewProjection.fill(0.0);
  EXPECT_THROW(RayEnds(camera, box, nullptr), std::invalid_argument);
}

TEST(Preview, ReconstructionDoesNotDependOnTheThreadCount)
{
  // A size whose levels are odd and even, a sparse random mask and three classes: the rows of
  // every level are split differently over 1, 2, 3 and 7 threads, the bits must not change.
  const int w = 333, h = 217;
  std::vector<float> values(4 * static_cast<std::size_t>(w) * h);
  std::vector<unsigned char> rendered(static_cast<std::size_t>(w) * h), classes(rendered.size());
  std::uint32_t state = 12345;
  auto next = [&state] { return state = state * 1664525u + 1013904223u; };
  for (std::size_t p = 0; p < rendered.size(); ++p)
  {
    rendered[p] = next() % 23 == 0;
    classes[p] = static_cast<unsigned char>((p % w) / 120);
    for (int c = 0; c < 4; ++c)
      values[4 * p + c] = static_cast<float>(next() % 1000) / 999.0f;
  }
  std::vector<float> one(values.size()), many(values.size());
  const auto valid =
    Reconstruct(w, h, 4, values.data(), rendered.data(), classes.data(), one.data(), 1);
  for (int threads : { 2, 3, 7 })
  {
    std::fill(many.begin(), many.end(), 0.0f);
    EXPECT_EQ(
      Reconstruct(w, h, 4, values.data(), rendered.data(), classes.data(), many.data(), threads),
      valid);
    EXPECT_EQ(std::memcmp(one.data(), many.data(), 4 * one.size()), 0) << threads;
  }
  // Classes from classCount on are left alone; the others are filled exactly as before.
  std::fill(many.begin(), many.end(), 0.0f);
  const auto two =
    Reconstruct(w, h, 4, values.data(), rendered.data(), classes.data(), many.data(), 2, 2);
  for (std::size_t p = 0; p < rendered.size(); ++p)
  {
    ASSERT_EQ(two[p], classes[p] < 2 ? valid[p] : 0) << p;
    if (classes[p] < 2)
    {
      ASSERT_EQ(std::memcmp(&one[4 * p], &many[4 * p], 16), 0) << p;
    }
  }
  EXPECT_THROW(Reconstruct(0, h, 4, values.data(), rendered.data(), nullptr, one.data()),
    std::invalid_argument);
}
