/**
 * @file sgCubic.h
 * @brief What the renderer needs from one cubic piece c(t) = c0 + c1 t + c2 t^2 + c3 t^3 on [0, h]:
 * its value, exact integral, maximum and the roots of c(t) = value.
 */
#ifndef sgCubic_h
#define sgCubic_h

#include <array>

namespace sparsegrid
{

using Cubic = std::array<double, 4>;

inline double EvaluateCubic(const Cubic& c, double t)
{
  return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

/// The integral of c over [0, h].
inline double IntegrateCubic(const Cubic& c, double h)
{
  return h * (c[0] + h * (c[1] / 2.0 + h * (c[2] / 3.0 + h * (c[3] / 4.0))));
}

/// Points of (0, h) where c' = 0, ascending; returns how many (0..2).
int CubicCriticalPoints(const Cubic& c, double h, double points[2]);

/// Largest value of c on [0, h]; `where` receives its t.
double CubicMaximum(const Cubic& c, double h, double& where);

/// The t in (0, h] where c(t) crosses `value`, ascending; returns how many (0..4). The sign of
/// c - value just before 0 is that of `before` (the previous piece's end, so that a crossing
/// exactly at a piece boundary is found once); a touch without a sign change counts when c - value
/// comes within a relative 1e-12 of zero at a critical point. Each root is bracketed and bisected
/// to full double precision.
int CubicRoots(const Cubic& c, double value, double h, double before, double roots[4]);

} // namespace sparsegrid

#endif
