#include "sgTransferFunction.h"

#include <algorithm>
#include <cmath>

namespace sparsegrid
{

//------------------------------------------------------------------------------
TransferFunction StepCorrected(const TransferFunction& tf, double correction)
{
  TransferFunction corrected = tf;
  for (auto& entry : corrected.Table)
    entry[3] = static_cast<float>(
      1.0 - std::pow(1.0 - std::min(static_cast<double>(entry[3]), 1.0), correction));
  return corrected;
}

//------------------------------------------------------------------------------
bool ZeroOpacity(const TransferFunction& tf, double lo, double hi)
{
  if (!(lo <= hi))
    return false;
  const double last = static_cast<double>(tf.Table.size() - 1);
  auto index = [&](double v)
  { return std::min(last, std::max(0.0, (v - tf.Min) / (tf.Max - tf.Min) * last)); };
  const std::size_t first = static_cast<std::size_t>(std::floor(index(lo)));
  const std::size_t end = static_cast<std::size_t>(std::ceil(index(hi)));
  for (std::size_t i = first; i <= end; ++i)
    if (tf.Table[i][3] > 0.0f)
      return false;
  return true;
}

} // namespace sparsegrid
