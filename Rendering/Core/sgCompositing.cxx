#include "sgCompositing.h"

#include "sgHash.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace sparsegrid
{

namespace
{
/// The straight RGBA shown for a pixel whose source ray left `premultiplied` (RGBA8).
std::array<float, 4> ShownColor(const CompositeInput& input, std::int64_t source)
{
  const unsigned char* c = &(*input.Image)[4 * static_cast<std::size_t>(source)];
  const float a = c[3] / 255.0f;
  if (input.ColorByRank)
  {
    const auto rc = RankColor(input.OwnerOf(source));
    const float shade = 0.35f + 0.65f * a;
    return { static_cast<float>(rc[0]) * shade, static_cast<float>(rc[1]) * shade,
      static_cast<float>(rc[2]) * shade, 1.0f };
  }
  if (!(a > 0.0f))
    return { 0.0f, 0.0f, 0.0f, 0.0f };
  return { std::min(1.0f, c[0] / 255.0f / a), std::min(1.0f, c[1] / 255.0f / a),
    std::min(1.0f, c[2] / 255.0f / a), a };
}

void StoreShown(const std::array<float, 4>& color, unsigned char* shown)
{
  for (int k = 0; k < 4; ++k)
    shown[k] = Quantize(color[k]);
}
} // namespace

//------------------------------------------------------------------------------
unsigned char Quantize(float value)
{
  return static_cast<unsigned char>(std::lround(std::min(1.0f, std::max(0.0f, value)) * 255.0f));
}

//------------------------------------------------------------------------------
std::uint32_t PackRGBA8(const float* rgba)
{
  std::uint32_t color = 0;
  for (int c = 0; c < 4; ++c)
    color |= static_cast<std::uint32_t>(Quantize(rgba[c])) << (8 * c);
  return color;
}

//------------------------------------------------------------------------------
std::uint64_t PackFragment(float depth, const float* rgba)
{
  std::uint32_t bits;
  std::memcpy(&bits, &depth, 4);
  return (static_cast<std::uint64_t>(bits) << 32) | PackRGBA8(rgba);
}

//------------------------------------------------------------------------------
std::vector<std::int32_t> PackPixels(
  const std::int64_t* pixels, std::int64_t count, const float* rgba)
{
  std::vector<std::int32_t> pairs(2 * static_cast<std::size_t>(count));
  for (std::int64_t k = 0; k < count; ++k)
  {
    const std::uint32_t color = PackRGBA8(rgba + 4 * k);
    pairs[2 * k] = static_cast<std::int32_t>(pixels[k]);
    std::memcpy(&pairs[2 * k + 1], &color, 4);
  }
  return pairs;
}

//------------------------------------------------------------------------------
void UnpackPixels(
  const std::int32_t* pairs, std::size_t pairCount, std::vector<unsigned char>& image)
{
  for (std::size_t k = 0; k < pairCount; ++k)
    std::memcpy(&image[4 * static_cast<std::size_t>(pairs[2 * k])], &pairs[2 * k + 1], 4);
}

//------------------------------------------------------------------------------
std::array<double, 3> RankColor(int rank)
{
  // Golden-ratio steps around the hue circle: neighbouring ranks get distant hues.
  const double hue = std::fmod(rank * 0.6180339887498949, 1.0) * 6.0;
  const int sector = static_cast<int>(hue);
  const double f = hue - sector;
  const double v = 1.0, s = 0.75, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector % 6)
  {
    case 0:
      return { v, t, p };
    case 1:
      return { q, v, p };
    case 2:
      return { p, v, t };
    case 3:
      return { p, q, v };
    case 4:
      return { t, p, v };
    default:
      return { v, p, q };
  }
}

//------------------------------------------------------------------------------
PackedFrame PackFrame(const std::vector<float>& depth, const std::vector<float>& rgba)
{
  PackedFrame packed{ std::vector<std::uint64_t>(depth.size()), HashStart };
  for (std::size_t p = 0; p < depth.size(); ++p)
  {
    packed.Fragments[p] = PackFragment(depth[p], &rgba[4 * p]);
    packed.Hash = HashWord(packed.Hash, packed.Fragments[p]);
  }
  return packed;
}

//------------------------------------------------------------------------------
std::vector<float> FragmentDepths(const std::vector<std::uint64_t>& fragments)
{
  std::vector<float> depths(fragments.size());
  for (std::size_t p = 0; p < fragments.size(); ++p)
  {
    const std::uint32_t bits = static_cast<std::uint32_t>(fragments[p] >> 32);
    std::memcpy(&depths[p], &bits, 4);
  }
  return depths;
}

//------------------------------------------------------------------------------
std::vector<unsigned char> CompositeGathered(const CompositeInput& input, std::vector<float>& frame)
{
  const std::vector<std::int64_t>& sources = *input.Sources;
  std::vector<unsigned char> shown(4 * sources.size(), 0);
  for (std::size_t p = 0; p < sources.size(); ++p)
  {
    if (sources[p] < 0)
      continue;
    const std::array<float, 4> out = ShownColor(input, sources[p]);
    StoreShown(out, &shown[4 * p]);
    float* f = &frame[4 * p];
    for (int k = 0; k < 3; ++k)
      f[k] = out[3] * out[k] + (1.0f - out[3]) * f[k];
    f[3] = out[3] + (1.0f - out[3]) * f[3];
  }
  return shown;
}

//------------------------------------------------------------------------------
std::vector<unsigned char> CompositeLocal(const CompositeInput& input, int rank,
  const std::vector<std::uint64_t>& merged, const std::vector<float>& depthLimit,
  const std::array<double, 3>& background, std::vector<float>& frame, std::vector<float>& zbuffer)
{
  const std::vector<std::int64_t>& sources = *input.Sources;
  std::vector<unsigned char> shown(4 * sources.size(), 0);
  float behind[3]; // as a frame buffer holds the background: the same on every rank
  for (int k = 0; k < 3; ++k)
    behind[k] = Quantize(static_cast<float>(background[k])) / 255.0f;
  for (std::size_t p = 0; p < sources.size(); ++p)
  {
    if (sources[p] < 0 || input.OwnerOf(sources[p]) != rank)
      continue;
    const std::array<float, 4> out = ShownColor(input, sources[p]);
    StoreShown(out, &shown[4 * p]);
    if (out[3] <= 0.0f)
      continue; // identical on every rank: left to the compositor
    float under[3];
    for (int k = 0; k < 3; ++k)
      under[k] = depthLimit[p] < 1.0f ? static_cast<float>((merged[p] >> (8 * k)) & 0xff) / 255.0f
                                      : behind[k];
    float* f = &frame[4 * p];
    for (int k = 0; k < 3; ++k)
      f[k] = out[3] * out[k] + (1.0f - out[3]) * under[k];
    f[3] = 1.0f;
    zbuffer[p] = 0.0f;
  }
  return shown;
}

} // namespace sparsegrid
