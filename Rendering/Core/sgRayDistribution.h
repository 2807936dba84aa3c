/**
 * @file sgRayDistribution.h
 * @brief Implicit, communication-free assignment of an ordered ray sequence to n parts.
 *
 * The sequence (the pixel order, or one rank's share of it for its threads) is cut into slots
 * S_t = [t n, (t + 1) n). Part r takes position x = t n + i(t, r), i(t, r) = (pi(t) + r) mod n, in
 * increasing t; in the last, partial slot a part whose i(t, r) falls past the end gets nothing, so
 * every ray belongs to exactly one part. pi is a selection function computed identically by every
 * part, from the sequence alone: no messages.
 *
 * Selections:
 * - Constant: pi(t) = 0.
 * - Linear: pi(t) = t mod n.
 * - TileCounting: Hopf and Ertl's heuristic (TR-2001-08), in this code's form. The image is cut
 *   into square tiles of a bit more than n pixels (and, for the coarser scale, tiles three times
 *   wider); every part keeps the same table of how many rays each part got in each tile, and each
 *   slot takes the shift (among up to 32 candidates) minimising the sum of squared counts it adds
 *   to, so every part reaches every tile. The default: the best load balance measured
 *   (docs/PIXEL_ORDER.md).
 * - GoldenRatio: pi(t) = floor(frac(t phi) n), a low-discrepancy sequence of shifts.
 * - Random: pi(t) = splitmix64(t) mod n.
 * See docs/METHOD.md (Slots and selection).
 */
#ifndef sgRayDistribution_h
#define sgRayDistribution_h

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace sparsegrid
{

enum class Selection
{
  Constant,
  Linear,
  TileCounting,
  GoldenRatio,
  Random
};

/// The selection used when none is named (the best one measured by ./sgvis bench).
constexpr Selection DefaultSelection = Selection::TileCounting;

/// Command-line names: constant, linear, tiles, golden, random (and "default").
/// @throws std::invalid_argument listing the valid names.
Selection SelectionFromName(const std::string& name);
const char* SelectionName(Selection selection);

class PixelOrder;

class RayDistribution
{
public:
  /// The pixel at sequence position x (read only by TileCounting).
  using PixelOf = std::function<std::int64_t(std::int64_t)>;

  /// Distributes positions [0, length) of a sequence of pixels of a width x height image over
  /// `parts` parts. Shifts are computed on demand, slot by slot, so the cost grows with the slots
  /// asked for, not with the image.
  /// @throws std::invalid_argument for parts < 1 or parts > 2^20, or an empty image.
  RayDistribution(std::int64_t length, PixelOf pixelOf, int width, int height, int parts,
    Selection selection = DefaultSelection);
  /// Over an explicit sequence of flat pixel indices (copied).
  RayDistribution(const std::vector<std::int64_t>& sequence, int width, int height, int parts,
    Selection selection = DefaultSelection);
  /// Over the progressive order of an image.
  RayDistribution(
    std::shared_ptr<const PixelOrder> order, int parts, Selection selection = DefaultSelection);
  ~RayDistribution();

  int GetNumberOfParts() const { return this->Parts; }
  std::int64_t GetLength() const { return this->Length; }
  std::int64_t GetNumberOfSlots() const { return (this->Length + this->Parts - 1) / this->Parts; }

  /// pi(t), thread-safe.
  int ShiftOf(std::int64_t slot) const;

  /// The part that renders sequence position x.
  int OwnerOf(std::int64_t x) const;

  /// Sequence positions that `part` renders in slots [firstSlot, lastSlot) (lastSlot < 0: to the
  /// end), in its render order (increasing t).
  std::vector<std::int64_t> PositionsOf(
    int part, std::int64_t firstSlot = 0, std::int64_t lastSlot = -1) const;

  /// The pixels (pixelOf of the positions) that `part` renders in slots [firstSlot, lastSlot).
  std::vector<std::int64_t> PixelsOf(
    int part, std::int64_t firstSlot = 0, std::int64_t lastSlot = -1) const;

private:
  struct TileState;
  void Extend(std::int64_t slots) const;

  std::int64_t Length;
  PixelOf Pixel;
  int Width, Height, Parts;
  Selection Choice;
  std::shared_ptr<const PixelOrder> Order; ///< set when distributing an image's order
  mutable std::mutex Lock;
  mutable std::vector<std::int32_t> Shifts; ///< TileCounting: the slots computed so far
  mutable std::unique_ptr<TileState> Tiles;
};

/// Flat pixel indices that `rank` of `ranks` renders in slots [firstSlot, lastSlot) (lastSlot < 0:
/// to the end), in the order it renders them.
std::vector<std::int64_t> RankPixels(int width, int height, int ranks, int rank,
  Selection selection = DefaultSelection, std::int64_t firstSlot = 0, std::int64_t lastSlot = -1);

} // namespace sparsegrid

#endif
