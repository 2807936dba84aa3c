// A deliberately plain evaluator for the tests: it sums every coefficient times its product of
// hats, sharing nothing with sgEvaluator but the storage order.
#ifndef ReferenceEvaluator_h
#define ReferenceEvaluator_h

#include "sgSparseGrid.h"

#include <cmath>
#include <random>
#include <vector>

namespace reference
{

inline double Hat(int level, std::int64_t index, double x)
{
  return std::max(0.0, 1.0 - std::abs(std::ldexp(x, level) - static_cast<double>(index)));
}

/// f(x) at a unit-cube point x by the definition: sum over all nodes of alpha times the basis.
inline double Evaluate(const sparsegrid::SparseGrid& grid, const double unit[3])
{
  double sum = 0.0;
  const double* alpha = grid.GetCoefficients();
  sparsegrid::ForEachPoint(grid.GetLayout(),
    [&](std::int64_t k, const sparsegrid::HierarchicalPoint& p)
    {
      double basis = 1.0;
      for (int d = 0; d < 3; ++d)
      {
        basis *= Hat(p.Level[d], p.Index[d], unit[d]);
      }
      sum += alpha[k] * basis;
    });
  return sum;
}

/// `count` points uniformly random in the unit cube, three per point.
inline std::vector<double> RandomPoints(std::int64_t count, unsigned seed)
{
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> xyz(3 * count);
  for (auto& v : xyz)
  {
    v = uniform(engine);
  }
  return xyz;
}

/// Smooth test function prod_k 4 x_k (1 - x_k) * exp(x y + z), zero on the unit cube's boundary.
inline void SmoothBump(const double* xyz, std::int64_t count, double* values)
{
  for (std::int64_t k = 0; k < count; ++k)
  {
    const double x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
    values[k] = 64.0 * x * (1 - x) * y * (1 - y) * z * (1 - z) * std::exp(x * y + z);
  }
}

} // namespace reference

#endif
