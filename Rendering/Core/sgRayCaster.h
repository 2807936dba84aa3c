/**
 * @file sgRayCaster.h
 * @brief CPU ray casting of a sparse grid straight from its coefficients (VTK-free).
 *
 * A camera is given by its view-projection matrix M (world -> OpenGL clip space, row-major) and the
 * image size. The ray of pixel (px, py) (py = 0 is the bottom row, as in OpenGL) runs from the
 * unprojection of the pixel centre on the near plane (NDC z = -1) to the far plane (z = +1), so
 * perspective and parallel cameras, cameras inside the volume and clipping ranges all follow from
 * M. A depth limit per pixel (window depth in [0, 1], e.g. from opaque geometry) ends a ray early.
 *
 * Slice mode shows one plane instead of the volume: each ray evaluates the grid once, where it
 * meets the plane, so the plane is sampled exactly at the image's resolution.
 *
 * Output per pixel: premultiplied RGBA (float, 0..1) and the window depth of the first contribution
 * (1 where there is none). Every pixel is computed independently, in a fixed order of operations,
 * so images do not depend on how pixels are split over ranks or threads, nor on the order a
 * thread casts its rays in (the Morton order of their pixels, for the cache).
 */
#ifndef sgRayCaster_h
#define sgRayCaster_h

