#include "sgRayDistribution.h"

#include "sgPixelOrder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sparsegrid
{

namespace
{
constexpr int MaxParts = 1 << 20;
constexpr int TileCandidates = 32;
constexpr int CostSamples = 128;

std::uint64_t SplitMix64(std::uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

int GoldenShift(std::int64_t t, int parts)
{
  const double phi = 0.6180339887498949;
  const double frac = std::fmod(static_cast<double>(t) * phi, 1.0);
  return std::min(parts - 1, static_cast<int>(frac * parts));
}

/// Square tiles of one size over the image, with the count of rays each part got in each tile.
class TileCounts
{
public:
  TileCounts(int width, int height, int side, int parts)
    : Width(width)
    , Side(side)
    , TilesX((width + side - 1) / side)
    , Parts(parts)
    , Counts(static_cast<std::size_t>(TilesX) * ((height + side - 1) / side) * parts, 0)
  {
  }
  /// Index of the first count of the tile holding `pixel`.
  std::int64_t Row(std::int64_t pixel) const
  {
    return ((pixel / this->Width / this->Side) * this->TilesX +
             (pixel % this->Width) / this->Side) *
      static_cast<std::int64_t>(this->Parts);
  }
  std::int32_t& At(std::int64_t row, int part)
  {
    return this->Counts[static_cast<std::size_t>(row + part)];
  }

private:
  int Width, Side, TilesX, Parts;
  std::vector<std::int32_t> Counts;
};
} // namespace

/// The tile-counting heuristic (see the header), counted on two tile sizes at once: tiles
/// of a bit more than n pixels balance the fine scale, tiles three times wider the coarse one.
struct RayDistribution::TileState
{
  TileState(int width, int height, int parts)
    : Side(std::max(1, static_cast<int>(std::ceil(std::sqrt(1.25 * parts)))))
    , Fine(width, height, Side, parts)
    , Coarse(width, height, 3 * Side, parts)
    , FineRow(static_cast<std::size_t>(parts))
    , CoarseRow(static_cast<std::size_t>(parts))
    , Pixels(static_cast<std::size_t>(parts))
  {
  }
  int Side;
  TileCounts Fine, Coarse;
  std::vector<std::int64_t> FineRow, CoarseRow, Pixels;
};

//------------------------------------------------------------------------------
Selection SelectionFromName(const std::string& name)
{
  if (name == "default")
    return DefaultSelection;
  for (Selection s : { Selection::Constant, Selection::Linear, Selection::TileCounting,
         Selection::GoldenRatio, Selection::Random })
  {
    if (name == SelectionName(s))
      return s;
  }
  throw std::invalid_argument("unknown selection '" + name +
    "'; choose one of default, constant, linear, tiles, golden, random");
}

//------------------------------------------------------------------------------
const char* SelectionName(Selection selection)
{
  switch (selection)
  {
    case Selection::Constant:
      return "constant";
    case Selection::Linear:
      return "linear";
    case Selection::TileCounting:
      return "tiles";
    case Selection::GoldenRatio:
      return "golden";
    case Selection::Random:
      return "random";
  }
  return "unknown";
}

//------------------------------------------------------------------------------
RayDistribution::RayDistribution(
  std::int64_t length, PixelOf pixelOf, int width, int height, int parts, Selection selection)
  : Length(length)
  , Pixel(std::move(pixelOf))
  , Width(width)
  , Height(height)
  , Parts(parts)
  , Choice(selection)
{
  if (parts < 1 || parts > MaxParts)
  {
    throw std::invalid_argument("the number of ranks or threads must be in 1.." +
      std::to_string(MaxParts) + ", got " + std::to_string(parts));
  }
  if (width < 1 || height < 1 || length < 0)
  {
    throw std::invalid_argument("image size must be positive");
  }
}

//------------------------------------------------------------------------------
RayDistribution::RayDistribution(
  const std::vector<std::int64_t>& sequence, int width, int height, int parts, Selection selection)
  : RayDistribution(
      static_cast<std::int64_t>(sequence.size()),
      [copy = std::make_shared<const std::vector<std::int64_t>>(sequence)](std::int64_t x)
      { return (*copy)[static_cast<std::size_t>(x)]; },
      width, height, parts, selection)
{
}

//------------------------------------------------------------------------------
RayDistribution::RayDistribution(
  std::shared_ptr<const PixelOrder> order, int parts, Selection selection)
  : RayDistribution(
      order->GetNumberOfPixels(), [order](std::int64_t x) { return order->PixelAt(x); },
      order->GetWidth(), order->GetHeight(), parts, selection)
{
  this->Order = std::move(order);
}

//------------------------------------------------------------------------------
RayDistribution::~RayDistribution() = default;

//------------------------------------------------------------------------------
void RayDistribution::Extend(std::int64_t slots) const
{
  if (!this->Tiles)
  {
    this->Tiles = std::make_unique<TileState>(this->Width, this->Height, this->Parts);
  }
  TileState& state = *this->Tiles;
  const int parts = this->Parts;
  const int candidates = std::min(parts, TileCandidates);
  for (std::int64_t t = static_cast<std::int64_t>(this->Shifts.size()); t < slots; ++t)
  {
    const std::int64_t first = t * parts;
    const int size = static_cast<int>(std::min<std::int64_t>(parts, this->Length - first));
    if (this->Order)
    {
      this->Order->PixelsAt(first, size, state.Pixels.data());
    }
    else
    {
      for (int i = 0; i < size; ++i)
        state.Pixels[i] = this->Pixel(first + i);
    }
    for (int i = 0; i < size; ++i)
    {
      state.FineRow[i] = state.Fine.Row(state.Pixels[i]);
      state.CoarseRow[i] = state.Coarse.Row(state.Pixels[i]);
    }
    // Candidates spread evenly over the shifts, rotated by a golden-ratio offset per slot; each
    // is scored on at most CostSamples evenly spread rays of the slot (all rays update the counts).
    const int base = GoldenShift(t, parts);
    const int stride = std::max(1, size / CostSamples);
    std::int64_t bestCost = std::numeric_limits<std::int64_t>::max();
    int best = base;
    for (int c = 0; c < candidates; ++c)
    {
      const int shift =
        static_cast<int>((base + static_cast<std::int64_t>(c) * parts / candidates) % parts);
      std::int64_t cost = 0;
      for (int i = 0; i < size; i += stride)
      {
        int part = i - shift;
        part += part < 0 ? parts : 0;
        const std::int64_t a = state.Fine.At(state.FineRow[i], part);
        const std::int64_t b = state.Coarse.At(state.CoarseRow[i], part);
        cost += a * a + b * b;
      }
      if (cost < bestCost)
      {
        bestCost = cost;
        best = shift;
      }
    }
    this->Shifts.push_back(best);
    for (int i = 0; i < size; ++i)
    {
      int part = i - best;
      part += part < 0 ? parts : 0;
      ++state.Fine.At(state.FineRow[i], part);
      ++state.Coarse.At(state.CoarseRow[i], part);
    }
  }
}

//------------------------------------------------------------------------------
int RayDistribution::ShiftOf(std::int64_t t) const
{
  if (t < 0 || t >= this->GetNumberOfSlots())
  {
    throw std::out_of_range("slot " + std::to_string(t) + " outside the distribution");
  }
  switch (this->Choice)
  {
    case Selection::Constant:
      return 0;
    case Selection::Linear:
      return static_cast<int>(t % this->Parts);
    case Selection::GoldenRatio:
      return GoldenShift(t, this->Parts);
    case Selection::Random:
      return static_cast<int>(
        SplitMix64(static_cast<std::uint64_t>(t)) % static_cast<std::uint64_t>(this->Parts));
    case Selection::TileCounting:
      break;
  }
  std::lock_guard<std::mutex> guard(this->Lock);
  if (t >= static_cast<std::int64_t>(this->Shifts.size()))
  {
    this->Extend(t + 1);
  }
  return this->Shifts[static_cast<std::size_t>(t)];
}

//------------------------------------------------------------------------------
int RayDistribution::OwnerOf(std::int64_t x) const
{
  if (x < 0 || x >= this->Length)
  {
    throw std::out_of_range("sequence position outside the distribution");
  }
  const int part = static_cast<int>(x % this->Parts) - this->ShiftOf(x / this->Parts);
  return part < 0 ? part + this->Parts : part;
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> RayDistribution::PositionsOf(
  int part, std::int64_t firstSlot, std::int64_t lastSlot) const
{
  if (part < 0 || part >= this->Parts)
  {
    throw std::out_of_range(
      "part " + std::to_string(part) + " outside 0.." + std::to_string(this->Parts - 1));
  }
  const std::int64_t slots = this->GetNumberOfSlots();
  lastSlot = lastSlot < 0 ? slots : std::min(lastSlot, slots);
  firstSlot = std::max<std::int64_t>(0, firstSlot);
  std::vector<std::int64_t> positions;
  positions.reserve(static_cast<std::size_t>(std::max<std::int64_t>(0, lastSlot - firstSlot)));
  for (std::int64_t t = firstSlot; t < lastSlot; ++t)
  {
    const std::int64_t x = t * this->Parts + (this->ShiftOf(t) + part) % this->Parts;
    if (x < this->Length)
    {
      positions.push_back(x);
    }
  }
  return positions;
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> RayDistribution::PixelsOf(
  int part, std::int64_t firstSlot, std::int64_t lastSlot) const
{
  std::vector<std::int64_t> pixels = this->PositionsOf(part, firstSlot, lastSlot);
  for (auto& p : pixels)
  {
    p = this->Order ? this->Order->PixelAt(p) : this->Pixel(p);
  }
  return pixels;
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> RankPixels(int width, int height, int ranks, int rank,
  Selection selection, std::int64_t firstSlot, std::int64_t lastSlot)
{
  const auto order = PixelOrder::Get(width, height);
  const RayDistribution distribution(order, ranks, selection);
  return distribution.PixelsOf(rank, firstSlot, lastSlot);
}

} // namespace sparsegrid
