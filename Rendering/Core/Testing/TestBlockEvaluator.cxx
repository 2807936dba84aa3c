// Direct evaluation under a level-of-detail table against the grid's own evaluator (bit for bit
// without truncation) and against a plain sum of the subspaces each block keeps; the direct path's
// empty-space skipping leaves images unchanged.
#include "ReferenceEvaluator.h"
#include "TestGrids.h"
#include "sgBlockEvaluator.h"
#include "sgRayCaster.h"
#include "sgScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

using namespace sparsegrid;

namespace
{
constexpr int B = 3; // 8^3 blocks

/// World points on [-1, 1]^3: random ones, points on block faces and corners, outside, NaN.
std::vector<double> Points(unsigned seed)
{
  std::vector<double> xyz = reference::RandomPoints(400, seed);
  for (double& v : xyz)
    v = 2.0 * v - 1.0;
  for (double face : { -1.0, -0.75, 0.0, 0.25, 1.0 })
    xyz.insert(xyz.end(), { face, 0.3, -0.2, 0.1, face, face, face, face, face });
  xyz.insert(xyz.end(), { 1.5, 0.0, 0.0, std::nan(""), 0.0, 0.0 });
  return xyz;
}

/// Equal bit for bit (NaN equals NaN).
void ExpectSameBits(const std::vector<double>& a, const std::vector<double>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    ASSERT_EQ(0, std::memcmp(&a[k], &b[k], sizeof(double))) << what << " " << k;
}

/// The subspaces kept by the block of unit point u (faces belong to the block above).
std::set<int> KeptAt(const BlockTable& table, const double u[3])
{
  std::int64_t cell[3];
  const std::int64_t n = table.GetBlocksPerAxis();
  for (int d = 0; d < 3; ++d)
    cell[d] = std::min(n - 1, static_cast<std::int64_t>(std::floor(u[d] * static_cast<double>(n))));
  const auto& range =
    table
      .GetKeptSets()[static_cast<std::size_t>(table.GetBlock(cell[0], cell[1], cell[2]).KeptSet)];
  return { table.GetKept().begin() + range.first, table.GetKept().begin() + range.second };
}

/// Sum over the hats of the kept subspaces at unit point u, by the definition.
double KeptSum(const SparseGrid& grid, const std::set<int>& kept, const double u[3])
{
  double sum = 0.0;
  ForEachPoint(grid.GetLayout(),
    [&](std::int64_t k, const HierarchicalPoint& p)
    {
      if (!kept.count(grid.GetLayout().SubspaceOf(k)))
        return;
      double basis = 1.0;
      for (int d = 0; d < 3; ++d)
        basis *= reference::Hat(p.Level[d], p.Index[d], u[d]);
      sum += grid.GetCoefficients()[k] * basis;
    });
  return sum;
}

std::vector<std::pair<std::string, SparseGrid>> Grids()
{
  const double spot[3] = { 0.3141, 0.5926, 0.5358 };
  std::vector<std::pair<std::string, SparseGrid>> grids;
  grids.emplace_back("regular", testgrids::RandomGrid(6, true, 5));
  grids.emplace_back("closed point set", testgrids::AdaptiveGrid(true, false, spot, 6));
  grids.emplace_back("point set with orphans", testgrids::AdaptiveGrid(false, true, spot, 7));
  return grids;
}
} // namespace

TEST(BlockEvaluator, WithoutTruncationEqualsTheGridsEvaluatorBitForBit)
{
  for (const auto& [name, grid] : Grids())
    for (Truncation mode : { Truncation::Global, Truncation::Blockwise })
    {
      const BlockEvaluator blocks(grid, std::make_shared<const BlockTable>(grid, 0.0, mode, B));
      const Evaluator full(grid, 0.0, 1);
      const std::vector<double> xyz = Points(3);
      const std::int64_t n = static_cast<std::int64_t>(xyz.size() / 3);
      std::vector<double> expected(n), got(n), expectedGradient(3 * n), gotGradient(3 * n);
      full.Evaluate(xyz.data(), n, expected.data());
      blocks.Evaluate(xyz.data(), n, got.data());
      ExpectSameBits(expected, got, name.c_str());
      full.Gradient(xyz.data(), n, expectedGradient.data());
      blocks.Gradient(xyz.data(), n, gotGradient.data());
      ExpectSameBits(expectedGradient, gotGradient, name.c_str());
    }
}

