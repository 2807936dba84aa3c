/**
 * @file sgVolume.h
 * @brief Trilinear sampling of a uniform volume, as the input of sparse grid construction.
 */
#ifndef sgVolume_h
#define sgVolume_h

#include "sgSparseGrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace sparsegrid
{

/// A uniform volume of Dims points, x fastest; point (i, j, k) sits at Origin + (i, j, k) *
/// Spacing.
struct UniformVolume
{
  std::array<std::int64_t, 3> Dims;
  std::array<double, 3> Origin;
  std::array<double, 3> Spacing;

  /// The box spanned by the points, as sparse grid bounds.
  Bounds GetBounds() const
  {
    Bounds b;
    for (int d = 0; d < 3; ++d)
    {
      const double end =
        this->Origin[d] + static_cast<double>(this->Dims[d] - 1) * this->Spacing[d];
      b[2 * d] = std::min(this->Origin[d], end);
      b[2 * d + 1] = std::max(this->Origin[d], end);
    }
    return b;
  }
};

/// @throws std::invalid_argument unless the volume has at least 2 points per axis and finite,
///         non-zero spacing.
inline void CheckVolume(const UniformVolume& volume)
{
  for (int d = 0; d < 3; ++d)
  {
    if (volume.Dims[d] < 2 || !std::isfinite(volume.Spacing[d]) || volume.Spacing[d] == 0.0 ||
      !std::isfinite(volume.Origin[d]))
    {
      std::ostringstream message;
      message << "a sparse grid needs a 3D volume with at least 2 points and finite non-zero "
                 "spacing along every axis; axis "
              << "xyz"[d] << " has " << volume.Dims[d] << " points, spacing " << volume.Spacing[d];
      throw std::invalid_argument(message.str());
    }
  }
}

/// A FieldFunction that samples component `component` of `data` (`components` values per point)
/// trilinearly; points outside the volume are clamped onto it. `data` must outlive the function.
/// @throws std::invalid_argument (when called) for a NaN or infinite sample it touches.
template <typename T>
FieldFunction TrilinearSampler(
  const T* data, int components, int component, const UniformVolume& volume)
{
  CheckVolume(volume);
  return [=](const double* xyz, std::int64_t count, double* values)
  {
    for (std::int64_t k = 0; k < count; ++k)
    {
      std::int64_t base[3];
      double t[3];
      for (int d = 0; d < 3; ++d)
      {
        const double index = (xyz[3 * k + d] - volume.Origin[d]) / volume.Spacing[d];
        const double clamped =
          std::min(std::max(index, 0.0), static_cast<double>(volume.Dims[d] - 1));
        base[d] = std::min(static_cast<std::int64_t>(clamped), volume.Dims[d] - 2);
        t[d] = clamped - static_cast<double>(base[d]);
      }
      double sum = 0.0;
      for (int corner = 0; corner < 8; ++corner)
      {
        double weight = 1.0;
        std::int64_t offset = 0, stride = 1;
        for (int d = 0; d < 3; ++d)
        {
          const int bit = (corner >> d) & 1;
          weight *= bit ? t[d] : 1.0 - t[d];
          offset += (base[d] + bit) * stride;
          stride *= volume.Dims[d];
        }
        const double sample = static_cast<double>(data[offset * components + component]);
        if (!std::isfinite(sample))
        {
          throw std::invalid_argument("the volume holds a non-finite value at point " +
            std::to_string(offset) + "; sparse grid values must be finite");
        }
        sum += weight * sample;
      }
      values[k] = sum;
    }
  };
}

} // namespace sparsegrid

#endif
