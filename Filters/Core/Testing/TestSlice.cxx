#include "sgSlice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace sparsegrid;

namespace
{
const Bounds Cube = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };

double Dot(const Vector3& a, const Vector3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

bool Contains(const std::vector<Vector3>& points, const Vector3& p)
{
  return std::any_of(points.begin(), points.end(),
    [&](const Vector3& q)
    {
      return std::abs(p[0] - q[0]) < 1e-14 && std::abs(p[1] - q[1]) < 1e-14 &&
        std::abs(p[2] - q[2]) < 1e-14;
    });
}
} // namespace

TEST(Slice, PlaneThroughTheCentreWithADiagonalNormalIsTheRegularHexagon)
{
  const Vector3 n = { 1.0, 1.0, 1.0 };
  const std::vector<Vector3> polygon = ClipPlaneToBox(Cube, { 0.0, 0.0, 0.0 }, n);
  ASSERT_EQ(polygon.size(), 6u);
  for (const Vector3& p : { Vector3{ 1, -1, 0 }, Vector3{ 1, 0, -1 }, Vector3{ 0, 1, -1 },
         Vector3{ -1, 1, 0 }, Vector3{ -1, 0, 1 }, Vector3{ 0, -1, 1 } })
  {
    EXPECT_TRUE(Contains(polygon, p)) << p[0] << " " << p[1] << " " << p[2];
  }
  // Counterclockwise seen from the normal's tip: every turn has a positive normal component.
  for (std::size_t i = 0; i < polygon.size(); ++i)
  {
    const Vector3& a = polygon[i];
    const Vector3& b = polygon[(i + 1) % polygon.size()];
    const Vector3& c = polygon[(i + 2) % polygon.size()];
    const Vector3 ab = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const Vector3 bc = { c[0] - b[0], c[1] - b[1], c[2] - b[2] };
    const Vector3 turn = { ab[1] * bc[2] - ab[2] * bc[1], ab[2] * bc[0] - ab[0] * bc[2],
      ab[0] * bc[1] - ab[1] * bc[0] };
    EXPECT_GT(Dot(turn, n), 0.0);
  }
}

TEST(Slice, FacesEdgesAndMisses)
{
  // On a face: the face's four corners.
  EXPECT_EQ(ClipPlaneToBox(Cube, { 0.0, 0.0, 1.0 }, { 0.0, 0.0, 1.0 }).size(), 4u);
  // Through an edge only, through a corner only, or beside the box: no polygon.
  EXPECT_TRUE(ClipPlaneToBox(Cube, { 1.0, 1.0, 0.0 }, { 1.0, 1.0, 0.0 }).empty());
  EXPECT_TRUE(ClipPlaneToBox(Cube, { 1.0, 1.0, 1.0 }, { 1.0, 1.0, 1.0 }).empty());
  EXPECT_TRUE(ClipPlaneToBox(Cube, { 0.0, 0.0, 1.5 }, { 0.0, 0.0, 1.0 }).empty());
  EXPECT_EQ(MakeSliceMesh(Cube, { 0.0, 0.0, 1.5 }, { 0.0, 0.0, 1.0 }, 16).GetNumberOfPoints(), 0);
  // x + y + z = 2: a triangle.
  EXPECT_EQ(ClipPlaneToBox(Cube, { 1.0, 1.0, 0.0 }, { 1.0, 1.0, 1.0 }).size(), 3u);
}

TEST(Slice, AxisAlignedMeshIsAnExactLatticeOfQuads)
{
  const Bounds box = { 0.0, 4.0, -1.0, 1.0, 2.0, 3.0 };
  const SliceMesh mesh = MakeSliceMesh(box, { 1.0, 0.25, 2.5 }, { 0.0, -3.0, 0.0 }, 9);
  EXPECT_EQ(mesh.PointsU * mesh.PointsV, 9 * 3);
  EXPECT_EQ(mesh.GetNumberOfPoints(), 27);
  EXPECT_EQ(mesh.GetNumberOfCells(), 8 * 2);
  for (std::int64_t c = 0; c < mesh.GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(mesh.Offsets[c + 1] - mesh.Offsets[c], 4);
  }
  for (std::int64_t k = 0; k < mesh.GetNumberOfPoints(); ++k)
  {
    const double* p = &mesh.Points[3 * k];
    EXPECT_EQ(p[1], 0.25);
    EXPECT_EQ(p[0] * 2.0, std::round(p[0] * 2.0)); // x = 0, 0.5, ..., 4 exactly
    EXPECT_EQ(p[2] * 2.0, std::round(p[2] * 2.0)); // z = 2, 2.5, 3 exactly
  }
  // A negative normal keeps the cells counterclockwise about it.
  EXPECT_EQ(mesh.Normal[1], -1.0);
  const Vector3 u = mesh.AxisU, v = mesh.AxisV;
  EXPECT_EQ(u[1] * v[2] - u[2] * v[1], 0.0);
  EXPECT_EQ(u[2] * v[0] - u[0] * v[2], -1.0);
}

TEST(Slice, BadArgumentsThrow)
{
  EXPECT_THROW(MakeSliceMesh(Cube, { 0, 0, 0 }, { 0, 0, 0 }, 16), std::invalid_argument);
  EXPECT_THROW(MakeSliceMesh(Cube, { 0, 0, 0 }, { 0, NAN, 1 }, 16), std::invalid_argument);
  EXPECT_THROW(MakeSliceMesh(Cube, { INFINITY, 0, 0 }, { 0, 0, 1 }, 16), std::invalid_argument);
  EXPECT_THROW(MakeSliceMesh(Cube, { 0, 0, 0 }, { 0, 0, 1 }, 1), std::invalid_argument);
  EXPECT_THROW(
    MakeSliceMesh(Cube, { 0, 0, 0 }, { 0, 0, 1 }, MaxSliceResolution + 1), std::invalid_argument);
  EXPECT_THROW(
    MakeSliceMesh({ 1, 0, 0, 1, 0, 1 }, { 0, 0, 0 }, { 0, 0, 1 }, 16), std::invalid_argument);
}
