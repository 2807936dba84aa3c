/**
 * @class   vtkSparseGridRayCastMapper
 * @brief   ray casts a sparse grid image straight from its coefficients, progressively and in
 * parallel
 *
 * The input is a sparse grid image (vtkSparseGridImage); nothing is resampled to a uniform grid.
 * Colours and opacities come from the vtkVolumeProperty of the vtkVolume (component 0: colour
 * transfer function, scalar opacity, scalar opacity unit distance, shading parameters).
 *
 * Render modes: EMISSION_ABSORPTION (opacity corrected for the step), XRAY (1 - exp(-XRayScale *
 * line integral), integrated exactly per piece of the piecewise cubic along the ray),
 * MAXIMUM_INTENSITY and ISO_SURFACES (semi-transparent, Phong-shaded with the grid's gradient,
 * hits refined by bisection). Any vtkCamera works: perspective or parallel, inside the volume,
 * clipping range, volume matrix. Rays stop at opaque geometry already in the depth buffer, and the
 * result is blended over it, so outlines and axes compose with the volume.
 *
 * Pixels are rendered in the progressive order of sgPixelOrder.h, shared among MPI ranks (the
 * Controller, by default the global controller) and threads by the implicit slot scheme of
 * sgRayDistribution.h: no communication decides who renders what. Each Render() renders one pass
 * (RaysPerPass rays on every rank, or as many as PassTime or the renderer's allotted time allow);
 * rank 0 gathers the new pixels of every rank (index and RGBA8: 8 bytes a pixel) and draws the
 * image, interpolating not-yet-rendered pixels between the rendered ones (sgPreview.h). Calling
 * Render() again continues; any change of camera, property, input, window size or mapper setting
 * restarts. Interactive passes begin with cheap rays through a coarse proxy of the grid
 * (InteractiveProxy) that only previews show; what each pass casts is decided by a VTK-free
 * planner (sgPassPlanner.h). Images and previews are bit-identical for any number of ranks and
 * threads. All ranks
 * must call Render() the same number of times (the gather is collective).
 *
 * Progress: a pass without a time limit or allowed more than a second (a still render, which
 * usually renders the whole image) casts in steps of about 1% of the image's rays and fires
 * vtkCommand::ProgressEvent (UpdateProgress with GetFractionDone) after each step but the last,
 * from the thread that called Render(); shorter passes (interactive previews) fire none. The steps
 * do not change the image.
 *
 * @sa vtkSparseGridImage vtkVolumeMapper
 */
#ifndef vtkSparseGridRayCastMapper_h
#define vtkSparseGridRayCastMapper_h

#include "SparseGridRenderingModule.h" // For export macro
#include "vtkVolumeMapper.h"

#include <cstdint>    // For pixel indices
#include <functional> // For OnAllRanks
#include <memory>     // For the PIMPL
#include <string>     // For the restart key
#include <vector>     // For the frame helpers

class vtkMultiProcessController;
namespace sparsegrid
{
class RayCaster;
struct Plane;
struct RenderSettings;
enum class RayLayer;
} // namespace sparsegrid
class vtkRenderWindow;
class vtkUnsignedCharArray;

