// The compositing unit against straightforward references written here, and the invariant the
// local mode exists for: the depth composite of every rank's local frame equals the gathered
// frame over the merged geometry.
#include "sgCompositing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace sparsegrid;

namespace
{
std::vector<float> RandomColors(std::size_t pixels, std::mt19937& random)
{
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> rgba(4 * pixels);
  for (float& v : rgba)
    v = unit(random);
  return rgba;
}

/// Premultiplied RGBA8 of random straight colours, a quarter of them fully transparent.
std::vector<unsigned char> RandomImage(std::size_t pixels, std::mt19937& random)
{
  std::vector<unsigned char> image(4 * pixels);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const int alpha = random() % 4 == 0 ? 0 : static_cast<int>(random() % 256);
    for (int k = 0; k < 3; ++k)
      image[4 * p + k] = static_cast<unsigned char>(alpha * (random() % 256) / 255);
    image[4 * p + 3] = static_cast<unsigned char>(alpha);
  }
  return image;
}
} // namespace

TEST(Compositing, QuantizeRoundsAndClamps)
{
  EXPECT_EQ(Quantize(-0.5f), 0);
  EXPECT_EQ(Quantize(0.0f), 0);
  EXPECT_EQ(Quantize(0.5f / 255.0f), 1); // halves round away from zero
  EXPECT_EQ(Quantize(0.49f / 255.0f), 0);
  EXPECT_EQ(Quantize(1.0f), 255);
  EXPECT_EQ(Quantize(7.0f), 255);
  const float rgba[4] = { 1.0f, 0.0f, 128.0f / 255.0f, 2.0f / 255.0f };
  EXPECT_EQ(PackRGBA8(rgba), 0xff | (0x00u << 8) | (0x80u << 16) | (0x02u << 24));
}

TEST(Compositing, NearerFragmentsAreSmallerWords)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<float> depth(0.0f, 1.0f);
  const float a[4] = { 1, 1, 1, 1 }, b[4] = { 0, 0, 0, 0 };
  for (int k = 0; k < 1000; ++k)
  {
    const float near = depth(random), far = std::nextafter(near, 2.0f);
    EXPECT_LT(PackFragment(near, a), PackFragment(far, b));
  }
  const std::vector<std::uint64_t> fragments = { PackFragment(0.25f, a), PackFragment(1.0f, b) };
  EXPECT_EQ(FragmentDepths(fragments), (std::vector<float>{ 0.25f, 1.0f }));
}

TEST(Compositing, PixelStreamRoundTrips)
{
  std::mt19937 random(3);
  const std::vector<std::int64_t> pixels = { 5, 0, 11, 7 };
  const std::vector<float> rgba = RandomColors(pixels.size(), random);
  const std::vector<std::int32_t> pairs = PackPixels(pixels.data(), 4, rgba.data());
  ASSERT_EQ(pairs.size(), 8u);
  std::vector<unsigned char> image(4 * 12, 0);
  UnpackPixels(pairs.data(), 4, image);
  for (std::size_t k = 0; k < pixels.size(); ++k)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(image[4 * pixels[k] + c], Quantize(rgba[4 * k + c]));
  EXPECT_EQ(image[4 * 1 + 3], 0); // untouched
}

TEST(Compositing, GatheredBlendsStraightColourOverTheFrame)
{
  std::mt19937 random(11);
  const std::size_t pixels = 500;
  const std::vector<unsigned char> image = RandomImage(pixels, random);
  std::vector<std::int64_t> sources(pixels);
  for (std::size_t p = 0; p < pixels; ++p)
    sources[p] = random() % 5 == 0 ? -1 : static_cast<std::int64_t>(random() % pixels);
  std::vector<float> frame = RandomColors(pixels, random);
  const std::vector<float> before = frame;
  CompositeInput input;
  input.Sources = &sources;
  input.Image = &image;
  const std::vector<unsigned char> shown = CompositeGathered(input, frame);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    float out[4] = { 0, 0, 0, 0 };
    if (sources[p] >= 0)
    {
      const unsigned char* c = &image[4 * sources[p]];
      out[3] = c[3] / 255.0f;
      for (int k = 0; k < 3 && out[3] > 0.0f; ++k)
        out[k] = std::min(1.0f, c[k] / 255.0f / out[3]);
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_FLOAT_EQ(frame[4 * p + k], out[3] * out[k] + (1 - out[3]) * before[4 * p + k]);
    EXPECT_FLOAT_EQ(frame[4 * p + 3], out[3] + (1 - out[3]) * before[4 * p + 3]);
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(shown[4 * p + k], sources[p] < 0 ? 0 : Quantize(out[k]));
  }
}

