/**
 * @file sgHatTree.h
 * @brief The hats of a point set as a tree, for evaluation that costs what the hats at a point
 * cost.
 *
 * The hats whose support holds a point x are, along each axis, a chain of 1D ancestors; in 3D
 * they are reached from the coarsest hats by raising one axis at a time to the finer hat on x's
 * side. The tree fixes one such path per hat: the axes are raised in the order x, y, z, so a hat
 * reached by raising axis a has children along axes a..z only (two per axis: the finer hats on
 * the left and right half of its support, one from the boundary hat x to level 1, none from the
 * boundary hat 1 - x). A child's support lies in its parent's, so descending to the child on x's
 * side, wherever there is one, visits exactly the hats that hold x, each once.
 *
 * Every hat of the set is a node; a hat the set lacks on another hat's path is a node without a
 * coefficient: a hierarchically closed set has none, for any other set they keep the interpolant,
 * since they add nothing. Nodes are numbered in two parts, each in the order a descent visits
 * them (a node's children along a + 1 .. z, then along a, left before right): first the coarse
 * hats that every descent passes (those of the smallest level sums, at most 8192 nodes, so they
 * stay in cache), then the others, so that the hats a point meets below them lie close together.
 * 24 bytes a node, and 8 for its coefficient's index.
 * See docs/METHOD.md (Adaptive grids).
 */
#ifndef sgHatTree_h
#define sgHatTree_h

#include <array>
#include <cstdint>
#include <vector>

namespace sparsegrid
{

class Layout;

class HatTree
{
public:
  struct Node
  {
    /// Child[d][side]: the node of the finer hat along axis d on the left (0) or right (1) half
    /// of this hat's support (from the boundary hat x: level 1 at side 0), or -1.
    std::array<std::array<std::int32_t, 2>, 3> Child;
  };

  /// The tree of a point set's hats.
  /// @throws std::length_error when it would have 2^31 nodes or more.
  explicit HatTree(const Layout& layout);

  const std::vector<Node>& GetNodes() const { return this->Nodes; }
  /// Per node, the index of its hat's coefficient, or -1 for a path hat the set lacks.
  const std::vector<std::int64_t>& GetCoefficientIndices() const { return this->Coefficients; }
  /// The coarsest nodes, z slowest, x fastest: the hat (1, 1, 1) without boundary; with boundary
  /// the eight products of boundary hats (slot 0 is 1 - x, slot 1 is x), -1 where absent.
  const std::vector<std::int32_t>& GetRoots() const { return this->Roots; }
  /// Nodes [0, this) are the coarse part (every hat of a level sum up to some bound).
  std::int32_t GetNumberOfCoarseNodes() const { return this->CoarseNodes; }
  /// Nodes on paths that the set lacks (zero for a hierarchically closed set).
  std::int64_t GetNumberOfPathNodes() const { return this->PathNodes; }
  double GetBytes() const
  {
    return static_cast<double>((sizeof(Node) + sizeof(std::int64_t)) * this->Nodes.size());
  }

private:
  std::vector<Node> Nodes;
  std::vector<std::int64_t> Coefficients;
  std::vector<std::int32_t> Roots;
  std::int64_t PathNodes = 0;
  std::int32_t CoarseNodes = 0;
};

} // namespace sparsegrid

#endif
