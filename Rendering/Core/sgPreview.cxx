#include "sgPreview.h"

#include "sgParallel.h"

#include <algorithm>
#include <array>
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

namespace
{
/// One level of the pull-push pyramid: node (i, j) sits on node (2i, 2j) of the level below.
struct Level
{
  int Width = 0;
  int Height = 0;
  std::vector<float> Values;        ///< channels per node
  std::vector<unsigned char> Known; ///< 1 where the node has a value
};

/// Rows per thread worth starting a thread for.
std::int64_t RowGrain(int width)
{
  return std::max<std::int64_t>(1, 16384 / std::max(1, width));
}

/// The level above a fine level of `width` x `height` nodes whose node k is known when
/// `known(k)` and then holds `values + k * channels`: a coarse node keeps the value of a known
/// node below it, else averages the known nodes around that place with tent weights 4 (itself),
/// 2 (edge neighbours) and 1 (diagonal ones).
template <typename Known>
Level Pull(int width, int height, const float* values, Known known, int channels, int threads)
{
  Level coarse;
  coarse.Width = (width + 1) / 2;
  coarse.Height = (height + 1) / 2;
  const std::size_t nodes = static_cast<std::size_t>(coarse.Width) * coarse.Height;
  coarse.Values.assign(nodes * channels, 0.0f);
  coarse.Known.assign(nodes, 0);
  ParallelFor(coarse.Height, threads, RowGrain(coarse.Width),
    [&](std::int64_t firstRow, std::int64_t endRow)
    {
      std::vector<float> sum(static_cast<std::size_t>(channels));
      for (int i = static_cast<int>(firstRow); i < endRow; ++i)
        for (int j = 0; j < coarse.Width; ++j)
        {
          const std::size_t node = static_cast<std::size_t>(i) * coarse.Width + j;
          float* out = &coarse.Values[node * channels];
          const std::size_t below = static_cast<std::size_t>(2 * i) * width + 2 * j;
          if (known(below))
          {
            coarse.Known[node] = 1;
            std::copy(values + below * channels, values + (below + 1) * channels, out);
            continue;
          }
          std::fill(sum.begin(), sum.end(), 0.0f);
          float weights = 0.0f;
          for (int y = std::max(0, 2 * i - 1); y <= std::min(height - 1, 2 * i + 1); ++y)
            for (int x = std::max(0, 2 * j - 1); x <= std::min(width - 1, 2 * j + 1); ++x)
            {
              const std::size_t tap = static_cast<std::size_t>(y) * width + x;
              if (!known(tap))
                continue;
              const float h = (y == 2 * i ? 2.0f : 1.0f) * (x == 2 * j ? 2.0f : 1.0f);
              weights += h;
              for (int c = 0; c < channels; ++c)
                sum[c] += h * values[tap * channels + c];
            }
          if (weights > 0.0f)
          {
            coarse.Known[node] = 1;
            for (int c = 0; c < channels; ++c)
              out[c] = sum[c] / weights;
          }
        }
    });
  return coarse;
}

/// Bilinear value of the complete level `coarse` at node (y, x) of the level below it.
void Interpolate(const Level& coarse, int channels, int y, int x, float* out)
{
  const int rows[2] = { y / 2, (y + 1) / 2 }, columns[2] = { x / 2, (x + 1) / 2 };
  const int rowCount = (y % 2 && rows[1] < coarse.Height) ? 2 : 1;
  const int columnCount = (x % 2 && columns[1] < coarse.Width) ? 2 : 1;
  for (int c = 0; c < channels; ++c)
    out[c] = 0.0f;
  for (int r = 0; r < rowCount; ++r)
    for (int k = 0; k < columnCount; ++k)
    {
      const std::size_t node = static_cast<std::size_t>(rows[r]) * coarse.Width + columns[k];
      for (int c = 0; c < channels; ++c)
        out[c] += coarse.Values[node * channels + c];
    }
  const float share = 1.0f / static_cast<float>(rowCount * columnCount);
  for (int c = 0; c < channels; ++c)
    out[c] *= share;
}

/// Calls fill(y, x) for every node of a width x height level, rows spread over threads.
template <typename Fill>
void ForNodes(int width, int height, int threads, Fill fill)
{
  ParallelFor(height, threads, RowGrain(width),
    [&](std::int64_t firstRow, std::int64_t endRow)
    {
      for (int y = static_cast<int>(firstRow); y < endRow; ++y)
        for (int x = 0; x < width; ++x)
          fill(y, x);
    });
}

/// Reconstructs the pixels of class `only` (every pixel when `classes` is null).
void ReconstructClass(int width, int height, int channels, const float* values,
  const unsigned char* rendered, const unsigned char* classes, unsigned char only, float* filled,
  std::vector<unsigned char>& valid, int threads)
{
  auto inClass = [&](std::size_t p) { return !classes || classes[p] == only; };
  std::vector<Level> levels;
  levels.push_back(Pull(
    width, height, values, [&](std::size_t p) { return rendered[p] && inClass(p); }, channels,
    threads));
  while (levels.back().Width > 1 || levels.back().Height > 1)
  {
    const Level& fine = levels.back();
    levels.push_back(Pull(
      fine.Width, fine.Height, fine.Values.data(),
      [&fine](std::size_t k) { return fine.Known[k] != 0; }, channels, threads));
  }
  if (!levels.back().Known[0])
    return; // no rendered pixel of this class yet
  for (std::size_t l = levels.size() - 1; l > 0; --l)
  {
    const Level& coarse = levels[l];
    Level& fine = levels[l - 1];
    ForNodes(fine.Width, fine.Height, threads,
      [&](int y, int x)
      {
        const std::size_t node = static_cast<std::size_t>(y) * fine.Width + x;
        if (!fine.Known[node])
        {
          Interpolate(coarse, channels, y, x, &fine.Values[node * channels]);
          fine.Known[node] = 1;
        }
      });
  }
  ForNodes(width, height, threads,
    [&](int y, int x)
    {
      const std::size_t p = static_cast<std::size_t>(y) * width + x;
      if (!inClass(p))
        return;
      valid[p] = 1;
      if (rendered[p])
        std::copy(values + p * channels, values + (p + 1) * channels, filled + p * channels);
      else
        Interpolate(levels[0], channels, y, x, filled + p * channels);
    });
}
} // namespace

//------------------------------------------------------------------------------
std::vector<unsigned char> Reconstruct(int width, int height, int channels, const float* values,
  const unsigned char* rendered, const unsigned char* classes, float* filled, int threads,
  int classCount)
{
  if (width < 1 || height < 1 || channels < 1)
  {
    throw std::invalid_argument("cannot reconstruct a " + std::to_string(width) + "x" +
      std::to_string(height) + " image of " + std::to_string(channels) + " channels");
  }
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<unsigned char> valid(pixels, 0);
  std::array<bool, 256> present{};
  for (std::size_t p = 0; p < pixels; ++p)
    present[classes ? classes[p] : 0] = true;
  for (int c = 0; c < std::min(classCount, 256); ++c)
    if (present[c])
      ReconstructClass(width, height, channels, values, rendered, classes,
        static_cast<unsigned char>(c), filled, valid, threads);
  return valid;
}

} // namespace sparsegrid
