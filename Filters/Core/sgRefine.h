/**
 * @file sgRefine.h
 * @brief Surplus-based refinement, as SG++ refines a grid: the children of the hats whose
 * |surplus| exceeds a threshold join the grid, with every hierarchical parent they lack, so a
 * closed grid stays closed. The function is called on the new nodes only.
 * See docs/METHOD.md (Adaptive grids: refinement).
 */
#ifndef sgRefine_h
#define sgRefine_h

#include "sgSparseGrid.h"

#include <cstdint>

namespace sparsegrid
{

/// One round of refinement of `grid`, whose surpluses interpolate f. Hats with |surplus| >
/// threshold are refined largest first, each adding its children along every axis (level l + 1,
/// up to MaxLevel) and their missing parents, while the grid stays within `maxPoints` points; f
/// gives the values at the new nodes (world coordinates, one call); the result is hierarchized
/// again, so its surpluses interpolate the old nodal values and the new ones. Returns the grid
/// unchanged (sharing its coefficients) when nothing is refined.
/// @throws std::invalid_argument for a negative or NaN threshold or values of f that are not
///         finite (naming the node).
SparseGrid Refine(const SparseGrid& grid, const FieldFunction& f, double threshold,
  std::int64_t maxPoints, int threads = 0);

} // namespace sparsegrid

#endif
