// The preview proxy against the grid's own evaluator: at its nodes it holds the interpolant's
// values, and where the grid is no finer than the proxy it is the interpolant everywhere (every
// hat of levels <= m is trilinear in each cell of the level-m full grid); rays through it then
// give the direct path's image.
#include "TestGrids.h"
#include "sgEvaluator.h"
#include "sgProxyGrid.h"
#include "sgRayCaster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace sparsegrid;

namespace
{
/// Largest |value| of the grid at random points: the scale of float rounding.
double Scale(const SparseGrid& grid)
{
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Evaluator eval(grid);
  double scale = 0.0;
  for (int k = 0; k < 200; ++k)
    scale =
      std::max(scale, std::abs(eval.Evaluate(uniform(random), uniform(random), uniform(random))));
  return scale;
}

/// Every node of the proxy against the evaluator there.
void ExpectNodeValues(const SparseGrid& grid, int level)
{
  const ProxyGrid proxy(grid, level);
  ASSERT_EQ(proxy.GetLevel(), std::min(level, grid.GetLayout().GetFinestLevel()));
  const Evaluator eval(grid);
  const std::int64_t n = proxy.GetNodesPerAxis();
  ASSERT_EQ(n, (std::int64_t(1) << proxy.GetLevel()) + 1);
  const double tolerance = 1e-6 * Scale(grid);
  const Bounds& b = grid.GetBounds();
  auto world = [&](int a, std::int64_t i)
  {
    return b[2 * a] +
      (b[2 * a + 1] - b[2 * a]) * static_cast<double>(i) / static_cast<double>(n - 1);
  };
  for (std::int64_t k = 0; k < n; ++k)
    for (std::int64_t j = 0; j < n; ++j)
      for (std::int64_t i = 0; i < n; ++i)
        ASSERT_NEAR(
          proxy.NodeValue(i, j, k), eval.Evaluate(world(0, i), world(1, j), world(2, k)), tolerance)
          << "node " << i << " " << j << " " << k;
}
} // namespace

TEST(ProxyGrid, NodesHoldTheInterpolantOfARegularGrid)
{
  for (bool boundary : { false, true })
    for (int level : { 3, 5 })
      ExpectNodeValues(testgrids::RandomGrid(8, boundary, 11), level);
}

TEST(ProxyGrid, NodesHoldTheInterpolantOfAdaptiveGrids)
{
  const double spot[3] = { 0.31, 0.52, 0.77 };
  for (bool boundary : { false, true })
    for (bool region : { false, true })
      ExpectNodeValues(testgrids::AdaptiveGrid(boundary, region, spot, 5), 5);
}

TEST(ProxyGrid, AGridNoFinerThanTheProxyIsItsOwnTrilinearInterpolant)
{
  for (bool boundary : { false, true })
  {
    const SparseGrid grid = testgrids::RandomGrid(5, boundary, 7);
    const ProxyGrid proxy(grid); // level 8 asked, the grid's 5 used
    ASSERT_EQ(proxy.GetLevel(), 5);
    std::mt19937 random(9);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::vector<double> xyz(3 * 500);
    for (double& v : xyz)
      v = uniform(random);
    std::vector<double> got(500), want(500);
    proxy.Evaluate(xyz.data(), 500, got.data());
    Evaluator(grid).Evaluate(xyz.data(), 500, want.data());
    const double tolerance = 1e-6 * Scale(grid);
    for (int k = 0; k < 500; ++k)
      ASSERT_NEAR(got[k], want[k], tolerance) << k;
  }
}

TEST(ProxyGrid, GradientsOfALinearFunctionAreExact)
{
  // 1 + 2x - 3y + 0.5z is in every boundary grid: the central differences give its slopes, also
  // on the faces (one-sided there) and outside the box (clamped: the face's values).
  const SparseGrid grid = SparseGrid::FromFunction(
    4,
    [](const double* p, std::int64_t count, double* v)
    {
      for (std::int64_t k = 0; k < count; ++k)
        v[k] = 1.0 + 2.0 * p[3 * k] - 3.0 * p[3 * k + 1] + 0.5 * p[3 * k + 2];
    },
    { -1, 1, -1, 1, -1, 1 }, true);
  const ProxyGrid proxy(grid);
  const std::vector<double> xyz = { 0.1, -0.37, 0.66, -1.0, 1.0, 0.0, 0.999, 0.5, -0.999 };
  std::vector<double> gradients(9), values(3);
  proxy.Gradient(xyz.data(), 3, gradients.data());
  proxy.Evaluate(xyz.data(), 3, values.data());
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(
      values[k], 1.0 + 2.0 * xyz[3 * k] - 3.0 * xyz[3 * k + 1] + 0.5 * xyz[3 * k + 2], 1e-6);
    EXPECT_NEAR(gradients[3 * k], 2.0, 1e-5);
    EXPECT_NEAR(gradients[3 * k + 1], -3.0, 1e-5);
    EXPECT_NEAR(gradients[3 * k + 2], 0.5, 1e-5);
  }
  const double outside[3] = { 3.0, 0.0, 0.0 };
  double value;
  proxy.Evaluate(outside, 1, &value);
  EXPECT_NEAR(value, 3.0, 1e-6);
}

