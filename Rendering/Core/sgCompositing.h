/**
 * @file sgCompositing.h
 * @brief From rendered rays to the displayed frame (VTK-free): the pixel stream the ranks
 * exchange, the merge of the ranks' geometry, and the two ways the mapper composites its pixels.
 *
 * - The stream: every rank sends (flat pixel, premultiplied RGBA8) of its new rays, 8 bytes a
 *   pixel; the receiver writes them into one premultiplied RGBA8 image.
 * - Gathered compositing (one process draws the whole image): every displayed pixel, rendered or
 *   or filled for the preview, is blended over the frame already drawn.
 * - Local compositing (a depth compositor such as IceT merges the ranks' frames): a rank draws
 *   only the pixels whose source is one of its own rays, blended over the nearest geometry of all
 *   ranks (or the compositor's background), opaque and at depth 0, so that the composite equals a
 *   one-rank image bit for bit. The ranks' geometry is merged as packed fragments, (depth bits,
 *   RGBA8) in one 64-bit word: the smallest word is the nearest fragment, whatever the reduction
 *   order.
 */
#ifndef sgCompositing_h
#define sgCompositing_h

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace sparsegrid
{

/// A channel in [0, 1] (clamped) as 0..255, rounded to nearest.
unsigned char Quantize(float value);

/// RGBA in [0, 1] as 8 bits a channel, red in the low byte.
std::uint32_t PackRGBA8(const float* rgba);

/// A fragment as (depth bits << 32 | RGBA8): for depths in [0, 1], the smaller word is nearer.
std::uint64_t PackFragment(float depth, const float* rgba);

/// The new pixels of a pass as (flat pixel, RGBA8 bits) pairs: `rgba` holds 4 floats per pixel.
std::vector<std::int32_t> PackPixels(
  const std::int64_t* pixels, std::int64_t count, const float* rgba);

/// Writes the RGBA8 of each pair into `image` (4 bytes per flat pixel).
void UnpackPixels(
  const std::int32_t* pairs, std::size_t pairCount, std::vector<unsigned char>& image);

/// A distinct colour per rank for the colour-by-rank view.
std::array<double, 3> RankColor(int rank);

/// A rank's geometry (window depth and RGBA per pixel) as fragments, and their hash, so that
/// unchanged frames need no new merge.
struct PackedFrame
{
  std::vector<std::uint64_t> Fragments;
  std::uint64_t Hash;
};
PackedFrame PackFrame(const std::vector<float>& depth, const std::vector<float>& rgba);

/// The depth of every merged fragment.
std::vector<float> FragmentDepths(const std::vector<std::uint64_t>& fragments);

/// What the compositing of one frame needs.
struct CompositeInput
{
  const std::vector<std::int64_t>* Sources; ///< per flat pixel: the pixel it shows, or -1
  const std::vector<unsigned char>* Image;  ///< premultiplied RGBA8 per flat pixel
  /// The rank that rendered a flat pixel; needed by colour-by-rank and local compositing.
  std::function<int(std::int64_t)> OwnerOf;
  bool ColorByRank = false;
};

/// Gathered compositing: blends the displayed pixels over `frame` (RGBA floats per pixel) and
/// returns the straight RGBA8 shown at each pixel (0 where nothing is shown).
std::vector<unsigned char> CompositeGathered(
  const CompositeInput& input, std::vector<float>& frame);

/// Local compositing for `rank`: its displayed pixels over the merged geometry (`merged`, drawn
/// where `depthLimit` < 1) or over `background` (RGB), opaque in `frame`, at depth 0 in `zbuffer`.
/// Transparent pixels are left to the compositor. Returns the straight RGBA8 of the pixels drawn.
std::vector<unsigned char> CompositeLocal(const CompositeInput& input, int rank,
  const std::vector<std::uint64_t>& merged, const std::vector<float>& depthLimit,
  const std::array<double, 3>& background, std::vector<float>& frame, std::vector<float>& zbuffer);

} // namespace sparsegrid

#endif
