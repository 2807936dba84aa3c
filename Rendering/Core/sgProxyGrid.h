/**
 * @file sgProxyGrid.h
 * @brief A coarse full grid that stands in for a sparse grid in interactive previews (VTK-free).
 *
 * The proxy of level m holds the interpolant's values at the nodes of the dyadic full grid with
 * 2^m cells per axis. Hats vanish at every node of a coarser level, so those values need only
 * the subspaces whose every level is at most m: the proxy scatters their surpluses onto the
 * nodes and dehierarchizes line by line (the unidirectional principle), in time and memory
 * proportional to its nodes, whatever the grid's depth. Between the nodes it is trilinear: a
 * picture like a resample of the same resolution, for previews only (the final image always
 * evaluates the grid). See docs/METHOD.md (Interactive passes).
 */
#ifndef sgProxyGrid_h
#define sgProxyGrid_h

#include "sgBlockTable.h"
#include "sgSparseGrid.h"

#include <cstdint>
#include <vector>

namespace sparsegrid
{

class ProxyGrid
{
public:
  /// Level of the proxy unless asked otherwise: 257^3 nodes (68 MB of floats), the detail of
  /// a 256^3 resample.
  static constexpr int DefaultLevel = 8;
  /// Cells per axis of a brick, whose value bounds let the rays skip empty space.
  static constexpr int BrickCells = 8;

  /// The proxy of level min(level, the grid's finest level).
  /// @throws std::invalid_argument for a level outside [1, 10]; OutOfMemory before allocating.
  explicit ProxyGrid(const SparseGrid& grid, int level = DefaultLevel, int threads = 0);

  int GetLevel() const { return this->Level; }
  /// Nodes per axis: 2^level + 1.
  std::int64_t GetNodesPerAxis() const { return this->Nodes; }
  const Bounds& GetBounds() const { return this->Box; }
  double GetMemoryBytes() const
  {
    return 4.0 * static_cast<double>(this->Values.size()) +
      static_cast<double>(sizeof(BlockTable::Block) * this->Bricks.size());
  }

  /// The interpolant's value at node (i, j, k), 0 <= i, j, k < GetNodesPerAxis().
  float NodeValue(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return this->Values[static_cast<std::size_t>(i + this->Nodes * (j + this->Nodes * k))];
  }

  /// The brick of a world point (clamped to the box): Min and Max bound the trilinear values in
  /// it (the extremes of its nodes); its other fields are unused.
  const BlockTable::Block& BrickAt(const double xyz[3]) const;
  /// The world box of that brick.
  Bounds BrickBox(const double xyz[3]) const;

  /// Trilinear values at world points xyz[3k..3k+2] (clamped to the box).
  void Evaluate(const double* xyz, std::int64_t count, double* values) const;
  /// Central differences of the trilinear values across one cell, three per point.
  void Gradient(const double* xyz, std::int64_t count, double* gradients) const;

private:
  double At(double x, double y, double z) const;
  /// Surpluses of the subspaces with every level <= Level, added at their nodes.
  void Scatter(const SparseGrid& grid);
  /// Hierarchical surpluses -> nodal values along one axis, every line of it.
  void DehierarchizeAxis(int axis, int threads);
  void BoundBricks(int threads);

  int Level;
  std::int64_t Nodes;
  Bounds Box;
  double Scale[3]; ///< cells per world unit along each axis
  std::vector<float> Values;
  std::int64_t BricksPerAxis;
  std::vector<BlockTable::Block> Bricks;
};

} // namespace sparsegrid

#endif
