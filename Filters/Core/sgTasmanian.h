/**
 * @file sgTasmanian.h
 * @brief Tasmanian 8.x local polynomial grids: the files of TasmanianSparseGrid::write, both ways.
 *
 * Tasmanian numbers the points of a 1D rule j = 0, 1, 2, ... on [-1, 1]; a 3D point is a tuple of
 * such numbers, and the domain transform maps [-1, 1]^3 onto the grid's box. For piecewise linear
 * grids (order 1), evaluating both libraries shows:
 * - `localp-zero`: point j is our hat of level floor(log2(j + 1)) + 1: the same functions as our
 *   grids without boundary (Tasmanian depth n - 1 is our level n).
 * - `localp-boundary` (8.3): j = 0, 1 are our boundary hats 1 - x and x, j = 2 the level-1 hat,
 *   j >= 3 the hats of level floor(log2(j - 1)) + 1: the same functions as our boundary grids.
 * - `localp`: the same points as localp-boundary, but j = 0 is the constant 1 and j = 1, 2 are
 *   half hats on [0, 1/2] and [1/2, 1]. The space is ours with boundary, the basis is not:
 *   1 = (1 - x) + x and each half hat is a boundary hat minus half the level-1 hat, so each
 *   surplus becomes at most 8 of ours, exactly.
 * Other grid types, orders, rules (semi-localp), several outputs, conformal maps, grids without
 * loaded values and grids in dynamic construction are refused naming what is unsupported; level
 * limits only restrict Tasmanian's future refinement and are ignored. The file layout is described
 * in docs/FORMAT.md.
 */
#ifndef sgTasmanian_h
#define sgTasmanian_h

#include "sgEmbedding.h"

#include <string>

namespace sparsegrid
{

/// The grid in a Tasmanian file's bytes (ASCII or binary, told by the first bytes): an adaptive
/// grid of its points, or the regular grid they make up.
/// @throws FormatError naming the defect or what is unsupported; OutOfMemory before allocating.
SparseGrid FromTasmanian(
  const std::string& bytes, const std::string& valueName, const std::string& where);

/// Reads a Tasmanian file. @throws as FromTasmanian, std::runtime_error for an unreadable file.
SparseGrid ReadTasmanian(const std::string& path, const std::string& valueName = "value");

/// True when `bytes` start like a Tasmanian file (ASCII "TASMANIAN SG" or binary "TSG").
bool LooksLikeTasmanian(const std::string& bytes);

/// `grid` as the file Tasmanian writes for the same interpolant: rule localp-boundary (grids with
/// boundary; needs Tasmanian 8.3) or localp-zero, order 1, one output, the grid's box as domain
/// transform, surpluses and nodal values.
std::string TasmanianBytes(const SparseGrid& grid, bool binary);

/// Writes TasmanianBytes atomically (sgFiles.h).
void WriteTasmanian(const SparseGrid& grid, const std::string& path, bool binary = false);

} // namespace sparsegrid

#endif
