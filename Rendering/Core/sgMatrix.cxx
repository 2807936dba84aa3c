#include "sgMatrix.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace sparsegrid
{

//------------------------------------------------------------------------------
Vec3 Transform(const Matrix4& m, double x, double y, double z, double* wOut)
{
  const double w = m[12] * x + m[13] * y + m[14] * z + m[15];
  if (wOut)
    *wOut = w;
  return { (m[0] * x + m[1] * y + m[2] * z + m[3]) / w, (m[4] * x + m[5] * y + m[6] * z + m[7]) / w,
    (m[8] * x + m[9] * y + m[10] * z + m[11]) / w };
}

//------------------------------------------------------------------------------
Matrix4 InvertMatrix(const Matrix4& m)
{
  // Gauss-Jordan with partial pivoting on [m | I].
  double a[4][8];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c)
      a[r][c] = c < 4 ? m[4 * r + c] : (c - 4 == r ? 1.0 : 0.0);
  for (int c = 0; c < 4; ++c)
  {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(a[r][c]) > std::abs(a[pivot][c]))
        pivot = r;
    if (!(std::abs(a[pivot][c]) > 1e-300))
      throw std::invalid_argument("the camera's view-projection matrix is singular");
    std::swap(a[c], a[pivot]);
    const double inv = 1.0 / a[c][c];
    for (double& v : a[c])
      v *= inv;
    for (int r = 0; r < 4; ++r)
    {
      if (r == c)
        continue;
      const double f = a[r][c];
      for (int k = 0; k < 8; ++k)
        a[r][k] -= f * a[c][k];
    }
  }
  Matrix4 out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      out[4 * r + c] = a[r][c + 4];
  return out;
}

} // namespace sparsegrid
