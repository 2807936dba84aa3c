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
  const int m = this->Exponent;
  const bool allU = width == (1 << m), allV = height == (1 << m);
  this->Completions.resize(static_cast<std::size_t>(m) + 1);
  for (int cu = 0; cu < 3; ++cu)
    for (int cv = 0; cv < 3; ++cv)
      this->Completions[m][cu][cv] = (allU || cu == 0) && (allV || cv == 0) ? 1 : 0;
  for (int b = m - 1; b >= 0; --b)
  {
    const unsigned wb = (static_cast<unsigned>(width) >> b) & 1u;
    const unsigned hb = (static_cast<unsigned>(height) >> b) & 1u;
    for (int cu = 0; cu < 3; ++cu)
      for (int cv = 0; cv < 3; ++cv)
      {
        std::int64_t sum = 0;
        for (std::uint64_t digit = 0; digit < 4; ++digit)
        {
          unsigned bu, bv;
          Bits(digit, bu, bv);
          sum += this->Completions[b + 1][bu < wb ? 0 : (bu > wb ? 2 : cu)]
                                  [bv < hb ? 0 : (bv > hb ? 2 : cv)];
        }
        this->Completions[b][cu][cv] = sum;
      }
  }
}

//------------------------------------------------------------------------------
const std::vector<std::int64_t>& PixelOrder::GetOrder() const
{
  std::call_once(this->Built, [this] { this->BuildList(); });
  return this->Order;
}

//------------------------------------------------------------------------------
const std::vector<std::int64_t>& PixelOrder::GetPositions() const
{
  std::call_once(this->Built, [this] { this->BuildList(); });
  return this->Positions;
}

//------------------------------------------------------------------------------
std::int64_t PixelOrder::PixelAt(std::int64_t position) const
{
  if (position < 0 || position >= this->GetNumberOfPixels())
  {
    throw std::out_of_range(
      "render position " + std::to_string(position) + " is outside the image");
  }
  // Descend the digits from the most significant, skipping whole blocks of completions.
  std::uint32_t u = 0, v = 0;
  int cu = 1, cv = 1;
  for (int b = 0; b < this->Exponent; ++b)
  {
    const unsigned wb = (static_cast<unsigned>(this->Width) >> b) & 1u;
    const unsigned hb = (static_cast<unsigned>(this->Height) >> b) & 1u;
    for (std::uint64_t digit = 0; digit < 4; ++digit)
    {
      unsigned bu, bv;
      Bits(digit, bu, bv);
      const int nu = bu < wb ? 0 : (bu > wb ? 2 : cu);
      const int nv = bv < hb ? 0 : (bv > hb ? 2 : cv);
      const std::int64_t block = this->Completions[b + 1][nu][nv];
      if (position < block)
      {
        u |= bu << b;
        v |= bv << b;
        cu = nu;
        cv = nv;
        break;
      }
      position -= block;
    }
  }
  return static_cast<std::int64_t>(v) * this->Width + u;
}

//------------------------------------------------------------------------------
void PixelOrder::PixelsAt(std::int64_t first, std::int64_t count, std::int64_t* pixels) const
{
  if (count <= 0)
  {
    return;
  }
  if (first < 0 || first + count > this->GetNumberOfPixels())
  {
    throw std::out_of_range("render positions outside the image");
  }
  const int m = this->Exponent;
  // An odometer over the digits: digit[b] and the comparison states before each bit.
  std::vector<int> digit(static_cast<std::size_t>(m)), cu(static_cast<std::size_t>(m) + 1, 1),
    cv(static_cast<std::size_t>(m) + 1, 1);
  auto step = [&](int b, int d, int& nu, int& nv)
  {
    unsigned bu, bv;
    Bits(static_cast<std::uint64_t>(d), bu, bv);
    const unsigned wb = (static_cast<unsigned>(this->Width) >> b) & 1u;
    const unsigned hb = (static_cast<unsigned>(this->Height) >> b) & 1u;
    nu = bu < wb ? 0 : (bu > wb ? 2 : cu[b]);
    nv = bv < hb ? 0 : (bv > hb ? 2 : cv[b]);
    return this->Completions[b + 1][nu][nv];
  };
  // Descend to `first` as PixelAt does.
  std::int64_t rest = first;
  for (int b = 0; b < m; ++b)
  {
    for (int d = 0; d < 4; ++d)
    {
      int nu, nv;
      const std::int64_t block = step(b, d, nu, nv);
      if (rest < block)
      {
        digit[b] = d;
        cu[b + 1] = nu;
        cv[b + 1] = nv;
        break;
      }
      rest -= block;
    }
  }
  auto emit = [&]()
  {
    std::uint32_t u = 0, v = 0;
    for (int b = 0; b < m; ++b)
    {
      unsigned bu, bv;
      Bits(static_cast<std::uint64_t>(digit[b]), bu, bv);
      u |= bu << b;
      v |= bv << b;
    }
    return static_cast<std::int64_t>(v) * this->Width + u;
  };
  pixels[0] = emit();
  for (std::int64_t k = 1; k < count; ++k)
  {
    // Advance the least significant digit that can advance, reset the ones after it.
    int b = m - 1;
    for (;; --b)
    {
      int d = digit[b] + 1, nu = 0, nv = 0;
      while (d < 4 && step(b, d, nu, nv) == 0)
        ++d;
      if (d < 4)
      {
        digit[b] = d;
        cu[b + 1] = nu;
        cv[b + 1] = nv;
        break;
      }
    }
    for (int c = b + 1; c < m; ++c)
    {
      int d = 0, nu = 0, nv = 0;
      while (step(c, d, nu, nv) == 0)
        ++d;
      digit[c] = d;
      cu[c + 1] = nu;
      cv[c + 1] = nv;
    }
    pixels[k] = emit();
  }
}

//------------------------------------------------------------------------------
void PixelOrder::BuildList() const
{
  const int width = this->Width, height = this->Height;
  const std::int64_t pixels = this->GetNumberOfPixels();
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
  // Count the in-image pixels whose digits are smaller at the first digit where they differ.
  std::int64_t position = 0;
  int cu = 1, cv = 1;
  for (int b = 0; b < this->Exponent; ++b)
  {
    const unsigned wb = (static_cast<unsigned>(this->Width) >> b) & 1u;
    const unsigned hb = (static_cast<unsigned>(this->Height) >> b) & 1u;
    const std::uint64_t target =
      Digit((static_cast<unsigned>(x) >> b) & 1u, (static_cast<unsigned>(y) >> b) & 1u);
    for (std::uint64_t digit = 0; digit <= target; ++digit)
    {
      unsigned bu, bv;
      Bits(digit, bu, bv);
      const int nu = bu < wb ? 0 : (bu > wb ? 2 : cu);
      const int nv = bv < hb ? 0 : (bv > hb ? 2 : cv);
      if (digit < target)
      {
        position += this->Completions[b + 1][nu][nv];
      }
      else
      {
        cu = nu;
        cv = nv;
      }
    }
  }
  return position;
}

//------------------------------------------------------------------------------
std::uint64_t PixelOrder::SquareIndexAt(std::int64_t position) const
{
  const std::int64_t pixel = this->PixelAt(position);
  return SquareIndex(static_cast<std::uint32_t>(pixel % this->Width),
    static_cast<std::uint32_t>(pixel / this->Width), this->Exponent);
}

} // namespace sparsegrid
