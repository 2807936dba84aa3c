/**
 * @file sgPixelOrder.h
 * @brief The total, progressive pixel order of an image.
 *
 * For a 2^m x 2^m image every pixel has a quadtree path d_1 ... d_m (d_1 coarsest), each digit
 * taken from the 2x2 pattern
 *
 *     digit(bx, by):   by = 0:  0  2
 *                      by = 1:  3  1
 *
 * (the Bayer dither pattern: the second pixel of a 2x2 block is the opposite corner). The order
 * index is the path with its digits transposed so that the coarsest runs fastest:
 * index = sum_k d_k 4^(k-1). The first 4^k indices are then exactly the pixels of the coarse
 * 2^k x 2^k grid (x and y multiples of 2^(m-k)). Any other size uses the smallest enclosing power
 * of two, drops the pixels outside the image and renumbers the rest keeping their order.
 *
 * Pixels are identified by their flat index y * width + x. Single pixels and positions are computed
 * in O(m) without the list (so a rank finds its own rays in time proportional to their number);
 * the whole list is built in O(pixels) the first time it is asked for.
 * See docs/METHOD.md (Pixel order).
 */
#ifndef sgPixelOrder_h
#define sgPixelOrder_h

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace sparsegrid
{

class PixelOrder
{
public:
  /// The order of a width x height image (O(m) set-up; the list is built on first use).
  /// @throws std::invalid_argument unless 1 <= width, height <= 2^20 and width * height <= 2^31.
  PixelOrder(int width, int height);

  /// The order of a size, built once per size and shared (thread-safe).
  static std::shared_ptr<const PixelOrder> Get(int width, int height);

  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }
  std::int64_t GetNumberOfPixels() const
  {
    return static_cast<std::int64_t>(this->Width) * this->Height;
  }
  /// m: the enclosing square is 2^m x 2^m.
  int GetExponent() const { return this->Exponent; }

  /// Flat pixel indices in render order, built in O(pixels) on first use (thread-safe).
  const std::vector<std::int64_t>& GetOrder() const;
  /// Render position of every flat pixel index (the inverse permutation), built with GetOrder().
  const std::vector<std::int64_t>& GetPositions() const;

  /// The flat pixel rendered at `position`, computed in O(m) without the list.
  std::int64_t PixelAt(std::int64_t position) const;

  /// The flat pixels at positions [first, first + count), O(m + count) without the list.
  void PixelsAt(std::int64_t first, std::int64_t count, std::int64_t* pixels) const;

  /// Index of (x, y) in the order of the enclosing 2^m square, O(m).
  static std::uint64_t SquareIndex(std::uint32_t x, std::uint32_t y, int exponent);

  /// Render position of pixel (x, y) in the cropped order, computed in O(m) without the list.
  std::int64_t PositionOf(int x, int y) const;

  /// Position in the enclosing square's order of the pixel rendered at `position`; the pixels
  /// rendered before it are exactly the in-image pixels of smaller square index.
  std::uint64_t SquareIndexAt(std::int64_t position) const;

private:
  void BuildList() const;

  int Width;
  int Height;
  int Exponent;
  /// Completions[b][cu][cv]: in-image ways to choose the bits b.. of (u, v) given the comparison
  /// states (0 <, 1 =, 2 >) of the lower bits against width and height.
  std::vector<std::array<std::array<std::int64_t, 3>, 3>> Completions;
  mutable std::once_flag Built;
  mutable std::vector<std::int64_t> Order;
  mutable std::vector<std::int64_t> Positions;
};

} // namespace sparsegrid

#endif
