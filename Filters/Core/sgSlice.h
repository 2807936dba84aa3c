/**
 * @file sgSlice.h
 * @brief A plane clipped to a grid's box, as a lattice mesh whose points are then evaluated.
 *
 * The plane through `origin` with normal `normal` meets the closed box in a convex polygon of 3 to
 * 6 corners. The mesh samples that polygon on a lattice over its bounding rectangle in the plane:
 * `resolution` points along the rectangle's longer side and as many along the shorter one as keep
 * the cells nearly square. Lattice cells inside the polygon are quads on lattice points; cells
 * across its edges are clipped to it (Sutherland-Hodgman), so the mesh covers exactly the polygon
 * and its boundary passes through the polygon's corners. Intersections of a lattice edge with a
 * polygon edge are shared by the two cells of that lattice edge.
 *
 * In-plane axes: for a normal along a coordinate axis the other two axes (x: y, z; y: z, x; z: x,
 * y; swapped for a negative normal), so an axis-aligned slice is a lattice of the grid's axes
 * whose coordinates are exact (a slice through a node plane with 2^n + 1 points per side of a cube
 * hits the nodes exactly). Otherwise U = normalize(n x e) for the axis e least aligned with n, and
 * V = n x U. Cells wind counterclockwise seen from the normal's tip. Every point lies in the closed
 * box (rounding is clamped), so evaluation never sees a point outside it.
 */
#ifndef sgSlice_h
#define sgSlice_h

#include "sgSparseGrid.h"

#include <array>
#include <cstdint>
#include <vector>

namespace sparsegrid
{

using Vector3 = std::array<double, 3>;

/// Resolutions a slice accepts: points along the longer side of the plane's part inside the box.
constexpr int MinSliceResolution = 2;
constexpr int MaxSliceResolution = 4096;

struct SliceMesh
{
  std::vector<double> Points;                  ///< xyz per point
  std::vector<std::int64_t> Offsets;           ///< cell c is Connectivity[Offsets[c]..Offsets[c+1])
  std::vector<std::int64_t> Connectivity;      ///< point ids
  std::vector<Vector3> Polygon;                ///< corners of the plane inside the box, in order
  int PointsU = 0, PointsV = 0;                ///< lattice points along U and V
  Vector3 AxisU = {}, AxisV = {}, Normal = {}; ///< orthonormal, U x V = Normal (unit)

  std::int64_t GetNumberOfPoints() const { return static_cast<std::int64_t>(Points.size() / 3); }
  std::int64_t GetNumberOfCells() const
  {
    return Offsets.empty() ? 0 : static_cast<std::int64_t>(Offsets.size()) - 1;
  }
};

/// The corners of the convex polygon in which the plane meets the closed box, counterclockwise
/// seen from the normal's tip; empty when they meet in less than a polygon (missing the box,
/// touching an edge or a corner). @throws std::invalid_argument for bad bounds, a non-finite
/// origin, or a zero or non-finite normal.
std::vector<Vector3> ClipPlaneToBox(
  const Bounds& bounds, const Vector3& origin, const Vector3& normal);

/// The slice's mesh (empty when the plane misses the box). @throws std::invalid_argument as
/// ClipPlaneToBox, and for a resolution outside MinSliceResolution..MaxSliceResolution; OutOfMemory
/// (sgMemory.h) when the mesh cannot fit.
SliceMesh MakeSliceMesh(
  const Bounds& bounds, const Vector3& origin, const Vector3& normal, int resolution);

/// Bytes the mesh of `resolution` needs at most (points, cells, one value per point).
double SliceMeshBytes(int resolution);

} // namespace sparsegrid

#endif
