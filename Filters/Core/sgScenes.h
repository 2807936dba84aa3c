/**
 * @file sgScenes.h
 * @brief Built-in test scenes: analytic fields on the world box [-1, 1]^3.
 *
 * - marschner-lobb: the standard reconstruction test signal (Marschner & Lobb 1994),
 *   (1 - sin(pi z / 2) + alpha (1 + cos(2 pi fM cos(pi r / 2)))) / (2 (1 + alpha)), r = |(x, y)|,
 *   with fM = Frequency (6) and alpha = Alpha (0.25). Values in [0, 1]; non-zero on the box.
 * - galaxy: a sum of Blobs (64) anisotropic Gaussians with random centres, orientations, widths
 *   and weights drawn from Seed (1) by splitmix64, so every platform draws the same galaxy.
 * - orbital: the hydrogen 3d_z2 orbital density r^4 exp(-2r/3) (3 cos^2(theta) - 1)^2 with the box
 *   spanning [-Scale, Scale] Bohr radii (Scale 20), normalised to a maximum near 1.
 * - step-sphere: 1 + 0.25 z inside the sphere of radius Radius (0.6), 0 outside: a discontinuity.
 * - hdr: 10^(Decades (2 c - 1)), c = cos(pi x / 2) cos(pi y / 2) cos(pi z / 2), spanning
 *   10^-Decades (corners) .. 10^Decades (centre)
 *   (Decades 6), a high-dynamic-range field.
 * - point-source: exp(-|x - c|^2 / (2 w^2)) with c = (0.5, -0.5, 0) and w = Width (0.001): a
 *   feature that only a grid of 1D level 11 and more in all three axes at once resolves, so no
 *   regular grid (level <= 30) holds it. c is a node of level 3, so that refinement from a coarse
 *   grid finds it; MakeAdaptiveScene refines towards it.
 */
#ifndef sgScenes_h
#define sgScenes_h

#include "sgSparseGrid.h"

#include <string>
#include <vector>

namespace sparsegrid
{

enum class Scene
{
  MarschnerLobb,
  Galaxy,
  Orbital,
  StepSphere,
  HighDynamicRange,
  PointSource
};

struct SceneParameters
{
  double Frequency = 6.0; ///< marschner-lobb fM
  double Alpha = 0.25;    ///< marschner-lobb alpha
  unsigned Seed = 1;      ///< galaxy
  int Blobs = 64;         ///< galaxy
  double Scale = 20.0;    ///< orbital: half the box width in Bohr radii
  double Radius = 0.6;    ///< step-sphere
  double Decades = 6.0;   ///< hdr: values span 10^-Decades .. 10^Decades
  double Width = 0.001;   ///< point-source: the Gaussian's standard deviation
};

/// World bounds of every scene: [-1, 1]^3.
constexpr Bounds SceneBounds = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };

/// The command-line names: marschner-lobb, galaxy, orbital, step-sphere, hdr, point-source.
const std::vector<std::string>& SceneNames();
/// @throws std::invalid_argument listing the valid names.
Scene SceneFromName(const std::string& name);
const std::string& SceneName(Scene scene);

/// The scene's field as a FieldFunction of world points.
/// @throws std::invalid_argument for parameters outside their valid range.
FieldFunction SceneFunction(Scene scene, const SceneParameters& parameters);

/// The level-n interpolant of a scene (boundary hats on by default: the scenes do not vanish on
/// the box).
SparseGrid MakeScene(Scene scene, int level, const SceneParameters& parameters = {},
  bool boundary = true, int threads = 0);

/// The level-n interpolant of a scene refined (sgRefine.h) round after round until no surplus
/// exceeds `threshold` or the next round would pass `maxPoints` points.
SparseGrid MakeAdaptiveScene(Scene scene, int level, double threshold, std::int64_t maxPoints,
  const SceneParameters& parameters = {}, bool boundary = true, int threads = 0);

} // namespace sparsegrid

#endif
