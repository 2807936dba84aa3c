// Adaptive grids (point sets): layout, evaluation, gradients and hierarchization against the
// regular embedding and the plain reference evaluator.
#include "PointSetBuilders.h"
#include "ReferenceEvaluator.h"
#include "sgEmbedding.h"
#include "sgEvaluator.h"
#include "sgHatTree.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>

using namespace sparsegrid;
using namespace sparsegrid::pointsets;

namespace
{
HierarchicalPoint Point(std::array<int, 3> level, std::array<std::int64_t, 3> index)
{
  return { level, index };
}

/// Every hat of the regular grid of `level`, in storage order.
std::vector<HierarchicalPoint> RegularPoints(int level, bool boundary)
{
  std::vector<HierarchicalPoint> points;
  ForEachPoint(Layout(level, boundary),
    [&](std::int64_t, const HierarchicalPoint& p) { points.push_back(p); });
  return points;
}

/// Hats of `points` with one surplus each, drawn in [-1, 1].
std::vector<double> RandomSurpluses(std::size_t count, unsigned seed)
{
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> alpha(count);
  for (double& a : alpha)
    a = uniform(engine);
  return alpha;
}

/// Unit points near the refined spots and at random, with some on the finest nodes' planes.
std::vector<double> SamplePoints(const std::vector<double>& spots, int top, unsigned seed)
{
  std::vector<double> xyz = reference::RandomPoints(600, seed);
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> near(-1.0, 1.0);
  for (std::size_t s = 0; s < spots.size(); s += 3)
    for (int k = 0; k < 300; ++k)
      for (int d = 0; d < 3; ++d)
      {
        const double spread = std::ldexp(1.0, -(k % top));
        xyz.push_back(std::clamp(spots[s + d] + spread * near(engine), 0.0, 1.0));
      }
  for (std::size_t k = 0; k < xyz.size(); k += 9)
    xyz[k] = std::ldexp(std::round(std::ldexp(xyz[k], top)), -top); // on a plane x = m 2^-top
  return xyz;
}

void ExpectRelative(double ours, double theirs, double scale, double tolerance, const char* what)
{
  EXPECT_LE(std::abs(ours - theirs), tolerance * scale) << what << ": " << ours << " vs " << theirs;
}
} // namespace

TEST(PointSet, AWholeRegularGridBecomesThatRegularGrid)
{
  for (const bool boundary : { false, true })
  {
    std::vector<HierarchicalPoint> points = RegularPoints(5, boundary);
    std::reverse(points.begin(), points.end());
    std::vector<std::int64_t> position;
    const Layout layout = Layout::FromPoints(points, boundary, position);
    ASSERT_TRUE(layout.IsRegular());
    EXPECT_EQ(layout.GetLevel(), 5);
    EXPECT_EQ(layout.GetNumberOfPoints(), Layout::CountPoints(5, boundary));
    for (std::size_t k = 0; k < points.size(); ++k)
      EXPECT_EQ(position[k], static_cast<std::int64_t>(points.size() - 1 - k));
  }
}

