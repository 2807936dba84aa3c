#include "sgCubic.h"

#include <algorithm>
#include <cmath>

namespace sparsegrid
{

//------------------------------------------------------------------------------
int CubicCriticalPoints(const Cubic& c, double h, double points[2])
{
  // c'(t) = 3 c3 t^2 + 2 c2 t + c1, solved without cancellation.
  const double a = 3.0 * c[3], b = 2.0 * c[2], k = c[1];
  double r[2];
  int n = 0;
  const double scale = std::abs(a) * h * h + std::abs(b) * h + std::abs(k);
  if (!(scale > 0.0))
    return 0;
  if (std::abs(a) * h * h <= 1e-15 * scale)
  {
    if (b != 0.0)
      r[n++] = -k / b;
  }
  else
  {
    const double discriminant = b * b - 4.0 * a * k;
    if (discriminant < 0.0)
      return 0;
    const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
    r[n++] = q / a;
    if (q != 0.0)
      r[n++] = k / q;
  }
  int kept = 0;
  for (int i = 0; i < n; ++i)
    if (r[i] > 0.0 && r[i] < h)
      points[kept++] = r[i];
  if (kept == 2 && points[0] > points[1])
    std::swap(points[0], points[1]);
  return kept;
}

//------------------------------------------------------------------------------
double CubicMaximum(const Cubic& c, double h, double& where)
{
  double best = c[0];
  where = 0.0;
  double points[2];
  const int n = CubicCriticalPoints(c, h, points);
  for (int i = 0; i <= n; ++i)
  {
    const double t = i < n ? points[i] : h;
    const double v = EvaluateCubic(c, t);
    if (v > best)
    {
      best = v;
      where = t;
    }
  }
  return best;
}

//------------------------------------------------------------------------------
int CubicRoots(const Cubic& c, double value, double h, double before, double roots[4])
{
  double edges[4] = { 0.0, 0.0, 0.0, h };
  const int criticals = CubicCriticalPoints(c, h, edges + 1);
  edges[criticals + 1] = h;
  const double tolerance = 1e-12 *
    (std::abs(c[0]) + std::abs(c[1]) * h + std::abs(c[2]) * h * h + std::abs(c[3]) * h * h * h +
      std::abs(value));
  auto f = [&](double t) { return EvaluateCubic(c, t) - value; };
  int n = 0;
  // A crossing at t = 0 itself: the previous piece ended on the other side.
  double fa = f(0.0);
  if ((before < 0.0) != (fa < 0.0) && fa != 0.0)
    roots[n++] = 0.0;
  for (int i = 0; i <= criticals; ++i)
  {
    double a = edges[i], b = edges[i + 1];
    const double fb = f(b);
    if (fa != 0.0 && ((fa < 0.0) != (fb < 0.0) || fb == 0.0))
    {
      // Bisection on a bracket of a monotone piece: converges to the root at full precision.
      double lo = a, hi = b, flo = fa;
      while (true)
      {
        const double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi))
          break;
        const double fm = f(mid);
        if (fm == 0.0)
        {
          lo = hi = mid;
          break;
        }
        if ((fm < 0.0) == (flo < 0.0))
        {
          lo = mid;
          flo = fm;
        }
        else
          hi = mid;
      }
      roots[n++] = fb == 0.0 ? b : 0.5 * (lo + hi);
    }
    else if (i < criticals && fb != 0.0 && std::abs(fb) <= tolerance && (fa < 0.0) == (fb < 0.0))
    {
      // A touch at a critical point: counted when the next piece turns back.
      const double fc = f(edges[i + 2]);
      if ((fc < 0.0) == (fb < 0.0))
        roots[n++] = b;
    }
    if (n == 4)
      break;
    fa = fb;
  }
  return n;
}

} // namespace sparsegrid
