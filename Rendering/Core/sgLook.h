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

/// The colour of `value` under `points` (piecewise linear, clamped at the ends).
std::array<double, 3> ColorAt(double value, const std::vector<std::array<double, 4>>& points);

/// Iso-surfaces coloured by `colormap` over the whole range; `surfaces` is [(value, opacity)], by
/// default a translucent surface at 30 % of the range and an opaque one at 60 %.
std::vector<IsoSurface> IsoSurfaces(const ValueLevels& levels, const std::string& colormap,
  std::vector<std::array<double, 2>> surfaces = {});

} // namespace sparsegrid

#endif