TEST(ProxyGrid, MemoryAndLevelsAreChecked)
{
  const SparseGrid grid = testgrids::RandomGrid(9, true, 1);
  const ProxyGrid proxy(grid, 6);
  EXPECT_EQ(proxy.GetMemoryBytes(), 4.0 * 65 * 65 * 65 + sizeof(BlockTable::Block) * 8 * 8 * 8);
  EXPECT_THROW(ProxyGrid(grid, 0), std::invalid_argument);
  EXPECT_THROW(ProxyGrid(grid, 11), std::invalid_argument);
}

TEST(ProxyGrid, RaysThroughAnExactProxyGiveTheDirectImage)
{
  // The proxy of a grid no finer than it is the interpolant, so its values along the rays, and
  // the images made of them, are the direct path's up to float rounding (its gradients are
  // central differences, which shading would show).
  const SparseGrid grid = testgrids::RandomGrid(5, true, 2);
  RenderSettings settings;
  settings.Transfer.Min = -0.5;
  settings.Transfer.Max = 0.5;
  settings.Transfer.UnitDistance = 0.5;
  settings.Transfer.Table = { { 0, 0, 1, 0 }, { 1, 0.5, 0, 0.6 }, { 1, 1, 1, 0.9 } };
  const RayCamera camera{
    { 0.55, 0.0, 0.1, 0.0, 0.05, 0.5, -0.2, 0.0, -0.1, 0.2, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0 }, 24, 20
  };
  std::vector<std::int64_t> pixels(24 * 20);
  for (std::size_t k = 0; k < pixels.size(); ++k)
    pixels[k] = static_cast<std::int64_t>(k);
  for (RenderMode mode :
    { RenderMode::EmissionAbsorption, RenderMode::XRay, RenderMode::MaximumIntensity })
  {
    settings.Mode = mode;
    std::vector<float> images[2], depth(pixels.size());
    for (EvaluationMethod method : { EvaluationMethod::Direct, EvaluationMethod::Proxy })
    {
      settings.Evaluation = method;
      const RayCaster caster(grid, settings);
      ASSERT_EQ(caster.UsesProxy(), method == EvaluationMethod::Proxy);
      RayStatistics stats;
      std::vector<float>& rgba = images[method == EvaluationMethod::Proxy];
      rgba.assign(4 * pixels.size(), 0.0f);
      caster.Render(camera, pixels.data(), static_cast<std::int64_t>(pixels.size()), rgba.data(),
        depth.data(), nullptr, 1, stats);
    }
    double lit = 0.0;
    for (std::size_t k = 0; k < images[0].size(); ++k)
    {
      ASSERT_NEAR(images[0][k], images[1][k], 2e-3) << RenderModeName(mode) << " " << k;
      lit += images[0][k];
    }
    EXPECT_GT(lit, 10.0) << RenderModeName(mode); // the view shows the volume
  }
}

TEST(ProxyGrid, JumpingOverEmptyBricksChangesNoPixel)
{
  // A blob in an empty box, its opacity zero below 0.2: most bricks are skipped, in dvr by their
  // bounds and in mip below the maximum so far; the images are those of every sample evaluated.
  const SparseGrid grid = SparseGrid::FromFunction(
    6,
    [](const double* p, std::int64_t count, double* v)
    {
      for (std::int64_t k = 0; k < count; ++k)
      {
        const double x = p[3 * k] - 0.2, y = p[3 * k + 1] + 0.1, z = p[3 * k + 2];
        v[k] = std::exp(-(x * x + y * y + z * z) / 0.08);
      }
    },
    { -1, 1, -1, 1, -1, 1 }, true);
  RenderSettings settings;
  settings.Evaluation = EvaluationMethod::Proxy;
  settings.Transfer.Table = { { 0, 0, 0, 0 }, { 0, 0, 0, 0 }, { 1, 0.6f, 0.2f, 0.5f },
    { 1, 1, 1, 0.9f } };
  settings.Transfer.UnitDistance = 0.2;
  const RayCamera camera{
    { 0.55, 0.0, 0.1, 0.0, 0.05, 0.5, -0.2, 0.0, -0.1, 0.2, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0 }, 32, 32
  };
  std::vector<std::int64_t> pixels(32 * 32);
  for (std::size_t k = 0; k < pixels.size(); ++k)
    pixels[k] = static_cast<std::int64_t>(k);
  for (RenderMode mode : { RenderMode::EmissionAbsorption, RenderMode::MaximumIntensity })
  {
    settings.Mode = mode;
    std::vector<float> images[2], depths[2];
    std::int64_t evaluated[2];
    for (bool skip : { false, true })
    {
      settings.SkipEmptySpace = skip;
      const RayCaster caster(grid, settings);
      RayStatistics stats;
      images[skip].assign(4 * pixels.size(), 0.0f);
      depths[skip].assign(pixels.size(), 0.0f);
      caster.Render(camera, pixels.data(), static_cast<std::int64_t>(pixels.size()),
        images[skip].data(), depths[skip].data(), nullptr, 2, stats);
      evaluated[skip] = stats.Samples;
    }
    EXPECT_EQ(images[0], images[1]) << RenderModeName(mode);
    EXPECT_EQ(depths[0], depths[1]) << RenderModeName(mode);
    // dvr skips most samples; mip those behind the blob's maximum.
    EXPECT_LT(
      evaluated[1], mode == RenderMode::EmissionAbsorption ? evaluated[0] / 2 : evaluated[0])
      << RenderModeName(mode);
  }
}
