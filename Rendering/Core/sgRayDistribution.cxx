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
    return ((pixel / this->Width / this->Side) * this->TilesX + (pixel % this->Width) / this->Side) *
      static_cast<std::int64_t>(this->Parts);
  }
  std::int32_t& At(std::int64_t row, int part) { return this->Counts[static_cast<std::size_t>(row + part)]; }

private:
  int Width, Side, TilesX, Parts;
  std::vector<std::int32_t> Counts;
};

/// The seed's tile-counting heuristic (see the header), counted on two tile sizes at once: tiles
/// of a bit more than n pixels balance the fine scale, tiles three times wider the coarse one.
std::vector<std::int32_t> TileCountingShifts(
  const std::vector<std::int64_t>& sequence, int width, int height, int parts)
{
  const std::int64_t length = static_cast<std::int64_t>(sequence.size());
  const std::int64_t slots = (length + parts - 1) / parts;
  std::vector<std::int32_t> shifts(static_cast<std::size_t>(slots), 0);
  const int side = std::max(1, static_cast<int>(std::ceil(std::sqrt(1.25 * parts))));
  TileCounts fine(width, height, side, parts), coarse(width, height, 3 * side, parts);
  std::vector<std::int64_t> fineRow(static_cast<std::size_t>(parts)), coarseRow(fineRow.size());
  const int candidates = std::min(parts, TileCandidates);
  for (std::int64_t t = 0; t < slots; ++t)
  {
    const std::int64_t first = t * parts;
    const int size = static_cast<int>(std::min<std::int64_t>(parts, length - first));
    for (int i = 0; i < size; ++i)
    {
      const std::int64_t pixel = sequence[static_cast<std::size_t>(first + i)];
      fineRow[i] = fine.Row(pixel);
      coarseRow[i] = coarse.Row(pixel);
    }
    // Candidates spread evenly over the shifts, rotated by a golden-ratio offset per slot.
    const int base = GoldenShift(t, parts);
    std::int64_t bestCost = std::numeric_limits<std::int64_t>::max();
    int best = base;
    for (int c = 0; c < candidates; ++c)
    {
      const int shift = static_cast<int>((base + static_cast<std::int64_t>(c) * parts / candidates) % parts);
      std::int64_t cost = 0;
      for (int i = 0; i < size; ++i)
      {
        int part = i - shift;
        part += part < 0 ? parts : 0;
        const std::int64_t a = fine.At(fineRow[i], part), b = coarse.At(coarseRow[i], part);
        cost += a * a + b * b;
      }
      if (cost < bestCost)
      {
        bestCost = cost;
        best = shift;
      }
    }
    shifts[static_cast<std::size_t>(t)] = best;
    for (int i = 0; i < size; ++i)
    {
      int part = i - best;
      part += part < 0 ? parts : 0;
      ++fine.At(fineRow[i], part);
      ++coarse.At(coarseRow[i], part);
    }
  }
  return shifts;
}
} // namespace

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
  throw std::invalid_argument(
    "unknown selection '" + name + "'; choose one of default, constant, linear, tiles, golden, random");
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
RayDistribution::RayDistribution(const std::vector<std::int64_t>& sequence, int width, int height,
  int parts, Selection selection)
  : Length(static_cast<std::int64_t>(sequence.size()))
  , Parts(parts)
{
  if (parts < 1 || parts > MaxParts)
  {
    throw std::invalid_argument(
      "the number of ranks or threads must be in 1.." + std::to_string(MaxParts) + ", got " +
      std::to_string(parts));
  }
  if (width < 1 || height < 1)
  {
    throw std::invalid_argument("image size must be positive");
  }
  const std::int64_t slots = (this->Length + parts - 1) / parts;
  if (selection == Selection::TileCounting)
  {
    this->Shifts = TileCountingShifts(sequence, width, height, parts);
    return;
  }
  this->Shifts.resize(static_cast<std::size_t>(slots));
  for (std::int64_t t = 0; t < slots; ++t)
  {
    int shift = 0;
    switch (selection)
    {
      case Selection::Constant:
        shift = 0;
        break;
      case Selection::Linear:
        shift = static_cast<int>(t % parts);
        break;
      case Selection::GoldenRatio:
        shift = GoldenShift(t, parts);
        break;
      case Selection::Random:
        shift = static_cast<int>(SplitMix64(static_cast<std::uint64_t>(t)) % static_cast<std::uint64_t>(parts));
        break;
      case Selection::TileCounting:
        break;
    }
    this->Shifts[static_cast<std::size_t>(t)] = shift;
  }
}

//------------------------------------------------------------------------------
int RayDistribution::OwnerOf(std::int64_t x) const
{
  if (x < 0 || x >= this->Length)
  {
    throw std::out_of_range("sequence position outside the distribution");
  }
  const std::int64_t t = x / this->Parts;
  const int i = static_cast<int>(x % this->Parts);
  const int part = i - this->Shifts[static_cast<std::size_t>(t)];
  return part < 0 ? part + this->Parts : part;
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> RayDistribution::PositionsOf(int part) const
{
  if (part < 0 || part >= this->Parts)
  {
    throw std::out_of_range("part " + std::to_string(part) + " outside 0.." + std::to_string(this->Parts - 1));
  }
  std::vector<std::int64_t> positions;
  positions.reserve(static_cast<std::size_t>(this->Length / this->Parts + 1));
  for (std::size_t t = 0; t < this->Shifts.size(); ++t)
  {
    const std::int64_t x = static_cast<std::int64_t>(t) * this->Parts + (this->Shifts[t] + part) % this->Parts;
    if (x < this->Length)
    {
      positions.push_back(x);
    }
  }
  return positions;
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> RankPixels(int width, int height, int ranks, int rank, Selection selection)
{
  const auto order = PixelOrder::Get(width, height);
  const RayDistribution distribution(order->GetOrder(), width, height, ranks, selection);
  std::vector<std::int64_t> pixels = distribution.PositionsOf(rank);
  for (auto& p : pixels)
  {
    p = order->GetOrder()[static_cast<std::size_t>(p)];
  }
  return pixels;
}

} // namespace sparsegrid
