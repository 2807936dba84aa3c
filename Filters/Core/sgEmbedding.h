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

/// One hat in the convention of sgLayout.h: per dimension a level (0: the boundary hats, index 0
/// is 1 - x and index 1 is x; l >= 1: odd index 1 .. 2^l - 1 with node i / 2^l).
struct HierarchicalPoint
{
  std::array<int, 3> Level;
  std::array<std::int64_t, 3> Index;
};

/// Empty when `point` is a hat of a grid with (or without) boundary, else why it is not.
std::string InvalidPointReason(const HierarchicalPoint& point, bool boundary);

/// Regular level whose grid holds `point`: its selection levels' sum minus 2, at least MinLevel
/// (may exceed MaxLevel).
int EmbeddingLevel(const HierarchicalPoint& point);

/// Coefficient index of `point` in `layout`, or -1 when the layout does not hold it.
std::int64_t CoefficientIndex(const Layout& layout, const HierarchicalPoint& point);

/// Calls visit(k, point) for every coefficient k of `layout`, in storage order.
template <typename Visit>
void ForEachPoint(const Layout& layout, Visit&& visit)
{
  for (const Subspace& s : layout.GetSubspaces())
  {
    HierarchicalPoint point{ s.Level, {} };
    std::int64_t k = s.Offset;
    for (std::int64_t j3 = 0; j3 < s.Extent[2]; ++j3)
      for (std::int64_t j2 = 0; j2 < s.Extent[1]; ++j2)
        for (std::int64_t j1 = 0; j1 < s.Extent[0]; ++j1, ++k)
        {
          point.Index = { NodeIndex(s.Level[0], j1), NodeIndex(s.Level[1], j2),
            NodeIndex(s.Level[2], j3) };
          visit(k, static_cast<const HierarchicalPoint&>(point));
        }
  }
}

/// The interpolant with `surpluses[k]` at `points[k]` as its embedding. `where` starts every
/// message (for example "'grid.sgpp': ").
/// @throws FormatError for a count mismatch, an invalid or repeated point or a surplus that is not
///         finite (naming the point); OutOfMemory, before allocating, when the embedding does not
///         fit, naming its level and the bytes it needs.
SparseGrid EmbedPoints(const std::vector<HierarchicalPoint>& points,
  const std::vector<double>& surpluses, const Bounds& bounds, bool boundary,
  const std::string& valueName, const std::string& where,
  const CoefficientAllocator& allocate = nullptr);

} // namespace sparsegrid

#endif
