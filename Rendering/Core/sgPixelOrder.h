/**
 * @file sgPixelOrder.h
 * @brief The total, progressive pixel order of an image (SPEC §3).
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
 * Pixels are identified by their flat index y * width + x.
 */
#ifndef sgPixelOrder_h
#define sgPixelOrder_h

#include <cstdint>
#include <memory>
#include <vector>

namespace sparsegrid
{

class PixelOrder
{
public:
  /// The order of a width x height image, built in O(pixels).
  /// @throws std::invalid_argument unless 1 <= width, height <= 2^20 and width * height <= 2^31.
  PixelOrder(int width, int height);

  /// The order of a size, built once per size and shared (thread-safe).
  static std::shared_ptr<const PixelOrder> Get(int width, int height);

  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }
  std::int64_t GetNumberOfPixels() const { return static_cast<std::int64_t>(this->Order.size()); }
  /// m: the enclosing square is 2^m x 2^m.
  int GetExponent() const { return this->Exponent; }

  /// Flat pixel indices in render order.
  const std::vector<std::int64_t>& GetOrder() const { return this->Order; }
  /// Render position of every flat pixel index (the inverse permutation).
  const std::vector<std::int64_t>& GetPositions() const { return this->Positions; }

  /// Index of (x, y) in the order of the enclosing 2^m square, O(m).
  static std::uint64_t SquareIndex(std::uint32_t x, std::uint32_t y, int exponent);

  /// Render position of pixel (x, y) in the cropped order, computed in O(m) without the list.
  std::int64_t PositionOf(int x, int y) const;

  /// Position in the enclosing square's order of the pixel rendered at `position`; the pixels
  /// rendered before it are exactly the in-image pixels of smaller square index.
  std::uint64_t SquareIndexAt(std::int64_t position) const;

private:
  int Width;
  int Height;
  int Exponent;
  std::vector<std::int64_t> Order;
  std::vector<std::int64_t> Positions;
};

} // namespace sparsegrid

#endif
