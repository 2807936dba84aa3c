/**
 * @file sgStatistics.h
 * @brief The distribution of a sparse grid's values over its box, from a fixed sample of the
 * interpolant (nothing expanded): what default colour and opacity maps are chosen from.
 *
 * The nodes of a sparse grid crowd onto the planes through the box's centre and faces, so their
 * values describe those planes rather than the volume; the sample instead spreads points evenly
 * through the box with a low-discrepancy sequence (R3: the additive recurrence of the plastic
 * number's powers), the same points every time, so the statistics of a grid do not depend on
 * threads, ranks or runs.
 */
#ifndef sgStatistics_h
#define sgStatistics_h

#include "sgSparseGrid.h"

#include <array>
#include <cstdint>
#include <vector>

namespace sparsegrid
{

/// Points in a sample of the box, by default.
constexpr int DefaultSampleSize = 4096;

/// The k-th point (k >= 0) of the sample of `bounds`: x_d = bounds' d-th interval at
/// frac(1/2 + k a_d), a = (1/p, 1/p^2, 1/p^3) for the plastic number p.
std::array<double, 3> SamplePoint(const Bounds& bounds, std::int64_t k);

/// The interpolant's values at the first `count` sample points of its box, sorted ascending.
/// @throws std::invalid_argument when count < 1.
std::vector<double> SampleValues(
  const SparseGrid& grid, int count = DefaultSampleSize, int threads = 0);

/// `count` >= 2 quantiles of ascending `sorted` values at the probabilities k / (count - 1),
/// interpolated linearly between order statistics (numpy's default rule).
/// @throws std::invalid_argument when `sorted` is empty or count < 2.
std::vector<double> Quantiles(const std::vector<double>& sorted, int count);

} // namespace sparsegrid

#endif
