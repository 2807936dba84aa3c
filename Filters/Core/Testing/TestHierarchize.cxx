#include "ReferenceEvaluator.h"
#include "sgEvaluator.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace sparsegrid;

namespace
{
const Bounds Shifted = { -2.0, 3.0, 10.0, 10.5, 1e3, 1e3 + 7.0 };

/// A field with non-zero boundary values, in world coordinates of Shifted.
void Wavy(const double* xyz, std::int64_t count, double* values)
{
  for (std::int64_t k = 0; k < count; ++k)
  {
    values[k] = 1.0 + std::sin(xyz[3 * k]) * std::cos(3 * xyz[3 * k + 1]) + 0.01 * xyz[3 * k + 2];
  }
}

std::vector<double> NodalValues(const SparseGrid& grid, const FieldFunction& f)
{
  std::vector<double> xyz(3 * grid.GetNumberOfPoints());
  grid.WorldPoints(0, grid.GetNumberOfPoints(), xyz.data());
  std::vector<double> values(grid.GetNumberOfPoints());
  f(xyz.data(), grid.GetNumberOfPoints(), values.data());
  return values;
}
} // namespace

TEST(Hierarchize, InterpolantReproducesNodalValues)
{
  for (bool boundary : { false, true })
  {
    for (int n = 1; n <= 10; ++n)
    {
      const FieldFunction f = boundary ? FieldFunction(Wavy) : FieldFunction(reference::SmoothBump);
      const Bounds bounds = boundary ? Shifted : UnitBounds;
      const SparseGrid grid = SparseGrid::FromFunction(n, f, bounds, boundary);
      std::vector<double> xyz(3 * grid.GetNumberOfPoints());
      grid.WorldPoints(0, grid.GetNumberOfPoints(), xyz.data());
      const std::vector<double> expected = NodalValues(grid, f);
      std::vector<double> got(grid.GetNumberOfPoints());
      Evaluator(grid).Evaluate(xyz.data(), grid.GetNumberOfPoints(), got.data());
      double worst = 0.0;
      for (std::size_t k = 0; k < got.size(); ++k)
      {
        worst =
          std::max(worst, std::abs(got[k] - expected[k]) / std::max(1.0, std::abs(expected[k])));
      }
      EXPECT_LE(worst, 1e-13) << "level " << n << " boundary " << boundary;
    }
  }
}

TEST(Hierarchize, DehierarchizeInvertsIt)
{
  for (bool boundary : { false, true })
  {
    SparseGrid grid = SparseGrid::FromFunction(9, Wavy, Shifted, boundary);
    const std::vector<double> nodal = NodalValues(grid, Wavy);
    grid.Dehierarchize(2);
    for (std::size_t k = 0; k < nodal.size(); ++k)
    {
      ASSERT_NEAR(grid.GetCoefficients()[k], nodal[k], 1e-13 * std::abs(nodal[k])) << k;
    }
  }
}

TEST(Hierarchize, SurplusesOfOneHatAreOneCoefficient)
{
  // The nodal values of a single basis function hierarchize to that function's unit surplus.
  SparseGrid grid(6);
  const Layout& layout = grid.GetLayout();
  const Subspace& s = layout.GetSubspaces()[layout.Find(3, 2, 1)];
  const std::int64_t target = s.Offset + 2 + s.Extent[0] * 1;
  for (std::int64_t k = 0; k < grid.GetNumberOfPoints(); ++k)
  {
    double unit[3];
    layout.UnitPoint(k, unit);
    grid.GetCoefficients()[k] =
      reference::Hat(3, 5, unit[0]) * reference::Hat(2, 3, unit[1]) * reference::Hat(1, 1, unit[2]);
  }
  grid.Hierarchize(1);
  for (std::int64_t k = 0; k < grid.GetNumberOfPoints(); ++k)
  {
    ASSERT_EQ(grid.GetCoefficients()[k], k == target ? 1.0 : 0.0) << k;
  }
}

TEST(Hierarchize, ThreadCountDoesNotChangeBits)
{
  const SparseGrid one = SparseGrid::FromFunction(10, Wavy, Shifted, true, "v", 1);
  const SparseGrid three = SparseGrid::FromFunction(10, Wavy, Shifted, true, "v", 3);
  EXPECT_EQ(std::memcmp(one.GetCoefficients(), three.GetCoefficients(),
              8 * static_cast<std::size_t>(one.GetNumberOfPoints())),
    0);
}

TEST(Hierarchize, FromNodalValuesEqualsFromFunction)
{
  const SparseGrid a = SparseGrid::FromFunction(7, Wavy, Shifted, true);
  const SparseGrid b = SparseGrid::FromNodalValues(7, NodalValues(a, Wavy), Shifted, true);
  EXPECT_EQ(std::memcmp(a.GetCoefficients(), b.GetCoefficients(),
              8 * static_cast<std::size_t>(a.GetNumberOfPoints())),
    0);
  EXPECT_THROW(
    SparseGrid::FromNodalValues(7, std::vector<double>(10), Shifted), std::invalid_argument);
}

TEST(Hierarchize, NonFiniteFunctionValuesAreRejected)
{
  auto bad = [](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
      values[k] = xyz[3 * k] > 0.7 ? std::nan("") : 1.0;
  };
  try
  {
    SparseGrid::FromFunction(5, bad);
    FAIL() << "NaN values must be refused";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("nan"), std::string::npos) << error.what();
  }
}