class SPARSEGRIDRENDERING_EXPORT vtkSparseGridRayCastMapper : public vtkVolumeMapper
{
public:
  static vtkSparseGridRayCastMapper* New();
  vtkTypeMacro(vtkSparseGridRayCastMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum RenderModes
  {
    EMISSION_ABSORPTION = 0,
    XRAY,
    MAXIMUM_INTENSITY,
    ISO_SURFACES,
    SLICE ///< the volume property's slice function (a vtkPlane), opaque, in its colours
  };

  ///@{
  /// How rays combine samples. Default: EMISSION_ABSORPTION. The same setting as VTK's blend mode:
  /// SetRenderMode sets the matching BlendMode and SetBlendMode the matching RenderMode.
  void SetRenderMode(int mode);
  vtkGetMacro(RenderMode, int);
  /// By name, as sparsegrid::RenderModeTable (sgRayCaster.h) lists them: dvr, xray, mip, iso,
  /// slice. Returns false (with an error listing them) for another name.
  bool SetRenderModeByName(const char* name);
  ///@}

  /// VTK's blend modes map onto the render modes: COMPOSITE_BLEND to EMISSION_ABSORPTION,
  /// MAXIMUM_INTENSITY_BLEND to MAXIMUM_INTENSITY, ADDITIVE_BLEND to XRAY (the line integral of the
  /// value, shown as 1 - exp(-XRayScale * integral)), ISOSURFACE_BLEND to ISO_SURFACES and
  /// SLICE_BLEND to SLICE: as VTK's GPU ray caster, the plane is the volume property's slice
  /// function, a vtkPlane in world coordinates. Slices evaluate the grid once per pixel, where the
  /// ray meets the plane, so they are sampled at the view's resolution whatever the zoom. The
  /// others (minimum and average intensity) are refused with a warning, the mode unchanged.
  void SetBlendMode(int mode) override;

  ///@{
  /// Distance between samples in world units; 0 picks 1/256 of the smallest box side. Default: 0.
  vtkSetClampMacro(SampleDistance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /// Level-of-detail tolerance in data units: values are within Epsilon of the full grid.
  /// Default: 0 (exact).
  vtkSetClampMacro(Epsilon, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Epsilon, double);
  ///@}

  /// How values along a ray are found: AUTOMATIC (incremental, except emission-absorption with a
  /// sample distance above two finest cells), DIRECT (every sample evaluates the grid) or
  /// INCREMENTAL (exact cubic pieces between the grid's planes: exact X-ray integrals, iso hits
  /// and maxima).
  enum EvaluationMethods
  {
    AUTOMATIC,
    DIRECT,
    INCREMENTAL
  };
  ///@{
  /// Default: AUTOMATIC.
  vtkSetClampMacro(Evaluation, int, AUTOMATIC, INCREMENTAL);
  vtkGetMacro(Evaluation, int);
  ///@}

  enum LevelOfDetailModes
  {
    BLOCKWISE, ///< each of 16^3 blocks drops what its own coefficients allow
    GLOBAL     ///< one choice of dropped subspaces for the whole grid
  };
  ///@{
  /// How Epsilon drops subspaces on the incremental path (direct: always GLOBAL). Default:
  /// BLOCKWISE.
  vtkSetClampMacro(LevelOfDetail, int, BLOCKWISE, GLOBAL);
  vtkGetMacro(LevelOfDetail, int);
  ///@}

  ///@{
  /// Incremental path: jump over blocks whose value bounds cannot contribute (zero opacity, no iso
  /// value, below the maximum so far). Never changes the image. Default: on.
  vtkSetMacro(SkipEmptySpace, bool);
  vtkGetMacro(SkipEmptySpace, bool);
  vtkBooleanMacro(SkipEmptySpace, bool);
  ///@}

  ///@{
  /// X-ray: intensity 1 - exp(-XRayScale * integral). Default: 1.
  vtkSetClampMacro(XRayScale, double, 1e-300, VTK_DOUBLE_MAX);
  vtkGetMacro(XRayScale, double);
  ///@}

  ///@{
  /// Iso-surfaces for ISO_SURFACES: value, colour and opacity of each (an extension of VTK's iso
  /// values: a colour per surface). Without any, the volume property's iso values
  /// (vtkVolumeProperty::GetIsoSurfaceValues) are drawn, coloured and made opaque by its colour
  /// and scalar opacity functions at each value, as VTK's volume mappers do.
  void AddIsoSurface(double value, double r, double g, double b, double opacity);
  void RemoveAllIsoSurfaces();
  int GetNumberOfIsoSurfaces();
  ///@}

  ///@{
  /// Rays each rank renders per Render() call: an exact number of rays, for tests and scripts.
  /// 0: the pass lasts PassTime. Default: 0.
  vtkSetClampMacro(RaysPerPass, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(RaysPerPass, vtkIdType);
  ///@}

  ///@{
  /// The time one Render() may take when RaysPerPass is 0, in seconds: every rank casts as many
  /// rays of the order as fit (the ranks agree on the count, one small collective per pass; the
  /// first pass after a restart times a few rays first; later passes cast for at least half the
  /// time even where drawing the frame takes longer). 0 follows the time the renderer allots
  /// the volume (vtkProp::GetAllocatedRenderTime, from the render window's desired update rate:
  /// interactive renders get a fraction of a second, VTK's still renders thousands of seconds,
  /// which renders the whole image). Below 0: no limit, the whole image in one pass. The pixels
  /// and colours of every preview and of the final image do not depend on it. Default: 0.
  vtkSetMacro(PassTime, double);
  vtkGetMacro(PassTime, double);
  ///@}

  ///@{
  /// With PassTime 0, at most this many seconds for one Render() whatever the renderer allots
  /// (0: no cap). A client that keeps rendering passes while the image is incomplete sets it so
  /// that a still render returns between passes, to show its progress. Default: 0.
  vtkSetClampMacro(MaximumPassTime, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MaximumPassTime, double);
  ///@}

  ///@{
  /// Stop refining once every rank has rendered this many rays (0: no limit), so that extra
  /// renders (a screenshot, an expose) show the same preview. Changing it does not restart.
  /// Default: 0.
  vtkSetClampMacro(RaysLimit, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(RaysLimit, vtkIdType);
  ///@}

  ///@{
  /// Interactive passes (a budget under a second, such as a camera drag's) begin with rays
  /// through a coarse full grid of the interpolant's values (257^3 at most, about 68 MB, built
  /// once per data set: sgProxyGrid.h), about ten times cheaper than exact ones; previews show
  /// them interpolated, the exact rays cast so far in their place. The final image consists of
  /// exact rays only. Needs ShowPreview; not in SLICE mode. Default: on.
  vtkSetMacro(InteractiveProxy, bool);
  vtkGetMacro(InteractiveProxy, bool);
  vtkBooleanMacro(InteractiveProxy, bool);
  ///@}

  ///@{
  /// Fill not-yet-rendered pixels from the rays rendered so far (interpolated; with ColorByRank,
  /// the block of the rank whose ray stands in). Default: on.
  vtkSetMacro(ShowPreview, bool);
  vtkGetMacro(ShowPreview, bool);
  vtkBooleanMacro(ShowPreview, bool);
  ///@}

  ///@{
  /// Debug view: colour each pixel by the rank that rendered it (shaded by its opacity).
  /// Default: off.
  vtkSetMacro(ColorByRank, bool);
  vtkGetMacro(ColorByRank, bool);
  vtkBooleanMacro(ColorByRank, bool);
  ///@}

  ///@{
  /// Threads per rank (0: all cores). Default: 0.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// The selection function that spreads rays over ranks and threads: default, constant, linear,
  /// tiles, golden, random. Default: "default".
  vtkSetStringMacro(Selection);
  vtkGetStringMacro(Selection);
  ///@}

  enum CompositeModes
  {
    GATHER_TO_ROOT = 0,
    LOCAL_PIXELS
  };

  ///@{
  /// GATHER_TO_ROOT: rank 0 gathers every rank's pixels and draws the whole image (plain VTK).
  /// LOCAL_PIXELS: every rank draws only the pixels it owns, rendered or interpolated (until the
  /// image is complete every rank receives every rank's new pixels), opaque and in front of the
  /// geometry, for a depth compositor such as ParaView's IceT; rays stop at the geometry of all
  /// ranks (a collective merges the ranks' frames by depth whenever one changes). Default:
  /// GATHER_TO_ROOT.
  vtkSetClampMacro(CompositeMode, int, GATHER_TO_ROOT, LOCAL_PIXELS);
  vtkGetMacro(CompositeMode, int);
  ///@}

  ///@{
  /// LOCAL_PIXELS: the colour behind the volume where no geometry is drawn. A compositor renders
  /// on a transparent black frame and adds its background afterwards, so the mapper blends its
  /// pixels over this colour and over the geometry of all ranks (merged by depth), and draws them
  /// opaque and in front: the composite then equals a one-rank image bit for bit. Default: black.
  vtkSetVector3Macro(CompositeBackground, double);
  vtkGetVector3Macro(CompositeBackground, double);
  ///@}

  ///@{
  /// The ranks that share the rays. Default: the global controller (none: one process).
  void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  /// The time the last pass was allowed (agreed by all ranks; 0 when it had no limit: RaysPerPass
  /// set, PassTime below 0) and the rays every rank cast in it.
  double GetLastPassBudget();
  vtkIdType GetLastPassRays();
  /// Fraction of all rays rendered since the last restart (identical on every rank).
  double GetFractionDone();
  /// Render() passes since the last restart.
  int GetNumberOfPassesDone();
  /// Whether another Render() of the same view would add rays: the sequence last rendered is
  /// neither complete (all rays, or RaysLimit) nor interrupted. False before any render and after
  /// a failed one. Identical on every rank.
  bool IsRefining();
  /// Stops the progressive refinement: later passes show what exists until something restarts.
  void Interrupt();

  ///@{
  /// Statistics of the exact rays since the last restart. This rank's own, and (on rank 0, after
  /// a pass) every rank's; load balance = fastest / slowest rank render time.
  vtkIdType GetRays();
  vtkIdType GetSamples();
  double GetRenderSeconds();
  int GetNumberOfRanks();
  vtkIdType GetRankRays(int rank);
  vtkIdType GetRankSamples(int rank);
  double GetRankSeconds(int rank);
  double GetLoadBalance();
  ///@}

  ///@{
  /// This rank's seconds since the last restart spent gathering its pixels (and the ranks'
  /// statistics and geometry) and drawing the frame; GetRenderSeconds is its ray casting.
  double GetGatherSeconds();
  double GetDisplaySeconds();
  ///@}

  /// Bytes this rank's interactive proxy of the current data holds (InteractiveProxy; 0 until an
  /// interactive pass made it): the memory the mapper keeps for previews, beside the grid's.
  double GetInteractiveProxyBytes();

  /// The straight RGBA8 image last shown on rank 0 (before blending over the background), bottom
  /// row first, into `rgba` (4 components, width * height tuples); `size` receives width, height.
  void GetLastImage(int size[2], vtkUnsignedCharArray* rgba);

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;

  /// The sparse grid's box, on every rank: a producer's pieces other than 0 carry the grid with an
  /// empty extent (vtkSparseGridImage::KeepExtentOnFirstPiece), whose bounds would give those
  /// ranks' renderers other clipping planes, and so other ray ends, than rank 0's.
  double* GetBounds() override;
  using Superclass::GetBounds;

protected:
  vtkSparseGridRayCastMapper();
  ~vtkSparseGridRayCastMapper() override;

  int RenderMode = EMISSION_ABSORPTION;
  double SampleDistance = 0.0;
  double Epsilon = 0.0;
  int Evaluation = AUTOMATIC;
  int LevelOfDetail = BLOCKWISE;
  bool SkipEmptySpace = true;
  double XRayScale = 1.0;
  vtkIdType RaysPerPass = 0;
  double PassTime = 0.0;
  double MaximumPassTime = 0.0;
  vtkIdType RaysLimit = 0;
  bool InteractiveProxy = true;
  bool ShowPreview = true;
  bool ColorByRank = false;
  int NumberOfThreads = 0;
  char* Selection = nullptr;
  vtkMultiProcessController* Controller = nullptr;
  int CompositeMode = GATHER_TO_ROOT;
  double CompositeBackground[3] = { 0.0, 0.0, 0.0 };

private:
  vtkSparseGridRayCastMapper(const vtkSparseGridRayCastMapper&) = delete;
  void operator=(const vtkSparseGridRayCastMapper&) = delete;

  /// The steps of Render(), in order, on what one call works with.
  struct Pass;
  /// Runs `step`, catching what it throws, and agrees with every rank on whether all succeeded;
  /// reports the error and resets the progressive state when one did not.
  bool OnAllRanks(const std::function<void()>& step);
  /// The grid, image size, camera, settings and depth buffer (local mode: also the frame).
  void Prepare(vtkRenderer* renderer, vtkVolume* volume, Pass& pass);
  /// Settings from the mapper and the volume property.
  sparsegrid::RenderSettings SettingsFor(vtkVolume* volume);
  /// Slice mode: the volume property's slice plane in the volume's coordinates.
  static sparsegrid::Plane SlicePlane(vtkVolume* volume);
  /// Local mode: the nearest geometry of all ranks becomes the depth limit, its colours
  /// MergedFrame (collective when there are several ranks).
  void MergeGeometry(Pass& pass);
  std::string RestartKey(const Pass& pass);
  /// Restarts the progressive sequence when anything that changes the image changed.
  void RestartIfChanged(Pass& pass);
  /// The time this rank's next pass may take (0: no limit, from settings alike on every rank).
  double PassBudget(vtkVolume* volume);
  /// The caster of a layer, made at its first ray of the sequence.
  sparsegrid::RayCaster& CasterFor(sparsegrid::RayLayer layer);
  /// Casts this rank's rays of a layer in slots [first, first + slots).
  void CastSlots(Pass& pass, sparsegrid::RayLayer layer, std::int64_t first, std::int64_t slots);
  /// Every rank's new (pixel, RGBA8) pairs on rank 0, or on every rank (collective).
  std::vector<std::int32_t> CollectPixels(const std::vector<std::int32_t>& mine, bool everywhere);
  /// Collects the new pixels where they are drawn (collective); true on the ranks that draw.
  bool GatherPixels(Pass& pass);
  /// Draws the rendered and preview pixels into the window.
  void Display(Pass& pass);
  /// The preview interpolated between the first `rendered` rays of `rays` (premultiplied RGBA8)
  /// and, per pixel, itself as its source or -1 where nothing can stand in for it yet.
  std::vector<unsigned char> InterpolatedPreview(const std::vector<unsigned char>& rays,
    std::int64_t rendered, std::vector<std::int64_t>& sources);
  /// The window's RGBA over the renderer's area (zeros when it cannot be read).
  std::vector<float> ReadFrame(vtkRenderWindow* window, int x0, int y0, int width, int height);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