TEST(PointSet, HatsAreStoredOnceAndFound)
{
  std::vector<HierarchicalPoint> all = RegularPoints(7, true);
  std::vector<HierarchicalPoint> points, absent;
  std::mt19937_64 engine(4);
  for (const HierarchicalPoint& p : all)
    (engine() % 3 == 0 ? absent : points).push_back(p);
  std::vector<std::int64_t> position;
  const Layout layout = Layout::FromPoints(points, true, position);
  ASSERT_FALSE(layout.IsRegular());
  EXPECT_THROW(layout.GetLevel(), std::logic_error);
  EXPECT_EQ(layout.GetNumberOfPoints(), static_cast<std::int64_t>(points.size()));
  EXPECT_FALSE(layout.IsClosed());
  EXPECT_EQ(layout.GetMaxLevels(), (std::array<int, 3>{ 7, 7, 7 }));
  std::set<std::int64_t> taken(position.begin(), position.end());
  EXPECT_EQ(taken.size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k)
  {
    ASSERT_EQ(layout.Find(points[k]), position[k]);
    const HierarchicalPoint back = layout.Point(position[k]);
    EXPECT_EQ(back.Level, points[k].Level);
    EXPECT_EQ(back.Index, points[k].Index);
    double unit[3];
    layout.UnitPoint(position[k], unit);
    for (int d = 0; d < 3; ++d)
      EXPECT_EQ(unit[d], std::ldexp(double(points[k].Index[d]), -points[k].Level[d]));
  }
  for (const HierarchicalPoint& p : absent)
    EXPECT_EQ(layout.Find(p), -1);
  // The hat sets, then the tree: a 24-byte node and an 8-byte index per hat and per hat missing
  // on a path.
  const HatTree& tree = layout.GetHatTree();
  EXPECT_EQ(tree.GetBytes(), 32.0 * static_cast<double>(tree.GetNodes().size()));
  EXPECT_EQ(static_cast<std::int64_t>(tree.GetNodes().size()),
    layout.GetNumberOfPoints() + tree.GetNumberOfPathNodes());
  EXPECT_GT(layout.GetIndexBytes() - tree.GetBytes(), 0.0);
  EXPECT_LE(layout.GetIndexBytes() - tree.GetBytes(), 28.0 * points.size());
}

TEST(PointSet, ClosednessNamesTheFirstOrphan)
{
  std::vector<std::int64_t> position;
  // A chain along x: (1,1,1), (2,1,1) index 3, (3,1,1) index 5: closed.
  std::vector<HierarchicalPoint> chain = { Point({ 1, 1, 1 }, { 1, 1, 1 }),
    Point({ 2, 1, 1 }, { 3, 1, 1 }), Point({ 3, 1, 1 }, { 5, 1, 1 }) };
  EXPECT_TRUE(Layout::FromPoints(chain, false, position).IsClosed());
  // Index 7 of level 3 lies under index 3 of level 2: present, so still closed.
  chain.push_back(Point({ 3, 1, 1 }, { 7, 1, 1 }));
  EXPECT_TRUE(Layout::FromPoints(chain, false, position).IsClosed());
  // Index 1 of level 3 lies under index 1 of level 2, which is missing.
  chain.push_back(Point({ 3, 1, 1 }, { 1, 1, 1 }));
  const Layout open = Layout::FromPoints(chain, false, position);
  EXPECT_FALSE(open.IsClosed());
  EXPECT_EQ(open.FindOrphan(), position.back());
  // With boundary, level 1 needs both boundary hats.
  const std::vector<HierarchicalPoint> noBoundaryHats = { Point({ 1, 1, 1 }, { 1, 1, 1 }) };
  EXPECT_TRUE(Layout::FromPoints(noBoundaryHats, false, position).IsClosed());
  EXPECT_FALSE(Layout::FromPoints(noBoundaryHats, true, position).IsClosed());
}

