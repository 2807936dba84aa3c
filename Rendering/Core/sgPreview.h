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

} // namespace sparsegrid

#endif
