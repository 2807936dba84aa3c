/**
 * @file sgFormat.h
 * @brief The .sgrid file: one sparse grid, little-endian, checksummed, written atomically.
 *
 * Layout (all integers unsigned little-endian, all reals IEEE-754 float64 little-endian):
 *
 *   offset  size  field
 *        0     8  magic "SGVISGRD"
 *        8     4  version (1)
 *       12     4  flags: bit 0 = grid with boundary hats (level 0); other bits must be 0
 *       16     4  level n (1..30, sgLayout.h convention)
 *       20     4  value name length L in bytes (0..4096), UTF-8
 *       24    48  bounds xmin, xmax, ymin, ymax, zmin, zmax (finite, max > min)
 *       72     8  coefficient count N (must equal the grid's point count)
 *       80     P  value name, zero-padded to P = L rounded up to a multiple of 8
 *   80 + P    8N  hierarchical surpluses in storage order (sgLayout.h), all finite
 *   ... + 8N   8  checksum: FNV-1a over the 64-bit little-endian words of every byte before it
 *                 (sgHash.h: h = 0xcbf29ce484222325; per word w: h ^= w, h *= 0x100000001b3)
 *
 * The file length must be exactly 88 + P + 8N.
 *
 * Version 2 holds an adaptive grid (a point set, sgLayout.h); regular grids are always written
 * as version 1. It differs in the level field and in what follows the name:
 *
 *       16     4  finest level: the largest 1D level of any hat (0..30)
 *   80 + P    8  subspace count S (1 .. 31^3)
 *   88 + P  24S  per subspace, in storage order: levels l1, l2, l3 (uint32 each), 4 zero bytes,
 *                its hat count (uint64, 1 .. its full size); the counts sum to N
 *     ...   12H  hat numbers j1, j2, j3 (uint32 each; node index 2j + 1, or j on level 0) of
 *                every hat of the incomplete subspaces, subspace after subspace, x fastest;
 *                zero-padded to a multiple of 8 bytes. H = the counts of incomplete subspaces.
 *     ...    8N  surpluses, then the checksum over every byte before it, as in version 1.
 */
#ifndef sgFormat_h
#define sgFormat_h

#include "sgFiles.h"
#include "sgSparseGrid.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace sparsegrid
{

constexpr std::uint32_t FormatVersion = 1;         ///< regular grids
constexpr std::uint32_t AdaptiveFormatVersion = 2; ///< point sets
constexpr std::uint32_t MaxValueNameLength = 4096;

/// Writes to a temporary file beside `path`, flushes it to disk and renames it over `path`; on any
/// failure the temporary file is removed and `path` is left as it was.
/// @throws std::runtime_error naming the path and the system error.
void WriteGrid(const SparseGrid& grid, const std::string& path);

/// What a file's header says, validated against the file's length.
struct GridHeader
{
  int Level; ///< a regular grid's level; an adaptive grid's finest level
  bool Regular;
  bool Boundary;
  Bounds WorldBounds;
  std::string ValueName;
  std::int64_t NumberOfPoints;
};

/// Reads and validates the header only (cheap: for pipeline information requests).
/// @throws FormatError or std::runtime_error as ReadGrid does.
GridHeader ReadGridHeader(const std::string& path);

/// Provides zeroed storage for `count` coefficients (so a reader can fill a VTK array in place).
using CoefficientAllocator = std::function<std::shared_ptr<double>(std::int64_t count)>;

/// @throws FormatError for a malformed file, std::runtime_error when it cannot be read,
///         OutOfMemory when its coefficients cannot fit. Every size is checked against the file's
///         length before anything is allocated; `allocate` (default: plain heap) is called once.
SparseGrid ReadGrid(const std::string& path, const CoefficientAllocator& allocate = nullptr);

} // namespace sparsegrid

#endif
