/**
 * @file sgPreview.h
 * @brief Preview reconstruction from the first rays of the pixel order (SPEC §3).
 *
 * After the first k rays of the order, every pixel shows the value of the rendered pixel whose
 * coarse block contains it: the corner (x, y with their low bits cleared) of the finest block
 * level whose corner is already rendered. Rendered pixels show themselves. Every rank knows which
 * rays are rendered from k alone, so a rank fills exactly the pixels whose source is one of its
 * own rays, and the composite of all ranks is the full preview.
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

} // namespace sparsegrid

#endif