TEST(PointSet, BadPointsAreNamed)
{
  auto message = [](std::vector<HierarchicalPoint> points, std::vector<double> alpha, bool boundary)
  {
    try
    {
      SparseGrid::FromPoints(points, alpha, UnitBounds, boundary);
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({ Point({ 31, 1, 1 }, { 1, 1, 1 }) }, { 1.0 }, false),
    "point 0 (level 31 1 1, index 1 1 1): along x level 31 is outside [1, 30]");
  EXPECT_EQ(message({ Point({ 1, 2, 1 }, { 1, 5, 1 }) }, { 1.0 }, false),
    "point 0 (level 1 2 1, index 1 5 1): along y index 5 is not a hat of level 2 (an odd index "
    "in 1 .. 2^level - 1)");
  EXPECT_EQ(message({ Point({ 1, 1, 0 }, { 1, 1, 1 }) }, { 1.0 }, false),
    "point 0 (level 1 1 0, index 1 1 1): along z level 0 is outside [1, 30] (level 0 is the "
    "boundary, which this grid has not)");
  EXPECT_EQ(message({ Point({ 2, 1, 1 }, { 3, 1, 1 }), Point({ 1, 1, 1 }, { 1, 1, 1 }),
                      Point({ 2, 1, 1 }, { 3, 1, 1 }) },
              { 1.0, 2.0, 3.0 }, false),
    "point 2 (level 2 1 1, index 3 1 1) repeats point 0");
  EXPECT_EQ(message({ Point({ 1, 1, 1 }, { 1, 1, 1 }) }, { NAN }, false),
    "the surplus of point 0 (level 1 1 1, index 1 1 1) is NaN");
  EXPECT_EQ(
    message({ Point({ 1, 1, 1 }, { 1, 1, 1 }) }, { 1.0, 2.0 }, false), "1 points but 2 surpluses");
  EXPECT_EQ(message({}, {}, false), "a sparse grid needs at least one point");
}

TEST(PointSet, EvaluationAndGradientEqualTheEmbedding)
{
  for (const bool boundary : { false, true })
  {
    std::vector<HierarchicalPoint> points;
    std::mt19937_64 engine(9);
    for (const HierarchicalPoint& p : RegularPoints(8, boundary))
      if (engine() % 4 == 0)
        points.push_back(p);
    const Bounds box = { -1.5, 2.0, 0.25, 0.75, 3.0, 7.0 };
    const SparseGrid grid =
      SparseGrid::FromPoints(points, RandomSurpluses(points.size(), 2), box, boundary);
    const SparseGrid regular = EmbedGrid(grid, "");
    ASSERT_TRUE(regular.IsRegular());
    std::vector<double> xyz = SamplePoints({ 0.3, 0.6, 0.2 }, 8, 5);
    for (std::size_t k = 0; k < xyz.size(); ++k)
      xyz[k] = box[2 * (k % 3)] + xyz[k] * (box[2 * (k % 3) + 1] - box[2 * (k % 3)]);
    const std::int64_t count = static_cast<std::int64_t>(xyz.size() / 3);
    std::vector<double> ours(count), theirs(count), gradOurs(3 * count), gradTheirs(3 * count);
    Evaluator(grid).Evaluate(xyz.data(), count, ours.data());
    Evaluator(regular).Evaluate(xyz.data(), count, theirs.data());
    Evaluator(grid).Gradient(xyz.data(), count, gradOurs.data());
    Evaluator(regular).Gradient(xyz.data(), count, gradTheirs.data());
    // Truncated alike: the embedding's extra subspaces are zero and drop first, for free.
    const Evaluator truncated(grid, 0.5), truncatedEmbedding(regular, 0.5);
    ASSERT_GT(truncated.GetDroppedBound(), 0.0) << "nothing dropped: truncation is not tested";
    EXPECT_EQ(truncated.GetDroppedBound(), truncatedEmbedding.GetDroppedBound());
    std::vector<double> cut(count), cutEmbedding(count);
    truncated.Evaluate(xyz.data(), count, cut.data());
    truncatedEmbedding.Evaluate(xyz.data(), count, cutEmbedding.data());
    for (std::int64_t k = 0; k < count; ++k)
    {
      ExpectRelative(ours[k], theirs[k], 1.0, 1e-13, "value");
      ExpectRelative(cut[k], cutEmbedding[k], 1.0, 1e-13, "truncated value");
      for (int d = 0; d < 3; ++d)
        ExpectRelative(gradOurs[3 * k + d], gradTheirs[3 * k + d], 1.0, 1e-11, "gradient");
    }
  }
}

TEST(PointSet, ClosedSetsDescendToTheValuesAndGradientsOfTheEmbedding)
{
  // Closed sets are evaluated by descending through the hats present at a point; the embedding
  // sums its dense subspaces. Also with truncation: the descent passes dropped subspaces.
  for (const bool boundary : { false, true })
  {
    std::set<PointKey> set;
    const double a[3] = { 0.3, 0.72, 0.45 }, b[3] = { 0.81, 0.2, 0.6 };
    AddClosedPointSource(a, 10, boundary, set);
    AddClosedPointSource(b, 6, boundary, set);
    const std::vector<HierarchicalPoint> points = ToPoints(set);
    const SparseGrid grid =
      SparseGrid::FromPoints(points, RandomSurpluses(points.size(), 12), UnitBounds, boundary);
    ASSERT_TRUE(grid.GetLayout().IsClosed());
    const SparseGrid regular = EmbedGrid(grid, "");
    const std::vector<double> xyz = SamplePoints({ a[0], a[1], a[2], b[0], b[1], b[2] }, 10, 13);
    const std::int64_t count = static_cast<std::int64_t>(xyz.size() / 3);
    for (const double eps : { 0.0, 0.5 })
    {
      const Evaluator ours(grid, eps), theirs(regular, 0.0);
      std::vector<double> v(count), w(count), g(3 * count), h(3 * count);
      ours.Evaluate(xyz.data(), count, v.data());
      theirs.Evaluate(xyz.data(), count, w.data());
      ours.Gradient(xyz.data(), count, g.data());
      theirs.Gradient(xyz.data(), count, h.data());
      EXPECT_LE(ours.GetDroppedBound(), eps);
      if (eps > 0.0)
      {
        EXPECT_GT(ours.GetDroppedBound(), 0.0) << "nothing dropped: the bound is not tested";
      }
      for (std::int64_t k = 0; k < count; ++k)
      {
        ExpectRelative(
          v[k], w[k], 1.0, eps > 0.0 ? ours.GetDroppedBound() + 1e-13 : 1e-13, "value");
        if (eps == 0.0)
          for (int d = 0; d < 3; ++d)
            ExpectRelative(g[3 * k + d], h[3 * k + d], 1.0, 1e-10, "gradient");
      }
    }
  }
}

TEST(PointSet, DeepPointSourceEvaluatesAsTheDefinition)
{
  // Refined 24 levels deep around two spots: the embedding (level 24) would not fit in memory.
  for (const bool boundary : { false, true })
  {
    const std::vector<double> spots = { 0.3141, 0.5926, 0.5358, 0.9, 0.1, 0.77 };
    std::set<PointKey> set;
    AddClosedPointSource(&spots[0], 24, boundary, set);
    AddClosedPointSource(&spots[3], 12, boundary, set);
    const std::vector<HierarchicalPoint> points = ToPoints(set);
    const SparseGrid grid =
      SparseGrid::FromPoints(points, RandomSurpluses(points.size(), 3), UnitBounds, boundary);
    EXPECT_TRUE(grid.GetLayout().IsClosed());
    EXPECT_EQ(grid.GetLayout().GetMaxLevels(), (std::array<int, 3>{ 24, 24, 24 }));
    const std::vector<double> xyz = SamplePoints(spots, 24, 6);
    const std::int64_t count = static_cast<std::int64_t>(xyz.size() / 3);
    std::vector<double> ours(count);
    Evaluator(grid).Evaluate(xyz.data(), count, ours.data());
    for (std::int64_t k = 0; k < count; ++k)
      ExpectRelative(ours[k], reference::Evaluate(grid, &xyz[3 * k]), 1.0, 1e-12, "value");
  }
}

TEST(PointSet, HierarchizationInterpolatesClosedAndOpenSets)
{
  for (const bool boundary : { false, true })
  {
    std::set<PointKey> set;
    const double a[3] = { 0.71, 0.23, 0.4 }, b[3] = { 0.05, 0.5, 0.93 };
    AddClosedPointSource(a, 14, boundary, set);
    AddClosedPointSource(b, 9, boundary, set);
    std::vector<HierarchicalPoint> closed = ToPoints(set);
    std::vector<HierarchicalPoint> open;
    for (std::size_t k = 0; k < closed.size(); ++k)
      if (k % 5 != 2)
        open.push_back(closed[k]);
    for (const auto* points : { &closed, &open })
    {
      SparseGrid grid = SparseGrid::FromPoints(
        *points, std::vector<double>(points->size(), 0.0), UnitBounds, boundary);
      EXPECT_EQ(grid.GetLayout().IsClosed(), points == &closed);
      const std::int64_t count = grid.GetNumberOfPoints();
      std::vector<double> xyz(3 * count), nodal(count);
      grid.WorldPoints(0, count, xyz.data());
      reference::SmoothBump(xyz.data(), count, nodal.data());
      for (std::int64_t k = 0; k < count; ++k)
        nodal[k] += 0.25 + xyz[3 * k]; // not zero on the boundary
      std::copy(nodal.begin(), nodal.end(), grid.GetCoefficients());
      grid.Hierarchize();
      // The interpolation property, by the plain reference evaluator.
      for (std::int64_t k = 0; k < count; k += 7)
        ExpectRelative(reference::Evaluate(grid, &xyz[3 * k]), nodal[k], 1.0, 1e-12, "node");
      grid.Dehierarchize();
      for (std::int64_t k = 0; k < count; ++k)
        ExpectRelative(grid.GetCoefficients()[k], nodal[k], 1.0, 1e-12, "dehierarchized");
    }
  }
}

TEST(PointSet, ClosedSetsDehierarchizeAsTheirEmbedding)
{
  // The unidirectional principle on the point set against the regular grid's poles: the
  // embedding (zero surpluses at the extra hats) has the same nodal values at the set's nodes.
  std::set<PointKey> set;
  const double a[3] = { 0.61, 0.37, 0.12 };
  AddClosedPointSource(a, 7, true, set);
  const std::vector<HierarchicalPoint> points = ToPoints(set);
  SparseGrid grid =
    SparseGrid::FromPoints(points, RandomSurpluses(points.size(), 8), UnitBounds, true);
  SparseGrid regular = EmbedGrid(grid, "");
  const std::vector<double> surpluses(
    grid.GetCoefficients(), grid.GetCoefficients() + grid.GetNumberOfPoints());
  grid.Dehierarchize();
  regular.Dehierarchize();
  for (std::int64_t k = 0; k < grid.GetNumberOfPoints(); ++k)
  {
    const std::int64_t r = regular.GetLayout().Find(grid.GetLayout().Point(k));
    ExpectRelative(grid.GetCoefficients()[k], regular.GetCoefficients()[r], 1.0, 1e-13, "nodal");
  }
  grid.Hierarchize();
  for (std::int64_t k = 0; k < grid.GetNumberOfPoints(); ++k)
    ExpectRelative(grid.GetCoefficients()[k], surpluses[k], 1.0, 1e-13, "round trip");
}

namespace
{
/// Appends the nodes in the order a descent visits them, checking that children exist only along
/// the axes a path may still raise.
void VisitingOrder(
  const HatTree& tree, std::int32_t node, int axis, std::vector<std::int32_t>& order)
{
  order.push_back(node);
  const HatTree::Node& n = tree.GetNodes()[static_cast<std::size_t>(node)];
  for (int d = 0; d < axis; ++d)
    EXPECT_EQ(n.Child[d][0] & n.Child[d][1], -1) << "a child along an axis its path has passed";
  std::vector<int> axes;
  for (int d = axis + 1; d < 3; ++d)
    axes.push_back(d);
  if (axis >= 0)
    axes.push_back(axis);
  for (const int d : axes)
    for (const std::int32_t child : n.Child[d])
      if (child >= 0)
        VisitingOrder(tree, child, d, order);
}
} // namespace

TEST(HatTree, ClosedSetsHaveOneNodePerHatCoarsePartFirstEachInVisitingOrder)
{
  for (const bool boundary : { false, true })
  {
    std::set<PointKey> set;
    std::mt19937_64 engine(21);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int k = 0; k < 40; ++k)
    {
      const double spot[3] = { uniform(engine), uniform(engine), uniform(engine) };
      AddClosedPointSource(spot, 13, boundary, set);
    }
    std::vector<std::int64_t> position;
    const Layout layout = Layout::FromPoints(ToPoints(set), boundary, position);
    ASSERT_TRUE(layout.IsClosed());
    const HatTree& tree = layout.GetHatTree();
    const auto nodes = static_cast<std::int32_t>(tree.GetNodes().size());
    EXPECT_EQ(tree.GetNumberOfPathNodes(), 0);
    ASSERT_EQ(nodes, layout.GetNumberOfPoints());
    // Every coefficient once.
    std::vector<int> seen(tree.GetNodes().size(), 0);
    for (const std::int64_t k : tree.GetCoefficientIndices())
      ++seen[static_cast<std::size_t>(k)];
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size()));
    // Both parts are there, and in visiting order each part's nodes come in numerical order.
    const std::int32_t coarse = tree.GetNumberOfCoarseNodes();
    EXPECT_GT(coarse, 1000);
    EXPECT_LE(coarse, 8192);
    EXPECT_LT(coarse, nodes);
    EXPECT_EQ(tree.GetRoots().size(), boundary ? 8u : 1u);
    std::vector<std::int32_t> order;
    for (const std::int32_t root : tree.GetRoots())
      if (root >= 0)
        VisitingOrder(tree, root, -1, order);
    ASSERT_EQ(static_cast<std::int32_t>(order.size()), nodes);
    std::int32_t nextCoarse = 0, nextFine = coarse;
    for (const std::int32_t n : order)
      EXPECT_EQ(n, n < coarse ? nextCoarse++ : nextFine++);
  }
  EXPECT_THROW(Layout(4, false).GetHatTree(), std::logic_error);
}

