// libFuzzer target: arbitrary small volumes (sizes, spacing, level, boundary flag and values,
// NaN and Inf included) through the volume-to-sparse-grid conversion and an evaluation. It must
// succeed or throw a std::exception.
#include "sgEvaluator.h"
#include "sgVolume.h"

#include <cstdint>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if (size < 8)
    return 0;
  sparsegrid::UniformVolume volume;
  for (int d = 0; d < 3; ++d)
  {
    volume.Dims[d] = data[d] % 6; // 0..5 points: 0 and 1 must be refused
    volume.Origin[d] = static_cast<std::int8_t>(data[3 + d]) * 0.5;
    volume.Spacing[d] = (static_cast<std::int8_t>(data[6]) + d) * 0.25; // may be 0 or negative
  }
  const int level = data[7] % 8; // 0..7: 0 must be refused
  const bool boundary = (data[7] & 0x80) != 0;
  const std::size_t count =
    static_cast<std::size_t>(volume.Dims[0] * volume.Dims[1] * volume.Dims[2]);
  std::vector<double> values(count, 0.0);
  for (std::size_t k = 0; k < count && 8 + 8 * (k + 1) <= size; ++k)
    std::memcpy(&values[k], data + 8 + 8 * k, 8);
  try
  {
    const sparsegrid::FieldFunction sampler =
      sparsegrid::TrilinearSampler(values.data(), 1, 0, volume);
    const sparsegrid::SparseGrid grid =
      sparsegrid::SparseGrid::FromFunction(level, sampler, volume.GetBounds(), boundary, "fuzz", 1);
    const sparsegrid::Bounds& b = grid.GetBounds();
    const double points[6] = { b[0], b[2], b[4], 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), b[5] };
    double out[2];
    sparsegrid::Evaluator(grid, 0.0, 1).Evaluate(points, 2, out);
  }
  catch (const std::exception&)
  {
  }
  return 0;
}