TEST(BlockEvaluator, EachPointSumsTheSubspacesItsBlockKeeps)
{
  for (const auto& [name, grid] : Grids())
    for (Truncation mode : { Truncation::Global, Truncation::Blockwise })
    {
      const auto table = std::make_shared<const BlockTable>(grid, 0.15, mode, B);
      const BlockEvaluator blocks(grid, table);
      const Evaluator full(grid, 0.0, 1);
      std::vector<double> xyz = Points(4);
      xyz.resize(xyz.size() - 6); // finite points inside only
      const std::int64_t n = static_cast<std::int64_t>(xyz.size() / 3);
      std::vector<double> got(n), exact(n);
      blocks.Evaluate(xyz.data(), n, got.data());
      full.Evaluate(xyz.data(), n, exact.data());
      bool truncated = false;
      for (std::int64_t k = 0; k < n; ++k)
      {
        const double u[3] = { 0.5 * (xyz[3 * k] + 1.0), 0.5 * (xyz[3 * k + 1] + 1.0),
          0.5 * (xyz[3 * k + 2] + 1.0) };
        const double expected = KeptSum(grid, KeptAt(*table, u), u);
        ASSERT_NEAR(got[k], expected, 1e-12 * (1.0 + std::abs(expected))) << name << " " << k;
        EXPECT_LE(std::abs(got[k] - exact[k]), blocks.BlockAt(&xyz[3 * k]).DroppedBound + 1e-12)
          << name << " " << k;
        truncated = truncated || got[k] != exact[k];
      }
      EXPECT_TRUE(truncated) << name << ": eps must drop something for the test to mean anything";
    }
}

TEST(BlockEvaluator, BadKeptMasksAreRefused)
{
  const SparseGrid grid = testgrids::RandomGrid(3, false, 1);
  EXPECT_THROW(Evaluator(grid, std::vector<bool>(2, true), 0.0), std::invalid_argument);
}

namespace
{
/// A galaxy frame on the direct path: dvr transparent below 0.3 of the range, or mip.
std::vector<float> DirectFrame(
  const SparseGrid& grid, RenderMode mode, bool skip, double eps, std::int64_t& samples)
{
  RenderSettings settings;
  settings.Mode = mode;
  settings.Evaluation = EvaluationMethod::Direct;
  settings.SkipEmptySpace = skip;
  settings.Epsilon = eps;
  settings.Transfer.Min = 0.0;
  settings.Transfer.Max = 1.0;
  settings.Transfer.UnitDistance = 0.1;
  settings.Transfer.Table = { { 0, 0, 0, 0 }, { 0.2f, 0.4f, 1, 0 }, { 1, 0.8f, 0.3f, 0.8f } };
  const RayCaster caster(grid, settings);
  RayCamera camera;
  camera.Width = camera.Height = 24;
  camera.ViewProjection = { 0.55, 0.0, 0.1, 0.0, 0.05, 0.5, -0.2, 0.0, -0.1, 0.2, 0.5, 0.0, 0.0,
    0.0, 0.0, 1.0 };
  std::vector<std::int64_t> pixels(24 * 24);
  for (std::size_t k = 0; k < pixels.size(); ++k)
    pixels[k] = static_cast<std::int64_t>(k);
  std::vector<float> rgba(4 * pixels.size()), depth(pixels.size());
  RayStatistics stats;
  caster.Render(camera, pixels.data(), static_cast<std::int64_t>(pixels.size()), rgba.data(),
    depth.data(), nullptr, 2, stats);
  samples = stats.Samples;
  rgba.insert(rgba.end(), depth.begin(), depth.end());
  return rgba;
}
} // namespace

TEST(BlockEvaluator, DirectSkippingLeavesImagesUnchanged)
{
  const SparseGrid grid = MakeScene(Scene::Galaxy, 7);
  for (RenderMode mode : { RenderMode::EmissionAbsorption, RenderMode::MaximumIntensity })
    for (double eps : { 0.0, 1e-2 })
    {
      std::int64_t skipped = 0, all = 0;
      const std::vector<float> with = DirectFrame(grid, mode, true, eps, skipped);
      const std::vector<float> without = DirectFrame(grid, mode, false, eps, all);
      EXPECT_EQ(with, without) << "mode " << static_cast<int>(mode) << " eps " << eps;
      EXPECT_LT(skipped, all) << "skipping must have evaluated fewer samples";
    }
}
