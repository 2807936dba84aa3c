/**
 * @file sgPreview.h
 * @brief Preview reconstruction from the first rays of the pixel order (SPEC §3).
 *
 * After the first k rays of the order, every pixel shows the value of the rendered pixel whose
 * coarse block contains it: the corner (x, y with their low bits cleared) of the finest block
 * level whose corner is already rendered. Rendered pixels show themselves. Every rank knows which
 * rays are rendered from k alone, so a rank fills exactly the pixels whose source is one of its
 * own rays, and the composite of all ranks is the full preview.
 *
 * With opaque geometry in the scene (an outline, a slice) a ray stops at the geometry's depth, so a
 * rendered pixel on the geometry holds only the volume in front of it, over the geometry, while a
 * pixel beside it holds the whole ray. Neither may stand in for the other: a truncated ray over the
 * background shows as a dark hole, a whole ray over a front edge hides the edge. Given the depth
 * limit of every pixel, a pixel therefore takes the finest rendered corner whose ray ended the same
 * way (both at the far plane, depth 1, or both on geometry), and none if there is no such corner
 * (the frame behind shows: the geometry itself). The depth limits are the same on every rank, so
 * the ranks still agree without messages.
 */
#ifndef sgPreview_h
#define sgPreview_h

#include "sgPixelOrder.h"

#include <cstdint>
#include <vector>

namespace sparsegrid
{

/// For every flat pixel, the flat pixel whose value it shows after the first `rendered` rays of
/// `order`, or -1 while nothing is rendered.
/// @throws std::invalid_argument for rendered outside [0, pixels].
std::vector<std::int64_t> PreviewSources(const PixelOrder& order, std::int64_t rendered);

/// As above, where a pixel only takes a corner whose ray ended as its own does; `depthLimit` holds
/// one value per flat pixel (1 where nothing stops the ray).
/// @throws std::invalid_argument for rendered outside [0, pixels] or a depth limit of another size.
std::vector<std::int64_t> PreviewSources(
  const PixelOrder& order, std::int64_t rendered, const std::vector<float>& depthLimit);

} // namespace sparsegrid

#endif
