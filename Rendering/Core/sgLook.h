/**
 * @file sgLook.h
 * @brief The default look of a sparse grid volume, chosen from its data: one source for the VTK
 * scripts (sparsegrid.look, sgrender.py, pvsgrender.py) and the ParaView representation.
 *
 * The value range and the opacity's start come from the grid's nodal values, never from an
 * expanded grid: values up to the median are taken as the background (transparent), and opacity
 * then rises linearly to MaxOpacity at the maximum. A field that is small almost everywhere (the
 * galaxy) so shows its faint outskirts as well as its cores; one that fills the box
 * (Marschner-Lobb) shows its upper half. The colour map spans [start, max].
 */
#ifndef sgLook_h
#define sgLook_h

#include "sgRayCaster.h"
#include "sgSparseGrid.h"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace sparsegrid
{

/// A colour map's control point: position in [0, 1] and RGB.
struct ColorMapPoint
{
  double Position;
  std::array<double, 3> Rgb;
};

/// The colour maps of the default look, by name: "cool-to-warm" (ParaView's default diverging
/// map) and "inferno" (dark to bright, for emission on a dark background), the first the default.
const std::vector<std::pair<std::string, std::vector<ColorMapPoint>>>& ColorMaps();

/// @throws std::invalid_argument naming the colour maps there are.
const std::vector<ColorMapPoint>& ColorMap(const std::string& name);

/// The opacity at the maximum.
constexpr double MaxOpacity = 0.9;

/// Where the default look puts the value range and the start of the opacity.
struct ValueLevels
{
  double Lo, Hi, Start;
};

/// The range of `values` (a unit range for a constant field) and their median as the start (the
/// minimum when the median is the maximum).
ValueLevels LevelsOfValues(std::vector<double> values);

/// The levels of a grid's nodal values (O(N) time and memory: one dehierarchized copy).
ValueLevels LevelsOfGrid(const SparseGrid& grid, int threads = 0);

/// [(value, r, g, b)]: `colormap` spread over [start, hi].
std::vector<std::array<double, 4>> ColorPoints(
  double start, double hi, const std::string& colormap);

/// [(value, opacity)]: transparent up to `start`, then linear to MaxOpacity at `hi`.
std::vector<std::array<double, 2>> OpacityPoints(const ValueLevels& levels);

/// The mean optical depth of a ray through the box under ParaView's default opacity map: the
/// volume is translucent, its dense parts stand out.
constexpr double DefaultOpticalDepth = 1.0;

/// The smallest share of the box above Otsu's threshold for the values above it to count as an
/// object (OpacityStart).
constexpr double MinObjectFraction = 0.2;

/// Where ParaView's default opacity starts for values distributed as `quantiles` (ascending, at
/// the probabilities 0, 1/(n-1), ..., 1; sgStatistics.h). Otsu's threshold, which separates an
/// object from its background (a head from the air around it), when at least MinObjectFraction of
/// the box lies above it; otherwise the values above it are a sparse feature (a galaxy's cores,
/// an orbital's lobes), whose faint outskirts the median keeps visible. Within [min, max).
double OpacityStart(const std::vector<double>& quantiles);

/// ParaView's default opacity map, [(value, opacity)], over the colour map's range [lo, hi] for a
/// volume whose values are distributed as `quantiles` (within [lo, hi]): transparent from lo up to
/// OpacityStart, then linear to a peak opacity at hi. The peak (at most MaxOpacity) gives a ray
/// of length `rayLength` through such values the mean optical depth `depth`, opacity being given
/// per `unitDistance` of ray (ParaView's Scalar Opacity Unit Distance), so the look does not
/// depend on the grid's level. The first and last points lie on lo and hi, where ParaView
/// rescales from.
/// @throws std::invalid_argument for fewer than two quantiles, quantiles outside [lo, hi] or
/// non-positive lengths.
std::vector<std::array<double, 2>> BalancedOpacityPoints(const std::vector<double>& quantiles,
  double lo, double hi, double rayLength, double unitDistance, double depth = DefaultOpticalDepth);

/// The colour of `value` under `points` (piecewise linear, clamped at the ends).
std::array<double, 3> ColorAt(double value, const std::vector<std::array<double, 4>>& points);

/// Iso-surfaces coloured by `colormap` over the whole range; `surfaces` is [(value, opacity)], by
/// default a translucent surface at 30 % of the range and an opaque one at 60 %.
std::vector<IsoSurface> IsoSurfaces(const ValueLevels& levels, const std::string& colormap,
  std::vector<std::array<double, 2>> surfaces = {});

} // namespace sparsegrid

#endif
