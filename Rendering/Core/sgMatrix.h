/**
 * @file sgMatrix.h
 * @brief The little linear algebra of the ray caster: 3-vectors and row-major 4x4 matrices.
 */
#ifndef sgMatrix_h
#define sgMatrix_h

#include <array>

namespace sparsegrid
{

using Vec3 = std::array<double, 3>;
using Matrix4 = std::array<double, 16>; ///< row-major

inline double Dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/// The point (x, y, z, 1) under `m`, divided by its w (returned in `wOut` when given).
Vec3 Transform(const Matrix4& m, double x, double y, double z, double* wOut = nullptr);

/// Row-major 4x4 inverse (Gauss-Jordan with partial pivoting).
/// @throws std::invalid_argument for a singular matrix.
Matrix4 InvertMatrix(const Matrix4& m);

} // namespace sparsegrid

#endif
