/**
 * @file sgPreview.h
 * @brief Preview reconstruction from the first rays of the pixel order.
 *
 * After the first k rays of the order, every pixel shows the value of the rendered pixel whose
 * coarse block contains it: the corner (x, y with their low bits cleared) of the finest block
 * level whose corner is already rendered. Rendered pixels show themselves. Every rank knows which
 * rays are rendered from k alone, so a rank fills exactly the pixels whose source is one of its
 * own rays, and the composite of all ranks is the full preview.
 *
 * A pixel may only stand in for pixels whose rays end the same way (RayEnds in sgRayCaster.h): rays
 * that cross the volume, rays that opaque geometry (an outline, a slice) stops inside it, and rays
 * that miss it. A stopped ray holds only the volume in front of the geometry: copied over the
 * background it shows as a dark hole, and a whole ray copied over a front edge hides the edge; a
 * preview block that reaches past the volume's silhouette would smear the volume outwards (and
 * under IceT be cut off at each rank's projected bounds, so previews depended on the rank count).
 * Given every pixel's ray end, a pixel therefore takes the finest rendered corner whose ray ended
 * as its own did, and none if there is no such corner yet (the frame behind shows). The ray ends
 * depend on the camera and the merged depth limits only, so every rank knows them without messages.
 *
 * Block previews (above) show a rendered pixel over the block to its lower right, which shifts the
 * picture by half a block. Previews interpolate instead (Reconstruct): a pull-push pyramid whose
 * nodes sit on the pixels x, y multiples of 2^l, so that on the lattice of the first 4^k rays it is
 * bilinear interpolation of the rendered rays, and on any other set of rendered pixels a smooth
 * fill that keeps every rendered pixel exact. Pixels of each ray end are filled from rendered
 * pixels of the same ray end only.
 * See docs/METHOD.md (Previews from the first rays).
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

/// As above, where a pixel only takes a corner whose ray ended as its own: `rayEnds` holds one
/// RayEnd per flat pixel.
/// @throws std::invalid_argument for rendered outside [0, pixels] or ray ends of another size.
std::vector<std::int64_t> PreviewSources(
  const PixelOrder& order, std::int64_t rendered, const std::vector<unsigned char>& rayEnds);

/// Fills the pixels of a width x height image that are not rendered from those that are, by
/// pull-push. `values` holds `channels` floats per flat pixel, read only where `rendered` is
/// non-zero; `classes` (one per flat pixel, or null for a single class 0) restricts each pixel to
/// rendered pixels of its own class, and pixels of classes from `classCount` on are left alone.
/// Writes `channels` floats per pixel to `filled` (rendered pixels unchanged) and returns per
/// flat pixel 1 where a value was written, 0 where none was (its class has no rendered pixel, or
/// is left alone). `threads` (0: one per core) share the rows; the result is the same bits for
/// any thread count.
/// @throws std::invalid_argument for sizes or channel counts below 1.
std::vector<unsigned char> Reconstruct(int width, int height, int channels, const float* values,
  const unsigned char* rendered, const unsigned char* classes, float* filled, int threads = 1,
  int classCount = 256);

} // namespace sparsegrid

#endif
