/**
 * @file sgTransferFunction.h
 * @brief Transfer functions as regular tables: lookup, opacity correction for the step, and the
 * test that lets empty-space skipping jump over a value range.
 */
#ifndef sgTransferFunction_h
#define sgTransferFunction_h

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace sparsegrid
{

/// A transfer function sampled on a regular table over [Min, Max]: straight (not premultiplied)
/// RGB and opacity per UnitDistance of ray length. Values outside the range clamp. Emission-
/// absorption corrects each entry's opacity to the step, 1 - (1 - a)^(step / UnitDistance), and
/// interpolates the corrected entries.
struct TransferFunction
{
  double Min = 0.0;
  double Max = 1.0;
  std::vector<std::array<float, 4>> Table = { { 0, 0, 0, 0 }, { 1, 1, 1, 1 } };
  double UnitDistance = 1.0;
};

/// Straight RGBA of `tf` at `value` (linear between table entries). Inline: once per sample.
inline std::array<double, 4> Lookup(const TransferFunction& tf, double value)
{
  const std::size_t n = tf.Table.size();
  double x = (value - tf.Min) / (tf.Max - tf.Min) * static_cast<double>(n - 1);
  x = std::min(std::max(x, 0.0), static_cast<double>(n - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(x), n - 2);
  const double f = x - static_cast<double>(i);
  std::array<double, 4> out;
  for (int c = 0; c < 4; ++c)
    out[c] = (1 - f) * tf.Table[i][c] + f * tf.Table[i + 1][c];
  return out;
}

/// `tf` with each entry's opacity turned into the opacity of one sample of a step of
/// `correction` unit distances (then interpolated like the colours: no pow per sample).
TransferFunction StepCorrected(const TransferFunction& tf, double correction);

/// True when the opacity of `tf` is zero for every value in [lo, hi].
bool ZeroOpacity(const TransferFunction& tf, double lo, double hi);

} // namespace sparsegrid

#endif
