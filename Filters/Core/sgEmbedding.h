/**
 * @file sgEmbedding.h
 * @brief Grids given point by point (SG++, Tasmanian, adaptive refinement) as regular grids.
 *
 * A grid from another library is a list of hierarchical hats with their surpluses. When the hats
 * are those of sgLayout.h, the list is the same interpolant as the regular grid of the smallest
 * level that holds every hat, with zero surpluses at the hats the list lacks: that grid is its
 * embedding. An adaptive grid refined deep in one corner embeds into a large regular grid; the
 * memory is checked before anything is allocated.
 */
#ifndef sgEmbedding_h
#define sgEmbedding_h

#include "sgFormat.h"
#include "sgLayout.h"
#include "sgSparseGrid.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sparsegrid
{

/// Regular level whose grid holds `point`: its selection levels' sum minus 2, at least MinLevel
/// (may exceed MaxLevel).
int EmbeddingLevel(const HierarchicalPoint& point);

/// The point set with `surpluses[k]` at `points[k]` (SparseGrid::FromPoints), every complaint a
/// FormatError that starts with `where` (for example "'grid.sgpp': ").
SparseGrid PointGrid(const std::vector<HierarchicalPoint>& points,
  const std::vector<double>& surpluses, const Bounds& bounds, bool boundary,
  const std::string& valueName, const std::string& where);

/// The regular grid of the smallest level that holds every point of `grid`, with its surpluses
/// (zero at the hats `grid` lacks). `where` starts every message.
/// @throws OutOfMemory, before allocating, when it does not fit, naming its level and bytes.
SparseGrid EmbedGrid(
  const SparseGrid& grid, const std::string& where, const CoefficientAllocator& allocate = nullptr);

} // namespace sparsegrid

#endif