#include "sgBlockEvaluator.h"
#include "sgBlockTable.h"
#include "sgEvaluator.h"
#include "sgMatrix.h"
#include "sgProxyGrid.h"
#include "sgRayWalker.h"
#include "sgTransferFunction.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace sparsegrid
{

enum class RenderMode
{
  EmissionAbsorption,
  XRay,
  MaximumIntensity,
  IsoSurfaces,
  Slice ///< the plane RenderSettings::Slice, opaque, coloured by the transfer function's colours
};

/// One render mode as the interfaces name it.
struct RenderModeEntry
{
  RenderMode Mode;
  const char* Name;  ///< for SetRenderModeByName, sparsegrid.render and --mode
  const char* Label; ///< the short description ParaView's Render Mode menu shows
};

/// The one table of render modes, in the order of the enum (entry i is RenderMode i). Every other
/// list derives from it: the mapper's names and constants, sparsegrid.RENDER_MODES and
/// RENDER_MODE_LABELS; the ParaView plugin's enumeration is checked against it (test_plugin_xml).
inline constexpr std::array<RenderModeEntry, 5> RenderModeTable = { {
  { RenderMode::EmissionAbsorption, "dvr", "Emission-Absorption" },
  { RenderMode::XRay, "xray", "X-Ray" },
  { RenderMode::MaximumIntensity, "mip", "Maximum Intensity" },
  { RenderMode::IsoSurfaces, "iso", "Iso-Surfaces" },
  { RenderMode::Slice, "slice", "Slice" },
} };

namespace detail
{
constexpr bool InEnumOrder(const std::array<RenderModeEntry, 5>& table)
{
  for (std::size_t i = 0; i < table.size(); ++i)
    if (static_cast<std::size_t>(table[i].Mode) != i)
      return false;
  return true;
}
} // namespace detail
static_assert(detail::InEnumOrder(RenderModeTable) &&
    static_cast<std::size_t>(RenderMode::Slice) + 1 == RenderModeTable.size(),
  "RenderModeTable lists every RenderMode once, in the enum's order");

/// The table's names as a sentence lists them: "dvr, xray, mip, iso or slice".
std::string RenderModeChoices();

/// The mode of a name of RenderModeTable.
/// @throws std::invalid_argument listing the table's names.
RenderMode RenderModeFromName(const std::string& name);

/// The name of a mode ("dvr", ...).
/// @throws std::invalid_argument for a value outside the enum.
const char* RenderModeName(RenderMode mode);

/// How values along a ray are found.
enum class EvaluationMethod
{
  Automatic,   ///< incremental, except dvr with a step above RayCaster::IncrementalStepLimit
               ///< finest cells (direct)
  Direct,      ///< every sample evaluates the subspaces its block keeps (sgBlockEvaluator)
  Incremental, ///< exact cubic pieces between plane crossings (sgRayWalker)
  Proxy        ///< previews: trilinear values of the coarse full grid of sgProxyGrid.h
};

/// @throws std::invalid_argument listing the valid names: auto, direct, incremental, proxy.
EvaluationMethod EvaluationMethodFromName(const std::string& name);

struct IsoSurface
{
  double Value;
  std::array<double, 3> Color;
  double Opacity;
};

/// A plane: a point on it and its normal (any non-zero length).
struct Plane
{
  Vec3 Origin = { 0.0, 0.0, 0.0 };
  Vec3 Normal = { 0.0, 0.0, 1.0 };
};

struct RenderSettings
{
  RenderMode Mode = RenderMode::EmissionAbsorption;
  double StepSize = 0.0;            ///< world units; 0: the smallest box side / 256
  double Epsilon = 0.0;             ///< truncation tolerance in data units (sgEvaluator.h)
  TransferFunction Transfer;        ///< dvr and mip colours
  double XRayScale = 1.0;           ///< xray: intensity 1 - exp(-XRayScale * integral)
  std::vector<IsoSurface> Surfaces; ///< iso
  Plane Slice;                      ///< slice (always evaluated directly: one point per ray)
  bool Shade = false;               ///< dvr: Phong with the grid's gradient (always on for iso)
  double Ambient = 0.2, Diffuse = 0.7, Specular = 0.3, SpecularPower = 20.0;
  double TerminationOpacity = 0.99; ///< early ray termination
  EvaluationMethod Evaluation = EvaluationMethod::Automatic;
  /// Which subspaces Epsilon drops, per block or for the whole grid (both paths).
  Truncation LevelOfDetail = Truncation::Blockwise;
  /// dvr and mip: jump over blocks that cannot contribute (iso and xray too on the incremental
  /// path)
  bool SkipEmptySpace = true;
  int BlockLevel = -1; ///< 2^BlockLevel blocks per axis; -1: BlockTable::DefaultBlockLevel
};

/// The camera: view-projection matrix and image size.
struct RayCamera
{
  std::array<double, 16> ViewProjection; ///< row-major, world -> clip
  int Width = 1;
  int Height = 1;
};

struct RayStatistics
{
  std::int64_t Rays = 0;
  std::int64_t Samples = 0; ///< direct: evaluated points; incremental: cubic pieces visited
  double Seconds = 0.0;
};

/// What a caster prepares from the data alone: its level-of-detail table with the walker's terms
/// (incremental path), the blocks' evaluators (direct path) or the proxy (previews). Handed to the
/// caster of the next frame, so that camera changes rebuild nothing; a caster keeps what it does
/// not use, so switching paths back and forth builds each once.
struct RayPreparation
{
  std::shared_ptr<const WalkTerms> Walk;
  std::shared_ptr<const BlockEvaluator> Blocks;
  std::shared_ptr<const ProxyGrid> Proxy;
};

struct RaySegment;
struct Steps;
template <class Probe>
class XRayMode;

class RayCaster
{
public:
  /// @throws std::invalid_argument for bad settings (non-positive step, empty transfer table...).
  /// `reuse`: what an earlier caster of this grid prepared (GetPreparation), used where its
  /// tolerance, truncation and block level are the ones asked for.
  RayCaster(const SparseGrid& grid, const RenderSettings& settings, RayPreparation reuse = {});

  /// What the constructor checks, without preparing anything.
  /// @throws std::invalid_argument as the constructor does.
  static void CheckSettings(const SparseGrid& grid, const RenderSettings& settings);

  /// Renders `count` pixels (flat indices y * width + x), writing rgba[4k..4k+3] and depth[k];
  /// `depthLimit` (window depth per flat pixel of the image, or null) ends rays at opaque geometry.
  /// Threads share the pixels with the same implicit slot scheme as ranks.
  void Render(const RayCamera& camera, const std::int64_t* pixels, std::int64_t count, float* rgba,
    float* depth, const float* depthLimit, int threads, RayStatistics& statistics) const;

  double GetStepSize() const { return this->Step; }
  bool IsIncremental() const { return this->Walk != nullptr; }
  /// Whether the rays sample the proxy (EvaluationMethod::Proxy) rather than the grid.
  bool UsesProxy() const { return this->Proxy != nullptr; }
  /// The level-of-detail table the rays use (null on a direct path that needs none: no skipping
  /// and no blockwise truncation, or slice mode).
  const BlockTable* GetBlockTable() const
  {
    return this->Walk ? &this->Walk->GetTable()
      : this->Blocks  ? &this->Blocks->GetTable()
                      : nullptr;
  }
  const RayPreparation& GetPreparation() const { return this->Prepared; }
  /// Seconds the constructor spent building the level-of-detail table and the walker's terms, the
  /// blocks' evaluators or the proxy (0 when reused or not needed).
  double GetPreparationSeconds() const { return this->PreparationSeconds; }

  /// Automatic evaluation uses the incremental path for dvr up to this step, in finest cells.
  static constexpr double IncrementalStepLimit = 2.0;

private:
  /// The settings' step, or the smallest box side / 256.
  static double StepFor(const SparseGrid& grid, const RenderSettings& settings);
  class DirectProbe;
  class WalkProbe;
  void CastRay(const RayCamera& camera, const std::array<double, 16>& inverse, std::int64_t pixel,
    const float* depthLimit, RayWalker* walker, float* rgba, float* depth,
    std::int64_t& samples) const;
  /// The direct path: samples at the steps (X-ray: Gauss-Legendre points between the planes).
  void Sample(const RaySegment& ray, float* rgba, float* depth, std::int64_t& samples) const;
  template <class Mode>
  void SampleSteps(
    const DirectProbe& probe, const Steps& steps, Mode& mode, std::int64_t& samples) const;
  void IntegrateCells(
    const DirectProbe& probe, XRayMode<DirectProbe>& mode, std::int64_t& samples) const;
  /// A chunk of samples: the values of those that may contribute (live: not in a block that the
  /// mode skips); returns how many it evaluated.
  template <class Mode>
  int EvaluateChunk(
    const double* xyz, int count, const Mode& mode, double* values, char* live) const;
  /// The incremental path: the mode integrates the walker's exact cubic pieces.
  void WalkRay(const RaySegment& ray, RayWalker& walker, float* rgba, float* depth,
    std::int64_t& samples) const;
  template <class Mode>
  void WalkWith(const WalkProbe& probe, RayWalker& walker, Mode& mode, std::int64_t& samples) const;
  void SliceRay(const RaySegment& ray, float* rgba, float* depth, std::int64_t& samples) const;
  void Prepare(const SparseGrid& grid, bool incremental, const RayPreparation& reuse);
  /// The direct path's values and gradients: under the blocks' choice where there is a table.
  void EvaluatePoints(const double* xyz, std::int64_t count, double* values) const;
  void GradientPoints(const double* xyz, std::int64_t count, double* gradients) const;

  SparseGrid Grid;
  RenderSettings Settings;
  Evaluator Eval;
  double Step;
  TransferFunction StepTransfer;                ///< dvr: opacities per sample of one step
  std::shared_ptr<const WalkTerms> Walk;        ///< incremental path
  std::shared_ptr<const BlockEvaluator> Blocks; ///< direct path with a table
  std::shared_ptr<const ProxyGrid> Proxy;       ///< previews
  RayPreparation Prepared;
  double PreparationSeconds = 0.0;
};

/// How each pixel's ray ends, for previews (a pixel may only stand in for pixels whose rays end the
/// same way): it misses the volume (nothing to sample before the far plane or the opaque geometry
/// at its depth limit), crosses it, or is stopped by geometry inside it.
enum RayEnd : unsigned char
{
  RayCrossesVolume = 0,
  RayStoppedInVolume = 1,
  RayMissesVolume = 2
};

/// The RayEnd of every flat pixel of `camera`'s image for a volume filling `box`; `depthLimit`
/// (window depth per flat pixel, or null) is where opaque geometry stops the rays. With `slice`,
/// only the plane is shown: a ray crosses it inside the box before the geometry, or misses.
/// `threads`: 0 for all cores.
/// @throws std::invalid_argument for a singular view-projection matrix.
std::vector<unsigned char> RayEnds(const RayCamera& camera, const Bounds& box,
  const float* depthLimit, const Plane* slice = nullptr, int threads = 1);

} // namespace sparsegrid

#endif