TEST(HatTree, ALoneDeepHatHangsFromItsPathAndEvaluatesAsTheDefinition)
{
  // One hat of levels (24, 5, 17): its path raises x from level 1 (or the boundary hat x) to 24,
  // then y to 5, then z to 17, every node but the last one a hat the set lacks.
  for (const bool boundary : { false, true })
  {
    const std::array<int, 3> level = { 24, 5, 17 };
    const std::array<std::int64_t, 3> index = { (std::int64_t(1) << 24) - 77, 13, 40001 };
    const SparseGrid grid =
      SparseGrid::FromPoints({ Point(level, index) }, { 2.5 }, UnitBounds, boundary);
    const HatTree& tree = grid.GetLayout().GetHatTree();
    const std::int64_t nodes = boundary ? 1 + 24 + 5 + 17 : 1 + 23 + 4 + 16;
    EXPECT_EQ(static_cast<std::int64_t>(tree.GetNodes().size()), nodes);
    EXPECT_EQ(tree.GetNumberOfPathNodes(), nodes - 1);
    std::vector<double> xyz = reference::RandomPoints(200, 8);
    std::mt19937_64 engine(8);
    std::uniform_real_distribution<double> near(-1.0, 1.0);
    for (int k = 0; k < 300; ++k) // inside the hat's support, at every scale
      for (int d = 0; d < 3; ++d)
        xyz.push_back(std::ldexp(static_cast<double>(index[d]) + near(engine), -level[d]));
    const std::int64_t count = static_cast<std::int64_t>(xyz.size() / 3);
    std::vector<double> ours(count);
    Evaluator(grid).Evaluate(xyz.data(), count, ours.data());
    int inside = 0;
    for (std::int64_t k = 0; k < count; ++k)
    {
      const double exact = reference::Evaluate(grid, &xyz[3 * k]);
      inside += exact != 0.0;
      ExpectRelative(ours[k], exact, 2.5, 1e-14, "value");
    }
    EXPECT_GT(inside, 250) << "the points miss the hat: nothing is tested";
  }
}
