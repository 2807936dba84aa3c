#include "sgPreview.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace sparsegrid
{

namespace
{
/// Every pixel's finest rendered corner that `accepts(pixel, corner)`, or -1.
template <typename Accepts>
std::vector<std::int64_t> Sources(const PixelOrder& order, std::int64_t rendered, Accepts accepts)
{
  const std::int64_t pixels = order.GetNumberOfPixels();
  if (rendered < 0 || rendered > pixels)
  {
    throw std::invalid_argument("rendered ray count " + std::to_string(rendered) +
      " is outside [0, " + std::to_string(pixels) + "]");
  }
  std::vector<std::int64_t> sources(static_cast<std::size_t>(pixels), -1);
  if (rendered == 0)
  {
    return sources;
  }
  // In-image pixels of square index below `limit` are exactly the rendered ones.
  const std::uint64_t limit =
    rendered == pixels ? std::numeric_limits<std::uint64_t>::max() : order.SquareIndexAt(rendered);
  const int m = order.GetExponent();
  const int width = order.GetWidth();
  for (std::int64_t p = 0; p < pixels; ++p)
  {
    const auto x = static_cast<std::uint32_t>(p % width);
    const auto y = static_cast<std::uint32_t>(p / width);
    const std::uint64_t index = PixelOrder::SquareIndex(x, y, m);
    // The level-j corner of p has square index index mod 4^j; take the finest rendered one.
    for (int j = m; j >= 0; --j)
    {
      const std::uint64_t corner = index & ((std::uint64_t(1) << (2 * j)) - 1);
      if (corner < limit)
      {
        const std::uint32_t keep = ~((std::uint32_t(1) << (m - j)) - 1);
        const std::int64_t source =
          static_cast<std::int64_t>(y & keep) * width + static_cast<std::int64_t>(x & keep);
        if (accepts(p, source))
        {
          sources[static_cast<std::size_t>(p)] = source;
          break;
        }
      }
    }
  }
  return sources;
}
} // namespace

//------------------------------------------------------------------------------
std::vector<std::int64_t> PreviewSources(const PixelOrder& order, std::int64_t rendered)
{
  return Sources(order, rendered, [](std::int64_t, std::int64_t) { return true; });
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> PreviewSources(
  const PixelOrder& order, std::int64_t rendered, const std::vector<unsigned char>& rayEnds)
{
  if (static_cast<std::int64_t>(rayEnds.size()) != order.GetNumberOfPixels())
  {
    throw std::invalid_argument("ray ends for " + std::to_string(rayEnds.size()) +
      " pixels, the image has " + std::to_string(order.GetNumberOfPixels()));
  }
  return Sources(order, rendered,
    [&rayEnds](std::int64_t pixel, std::int64_t corner) {
      return rayEnds[static_cast<std::size_t>(pixel)] == rayEnds[static_cast<std::size_t>(corner)];
    });
}

} // namespace sparsegrid