TEST(Compositing, LocalFramesCompositeToTheGatheredFrame)
{
  std::mt19937 random(5);
  const std::size_t pixels = 400;
  const int ranks = 3;
  const std::vector<unsigned char> image = RandomImage(pixels, random);
  std::vector<std::int64_t> sources(pixels), owners(pixels);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    sources[p] = random() % 6 == 0 ? -1 : static_cast<std::int64_t>(random() % pixels);
    owners[p] = random() % ranks;
  }
  // Each rank's own geometry (no depth ties between ranks: a compositor breaks them its own way);
  // the merge keeps the nearest fragment of all ranks.
  std::vector<std::vector<float>> depth(ranks), colors(ranks);
  std::vector<std::uint64_t> merged(pixels, ~0ull);
  for (int r = 0; r < ranks; ++r)
  {
    depth[r].resize(pixels);
    for (float& z : depth[r])
      z = random() % 3 == 0 ? 1.0f
                            : static_cast<float>((random() % 1000) * ranks + r) / (1000.0f * ranks);
    colors[r] = RandomColors(pixels, random);
    for (float& c : colors[r])
      c = Quantize(c) / 255.0f; // as a frame buffer holds it
    const PackedFrame packed = PackFrame(depth[r], colors[r]);
    for (std::size_t p = 0; p < pixels; ++p)
      merged[p] = std::min(merged[p], packed.Fragments[p]);
  }
  const std::vector<float> mergedDepth = FragmentDepths(merged);
  const std::array<double, 3> background = { 0.1, 0.2, 0.3 };
  CompositeInput input;
  input.Sources = &sources;
  input.Image = &image;
  input.OwnerOf = [&](std::int64_t pixel) { return static_cast<int>(owners[pixel]); };

  // Reference: one frame holding the nearest geometry (or the background), everything blended.
  std::vector<float> reference(4 * pixels);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    for (int k = 0; k < 3; ++k)
      reference[4 * p + k] = mergedDepth[p] < 1.0f
        ? static_cast<float>((merged[p] >> (8 * k)) & 0xff) / 255.0f
        : Quantize(static_cast<float>(background[k])) / 255.0f;
    reference[4 * p + 3] = 1.0f;
  }
  CompositeGathered(input, reference);

  // Depth composite of the local frames: nearest wins, the compositor's background elsewhere.
  std::vector<float> composite(4 * pixels), nearest(pixels, 2.0f);
  for (int r = 0; r < ranks; ++r)
  {
    // A rank holds only the rays it rendered.
    std::vector<unsigned char> own(image.size(), 0);
    for (std::size_t p = 0; p < pixels; ++p)
      if (owners[p] == r)
        std::copy_n(&image[4 * p], 4, &own[4 * p]);
    CompositeInput local = input;
    local.Image = &own;
    std::vector<float> frame = colors[r], zbuffer = depth[r];
    CompositeLocal(local, r, merged, mergedDepth, background, frame, zbuffer);
    for (std::size_t p = 0; p < pixels; ++p)
    {
      if (zbuffer[p] < nearest[p] && zbuffer[p] < 1.0f)
      {
        nearest[p] = zbuffer[p];
        std::copy_n(&frame[4 * p], 4, &composite[4 * p]);
      }
    }
  }
  for (std::size_t p = 0; p < pixels; ++p)
  {
    if (nearest[p] > 1.0f) // no rank drew anything: the compositor's background
      for (int k = 0; k < 3; ++k)
        composite[4 * p + k] = Quantize(static_cast<float>(background[k])) / 255.0f;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(composite[4 * p + k], reference[4 * p + k], 1e-6f) << "pixel " << p;
  }
}
