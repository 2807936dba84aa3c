#include "sgPixelOrder.h"

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace sparsegrid
{

namespace
{
constexpr int MaxSide = 1 << 20;

/// Digit of the 2x2 pattern for the bits (bx, by).
inline std::uint64_t Digit(unsigned bx, unsigned by)
{
  static constexpr std::uint64_t pattern[2][2] = { { 0, 2 }, { 3, 1 } };
  return pattern[by][bx];
}

/// Bits (bx, by) of a digit, inverse of Digit.
inline void Bits(std::uint64_t digit, unsigned& bx, unsigned& by)
{
  static constexpr unsigned xs[4] = { 0, 1, 1, 0 };
  static constexpr unsigned ys[4] = { 0, 1, 0, 1 };
  bx = xs[digit];
  by = ys[digit];
}

int ExponentFor(int width, int height)
{
  int m = 0;
  while ((1 << m) < width || (1 << m) < height)
  {
    ++m;
  }
  return m;
}
} // namespace

//------------------------------------------------------------------------------
std::uint64_t PixelOrder::SquareIndex(std::uint32_t x, std::uint32_t y, int exponent)
{
  // Bit b of x and y (b = 0 the finest) is digit d_(m-b), worth 4^(m-1-b).
  std::uint64_t index = 0;
  for (int b = 0; b < exponent; ++b)
  {
    index = index * 4 + Digit((x >> b) & 1u, (y >> b) & 1u);
  }
  return index;
}

//------------------------------------------------------------------------------
PixelOrder::PixelOrder(int width, int height)
  : Width(width)
  , Height(height)
{
  if (width < 1 || height < 1 || width > MaxSide || height > MaxSide ||
    static_cast<std::int64_t>(width) * height > (std::int64_t(1) << 31))
  {
    throw std::invalid_argument("image size " + std::to_string(width) + " x " +
      std::to_string(height) + " is outside 1..2^20 per side and 2^31 pixels");
  }
  this->Exponent = ExponentFor(width, height);
  const std::int64_t pixels = static_cast<std::int64_t>(width) * height;
  this->Order.reserve(static_cast<std::size_t>(pixels));

  // Depth-first over the digits from the most significant (the finest bits) down, in index order;
  // a branch whose fixed low bits already put x or y outside the image is pruned, which keeps the
  // walk O(pixels) even for a 1 x N image.
  struct Frame
  {
    int Bit;
    std::uint32_t X, Y;
  };
  std::vector<Frame> stack;
  stack.push_back({ 0, 0, 0 });
  while (!stack.empty())
  {
    const Frame frame = stack.back();
    stack.pop_back();
    if (frame.Bit == this->Exponent)
    {
      this->Order.push_back(static_cast<std::int64_t>(frame.Y) * width + frame.X);
      continue;
    }
    for (int digit = 3; digit >= 0; --digit)
    {
      unsigned bx, by;
      Bits(static_cast<std::uint64_t>(digit), bx, by);
      const std::uint32_t x = frame.X | (bx << frame.Bit);
      const std::uint32_t y = frame.Y | (by << frame.Bit);
      if (x < static_cast<std::uint32_t>(width) && y < static_cast<std::uint32_t>(height))
      {
        stack.push_back({ frame.Bit + 1, x, y });
      }
    }
  }
  this->Positions.resize(this->Order.size());
  for (std::size_t k = 0; k < this->Order.size(); ++k)
  {
    this->Positions[static_cast<std::size_t>(this->Order[k])] = static_cast<std::int64_t>(k);
  }
}

//------------------------------------------------------------------------------
std::shared_ptr<const PixelOrder> PixelOrder::Get(int width, int height)
{
  static std::mutex lock;
  static std::map<std::pair<int, int>, std::weak_ptr<const PixelOrder>> cache;
  std::lock_guard<std::mutex> guard(lock);
  auto& slot = cache[{ width, height }];
  if (auto existing = slot.lock())
  {
    return existing;
  }
  auto made = std::make_shared<const PixelOrder>(width, height);
  slot = made;
  return made;
}

//------------------------------------------------------------------------------
std::int64_t PixelOrder::PositionOf(int x, int y) const
{
  if (x < 0 || y < 0 || x >= this->Width || y >= this->Height)
  {
    throw std::out_of_range("pixel is outside the image");
  }
  // Count the in-image pixels (u, v) whose square index is below that of (x, y). Digits go from
  // the most significant (bit 0 of u, v) to the least, so the index comparison is decided
  // lexicographically; u < width is decided by the highest differing bit, so its state is the
  // comparison of the bits seen so far. counts[less][cu][cv]: less = index already smaller,
  // cu / cv = 0 (<), 1 (=), 2 (>) for the low bits of u / v against width / height.
  std::int64_t counts[2][3][3] = {};
  counts[0][1][1] = 1;
  const std::uint64_t target = SquareIndex(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), this->Exponent);
  for (int b = 0; b < this->Exponent; ++b)
  {
    const std::uint64_t targetDigit = (target >> (2 * (this->Exponent - 1 - b))) & 3u;
    const unsigned wb = (static_cast<unsigned>(this->Width) >> b) & 1u;
    const unsigned hb = (static_cast<unsigned>(this->Height) >> b) & 1u;
    std::int64_t next[2][3][3] = {};
    for (int less = 0; less < 2; ++less)
      for (int cu = 0; cu < 3; ++cu)
        for (int cv = 0; cv < 3; ++cv)
        {
          const std::int64_t n = counts[less][cu][cv];
          if (n == 0)
            continue;
          for (std::uint64_t digit = 0; digit < 4; ++digit)
          {
            if (!less && digit > targetDigit)
              continue;
            unsigned bu, bv;
            Bits(digit, bu, bv);
            const int nu = bu < wb ? 0 : (bu > wb ? 2 : cu);
            const int nv = bv < hb ? 0 : (bv > hb ? 2 : cv);
            next[less || digit < targetDigit][nu][nv] += n;
          }
        }
    std::copy(&next[0][0][0], &next[0][0][0] + 18, &counts[0][0][0]);
  }
  // Sizes equal to 2^m have a set bit above every pixel bit: everything is inside.
  const bool allU = this->Width == (1 << this->Exponent);
  const bool allV = this->Height == (1 << this->Exponent);
  std::int64_t position = 0;
  for (int cu = 0; cu < 3; ++cu)
    for (int cv = 0; cv < 3; ++cv)
      if ((allU || cu == 0) && (allV || cv == 0))
        position += counts[1][cu][cv];
  return position;
}

//------------------------------------------------------------------------------
std::uint64_t PixelOrder::SquareIndexAt(std::int64_t position) const
{
  const std::int64_t pixel = this->Order.at(static_cast<std::size_t>(position));
  return SquareIndex(static_cast<std::uint32_t>(pixel % this->Width),
    static_cast<std::uint32_t>(pixel / this->Width), this->Exponent);
}

} // namespace sparsegrid
