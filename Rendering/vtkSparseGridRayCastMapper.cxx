#include "vtkSparseGridRayCastMapper.h"

#include "sgCompositing.h"
#include "sgHash.h"
#include "sgMemory.h"
#include "sgPassPlanner.h"
#include "sgPixelOrder.h"
#include "sgPreview.h"
#include "sgRayCaster.h"
#include "sgRayDistribution.h"
#include "vtkSparseGridImage.h"

#include "vtkAlgorithm.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommunicator.h"
#include "vtkContourValues.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

vtkStandardNewMacro(vtkSparseGridRayCastMapper);
vtkCxxSetObjectMacro(vtkSparseGridRayCastMapper, Controller, vtkMultiProcessController);

// The VTK-style constants are the core's modes, in the order of sparsegrid::RenderModeTable (their
// names and the ParaView plugin's menu come from there).
static_assert(vtkSparseGridRayCastMapper::EMISSION_ABSORPTION ==
  static_cast<int>(sparsegrid::RenderMode::EmissionAbsorption));
static_assert(vtkSparseGridRayCastMapper::XRAY == static_cast<int>(sparsegrid::RenderMode::XRay));
static_assert(vtkSparseGridRayCastMapper::MAXIMUM_INTENSITY ==
  static_cast<int>(sparsegrid::RenderMode::MaximumIntensity));
static_assert(vtkSparseGridRayCastMapper::ISO_SURFACES ==
  static_cast<int>(sparsegrid::RenderMode::IsoSurfaces));
static_assert(vtkSparseGridRayCastMapper::SLICE == static_cast<int>(sparsegrid::RenderMode::Slice));
static_assert(static_cast<std::size_t>(vtkSparseGridRayCastMapper::SLICE) + 1 ==
    sparsegrid::RenderModeTable.size(),
  "a constant for every mode of sparsegrid::RenderModeTable");

namespace
{
double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

constexpr int TableSize = 256;

/// The colour and opacity functions sampled over the range both span.
sparsegrid::TransferFunction TransferTable(
  vtkColorTransferFunction* colors, vtkPiecewiseFunction* opacity, double unitDistance)
{
  double range[2] = { 0.0, 1.0 };
  colors->GetRange(range);
  double opacityRange[2];
  opacity->GetRange(opacityRange);
  if (opacity->GetSize() > 0)
  {
    range[0] = std::min(range[0], opacityRange[0]);
    range[1] = std::max(range[1], opacityRange[1]);
  }
  if (!(range[1] > range[0]))
    range[1] = range[0] + 1.0;
  sparsegrid::TransferFunction table;
  table.Min = range[0];
  table.Max = range[1];
  table.UnitDistance = unitDistance;
  table.Table.resize(TableSize);
  for (int k = 0; k < TableSize; ++k)
  {
    const double v = range[0] + (range[1] - range[0]) * k / (TableSize - 1);
    double rgb[3];
    colors->GetColor(v, rgb);
    table.Table[k] = { static_cast<float>(rgb[0]), static_cast<float>(rgb[1]),
      static_cast<float>(rgb[2]), static_cast<float>(opacity->GetValue(v)) };
  }
  return table;
}

/// The slots a progressive sequence renders in all: every slot, or those a ray limit leaves.
std::int64_t SlotsWanted(vtkIdType raysLimit, const sparsegrid::RayDistribution& distribution)
{
  const std::int64_t all = distribution.GetNumberOfSlots();
  return raysLimit > 0 ? std::min<std::int64_t>(raysLimit, all) : all;
}

/// The pass planner's agreement over the mapper's ranks.
class ControllerAgreement : public sparsegrid::RankAgreement
{
public:
  explicit ControllerAgreement(vtkMultiProcessController* controller)
    : Controller(controller)
  {
  }
  void Maximum(double* values, int count) override
  {
    if (!this->Controller || this->Controller->GetNumberOfProcesses() < 2)
      return;
    std::vector<double> mine(values, values + count);
    this->Controller->AllReduce(mine.data(), values, count, vtkCommunicator::MAX_OP);
  }

private:
  vtkMultiProcessController* Controller;
};
} // namespace

struct vtkSparseGridRayCastMapper::Internals
{
  std::vector<sparsegrid::IsoSurface> Surfaces;
  std::string Key;
  // The casters of this sequence, made when their first ray is cast: while the camera moves
  // only the proxy's is needed, and a still render needs no proxy.
  std::unique_ptr<sparsegrid::RayCaster> Caster;      ///< the exact rays
  std::unique_ptr<sparsegrid::RayCaster> ProxyCaster; ///< interactive previews
  std::optional<sparsegrid::SparseGrid> Grid;
  sparsegrid::RenderSettings Settings;
  sparsegrid::RayPreparation Prepared; ///< the table, terms and proxy made for the grid so far
  std::string DataKey;                 ///< the grid they were made for
  std::shared_ptr<const sparsegrid::PixelOrder> Order;
  std::unique_ptr<sparsegrid::RayDistribution> Distribution;
  sparsegrid::Selection Choice = sparsegrid::DefaultSelection;
  sparsegrid::PassPlanner Planner;
  int Width = 0, Height = 0;
  sparsegrid::RayCamera Camera;
  std::vector<float> DepthLimit;
  std::vector<unsigned char>
    RayEnds; ///< how each pixel's ray ends (sparsegrid::RayEnd), for previews
  std::vector<unsigned char> Image; // premultiplied RGBA8 of the rendered pixels (rank 0, or own)
  std::vector<unsigned char> ProxyImage;  // ... of the proxy's rays
  std::vector<unsigned char> Shown;       // rank 0: what was last drawn (straight RGBA8)
  std::uint64_t LocalFrameHash = 0;       // local mode: this rank's geometry last merged
  std::vector<std::uint64_t> MergedFrame; // local mode: every rank's nearest geometry
  sparsegrid::RayStatistics Stats;
  std::vector<double> RankStats; // rank 0: rays, samples, seconds per rank
  double GatherSeconds = 0.0, DisplaySeconds = 0.0;
  double OwnOverhead = 0.0; ///< this rank's gather-and-display seconds of its last pass
};

/// What one Render() works with: read from the renderer and the volume, merged over the ranks.
struct vtkSparseGridRayCastMapper::Pass
{
  int Ranks = 1, Rank = 0;
  vtkDataSet* Input = nullptr;
  std::optional<sparsegrid::SparseGrid> Grid;
  vtkRenderWindow* Window = nullptr;
  int Width = 0, Height = 0, X0 = 0, Y0 = 0;
  sparsegrid::RayCamera Camera;
  sparsegrid::RenderSettings Settings;
  std::vector<float> DepthLimit;    ///< where rays stop: the depth buffer (of all ranks when local)
  std::vector<float> Frame;         ///< local: the frame so far (background and geometry)
  std::vector<float> LocalDepth;    ///< local: this rank's own depth buffer
  sparsegrid::PackedFrame Geometry; ///< local: this rank's geometry as fragments
  std::vector<std::int32_t> Pixels; ///< this rank's new (pixel, RGBA8) pairs
  std::chrono::steady_clock::time_point Start = std::chrono::steady_clock::now();
};

//------------------------------------------------------------------------------
vtkSparseGridRayCastMapper::vtkSparseGridRayCastMapper()
  : Internal(new Internals)
{
  this->SetSelection("default");
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

//------------------------------------------------------------------------------
vtkSparseGridRayCastMapper::~vtkSparseGridRayCastMapper()
{
  this->SetSelection(nullptr);
  this->SetController(nullptr);
}

//------------------------------------------------------------------------------
double* vtkSparseGridRayCastMapper::GetBounds()
{
  if (this->GetInput())
  {
    this->Update();
    if (vtkSparseGridImage::GetBounds(this->GetInput(), this->Bounds))
      return this->Bounds;
  }
  return this->Superclass::GetBounds();
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RenderMode: "
     << sparsegrid::RenderModeName(static_cast<sparsegrid::RenderMode>(this->RenderMode)) << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "Epsilon: " << this->Epsilon << "\n";
  os << indent << "Evaluation: " << this->Evaluation << "\n";
  os << indent << "LevelOfDetail: " << this->LevelOfDetail << "\n";
  os << indent << "SkipEmptySpace: " << this->SkipEmptySpace << "\n";
  os << indent << "XRayScale: " << this->XRayScale << "\n";
  os << indent << "IsoSurfaces: " << this->Internal->Surfaces.size() << "\n";
  os << indent << "RaysPerPass: " << this->RaysPerPass << "\n";
  os << indent << "PassTime: " << this->PassTime << "\n";
  os << indent << "MaximumPassTime: " << this->MaximumPassTime << "\n";
  os << indent << "RaysLimit: " << this->RaysLimit << "\n";
  os << indent << "InteractiveProxy: " << this->InteractiveProxy << "\n";
  os << indent << "ShowPreview: " << this->ShowPreview << "\n";
  os << indent << "ColorByRank: " << this->ColorByRank << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Selection: " << (this->Selection ? this->Selection : "(none)") << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "CompositeMode: " << (this->CompositeMode == LOCAL_PIXELS ? "local" : "gather")
     << "\n";
  os << indent << "CompositeBackground: " << this->CompositeBackground[0] << ", "
     << this->CompositeBackground[1] << ", " << this->CompositeBackground[2] << "\n";
  os << indent << "LastPassBudget: " << this->GetLastPassBudget() << "\n";
  os << indent << "FractionDone: " << this->GetFractionDone() << "\n";
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::SetRenderMode(int mode)
{
  mode = std::min(std::max(mode, static_cast<int>(EMISSION_ABSORPTION)), static_cast<int>(SLICE));
  const int blend[] = { COMPOSITE_BLEND, ADDITIVE_BLEND, MAXIMUM_INTENSITY_BLEND, ISOSURFACE_BLEND,
    SLICE_BLEND };
  if (this->RenderMode == mode && this->BlendMode == blend[mode])
    return;
  this->RenderMode = mode;
  this->BlendMode = blend[mode];
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::SetBlendMode(int mode)
{
  switch (mode)
  {
    case COMPOSITE_BLEND:
      return this->SetRenderMode(EMISSION_ABSORPTION);
    case ADDITIVE_BLEND:
      return this->SetRenderMode(XRAY);
    case MAXIMUM_INTENSITY_BLEND:
      return this->SetRenderMode(MAXIMUM_INTENSITY);
    case ISOSURFACE_BLEND:
      return this->SetRenderMode(ISO_SURFACES);
    case SLICE_BLEND:
      return this->SetRenderMode(SLICE);
    default:
      vtkWarningMacro("Blend mode "
        << mode
        << " is not supported by the sparse grid ray caster (it "
           "has composite, maximum intensity, additive, iso-surface and slice);"
           " the render mode stays as it is.");
  }
}

//------------------------------------------------------------------------------
bool vtkSparseGridRayCastMapper::SetRenderModeByName(const char* name)
{
  try
  {
    this->SetRenderMode(static_cast<int>(sparsegrid::RenderModeFromName(name ? name : "")));
    return true;
  }
  catch (const std::invalid_argument& error)
  {
    vtkErrorMacro(<< error.what());
    return false;
  }
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::AddIsoSurface(
  double value, double r, double g, double b, double opacity)
{
  this->Internal->Surfaces.push_back({ value, { r, g, b }, opacity });
  this->Modified();
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::RemoveAllIsoSurfaces()
{
  this->Internal->Surfaces.clear();
  this->Modified();
}

//------------------------------------------------------------------------------
int vtkSparseGridRayCastMapper::GetNumberOfIsoSurfaces()
{
  return static_cast<int>(this->Internal->Surfaces.size());
}

//------------------------------------------------------------------------------
double vtkSparseGridRayCastMapper::GetFractionDone()
{
  const Internals& in = *this->Internal;
  if (!in.Order || !in.Distribution)
    return 0.0;
  const std::int64_t total = in.Order->GetNumberOfPixels();
  const std::int64_t done = std::min(total,
    in.Planner.GetSlotsDone(sparsegrid::RayLayer::Exact) * in.Distribution->GetNumberOfParts());
  return static_cast<double>(done) / static_cast<double>(total);
}

//------------------------------------------------------------------------------
double vtkSparseGridRayCastMapper::GetLastPassBudget()
{
  return this->Internal->Planner.GetLastBudget();
}

//------------------------------------------------------------------------------
vtkIdType vtkSparseGridRayCastMapper::GetLastPassRays()
{
  return static_cast<vtkIdType>(this->Internal->Planner.GetLastPassSlots());
}

//------------------------------------------------------------------------------
int vtkSparseGridRayCastMapper::GetNumberOfPassesDone()
{
  return this->Internal->Planner.GetPasses();
}

//------------------------------------------------------------------------------
bool vtkSparseGridRayCastMapper::IsRefining()
{
  Internals& in = *this->Internal;
  if (in.Key.empty() || !in.Distribution)
    return false;
  in.Planner.SetSlotsWanted(SlotsWanted(this->RaysLimit, *in.Distribution));
  return in.Planner.IsRefining();
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::Interrupt()
{
  this->Internal->Planner.Interrupt();
}

//------------------------------------------------------------------------------
vtkIdType vtkSparseGridRayCastMapper::GetRays()
{
  return this->Internal->Stats.Rays;
}
vtkIdType vtkSparseGridRayCastMapper::GetSamples()
{
  return this->Internal->Stats.Samples;
}
double vtkSparseGridRayCastMapper::GetRenderSeconds()
{
  return this->Internal->Stats.Seconds;
}
double vtkSparseGridRayCastMapper::GetGatherSeconds()
{
  return this->Internal->GatherSeconds;
}
double vtkSparseGridRayCastMapper::GetDisplaySeconds()
{
  return this->Internal->DisplaySeconds;
}
int vtkSparseGridRayCastMapper::GetNumberOfRanks()
{
  return static_cast<int>(this->Internal->RankStats.size() / 3);
}
vtkIdType vtkSparseGridRayCastMapper::GetRankRays(int rank)
{
  return rank >= 0 && rank < this->GetNumberOfRanks()
    ? static_cast<vtkIdType>(this->Internal->RankStats[3 * rank])
    : -1;
}
vtkIdType vtkSparseGridRayCastMapper::GetRankSamples(int rank)
{
  return rank >= 0 && rank < this->GetNumberOfRanks()
    ? static_cast<vtkIdType>(this->Internal->RankStats[3 * rank + 1])
    : -1;
}
double vtkSparseGridRayCastMapper::GetRankSeconds(int rank)
{
  return rank >= 0 && rank < this->GetNumberOfRanks() ? this->Internal->RankStats[3 * rank + 2]
                                                      : -1.0;
}

//------------------------------------------------------------------------------
double vtkSparseGridRayCastMapper::GetLoadBalance()
{
  const int ranks = this->GetNumberOfRanks();
  if (ranks == 0)
    return 0.0;
  double fastest = VTK_DOUBLE_MAX, slowest = 0.0;
  for (int r = 0; r < ranks; ++r)
  {
    fastest = std::min(fastest, this->GetRankSeconds(r));
    slowest = std::max(slowest, this->GetRankSeconds(r));
  }
  return slowest > 0.0 ? fastest / slowest : 1.0;
}

//------------------------------------------------------------------------------
double vtkSparseGridRayCastMapper::GetInteractiveProxyBytes()
{
  const auto& proxy = this->Internal->Prepared.Proxy;
  return proxy ? proxy->GetMemoryBytes() : 0.0;
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::GetLastImage(int size[2], vtkUnsignedCharArray* rgba)
{
  const std::vector<unsigned char>& shown = this->Internal->Shown;
  size[0] = shown.empty() ? 0 : this->Internal->Width;
  size[1] = shown.empty() ? 0 : this->Internal->Height;
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(shown.size() / 4));
  std::copy(shown.begin(), shown.end(), rgba->GetPointer(0));
}

//------------------------------------------------------------------------------
std::vector<float> vtkSparseGridRayCastMapper::ReadFrame(
  vtkRenderWindow* window, int x0, int y0, int width, int height)
{
  vtkNew<vtkFloatArray> frameArray;
  window->GetRGBAPixelData(x0, y0, x0 + width - 1, y0 + height - 1, 0, frameArray);
  std::vector<float> frame(4 * static_cast<std::size_t>(width) * height, 0.0f);
  if (frameArray->GetNumberOfValues() == static_cast<vtkIdType>(frame.size()))
    std::copy_n(frameArray->GetPointer(0), frame.size(), frame.data());
  return frame;
}

//------------------------------------------------------------------------------
sparsegrid::RenderSettings vtkSparseGridRayCastMapper::SettingsFor(vtkVolume* volume)
{
  sparsegrid::RenderSettings settings;
  settings.Mode = static_cast<sparsegrid::RenderMode>(this->RenderMode);
  settings.StepSize = this->SampleDistance;
  settings.Epsilon = this->Epsilon;
  settings.Evaluation = static_cast<sparsegrid::EvaluationMethod>(this->Evaluation);
  settings.LevelOfDetail = this->LevelOfDetail == GLOBAL ? sparsegrid::Truncation::Global
                                                         : sparsegrid::Truncation::Blockwise;
  settings.SkipEmptySpace = this->SkipEmptySpace;
  settings.XRayScale = this->XRayScale;
  vtkVolumeProperty* property = volume->GetProperty();
  vtkColorTransferFunction* colors = property->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  settings.Transfer = TransferTable(colors, opacity, property->GetScalarOpacityUnitDistance(0));
  settings.Surfaces = this->Internal->Surfaces;
  if (settings.Surfaces.empty())
  {
    // VTK's way: the property's iso values, coloured by its transfer functions.
    vtkContourValues* values = property->GetIsoSurfaceValues();
    for (int k = 0; k < values->GetNumberOfContours(); ++k)
    {
      const double value = values->GetValue(k);
      double rgb[3];
      colors->GetColor(value, rgb);
      settings.Surfaces.push_back({ value, { rgb[0], rgb[1], rgb[2] }, opacity->GetValue(value) });
    }
  }
  settings.Shade = property->GetShade(0) != 0;
  settings.Ambient = property->GetAmbient(0);
  settings.Diffuse = property->GetDiffuse(0);
  settings.Specular = property->GetSpecular(0);
  settings.SpecularPower = property->GetSpecularPower(0);
  if (this->RenderMode == SLICE)
    settings.Slice = SlicePlane(volume);
  return settings;
}

//------------------------------------------------------------------------------
sparsegrid::Plane vtkSparseGridRayCastMapper::SlicePlane(vtkVolume* volume)
{
  auto* plane = vtkPlane::SafeDownCast(volume->GetProperty()->GetSliceFunction());
  if (!plane)
    throw std::invalid_argument("slice mode needs a vtkPlane as the volume property's slice "
                                "function (vtkVolumeProperty::SetSliceFunction)");
  // The rays run in the volume's own coordinates: the world plane is brought there, its origin
  // by the inverse of the volume's matrix, its normal by the matrix's transpose.
  vtkNew<vtkMatrix4x4> toVolume;
  vtkMatrix4x4::Invert(volume->GetMatrix(), toVolume);
  double origin[4] = { 0, 0, 0, 1 }, normal[3];
  plane->GetOrigin(origin);
  plane->GetNormal(normal);
  // The plane's zero set, which a subclass may shift off its origin (ParaView's offset).
  const double shift = plane->EvaluateFunction(origin) / vtkMath::Dot(normal, normal);
  for (int a = 0; a < 3; ++a)
    origin[a] -= shift * normal[a];
  toVolume->MultiplyPoint(origin, origin);
  sparsegrid::Plane slice;
  for (int a = 0; a < 3; ++a)
  {
    slice.Origin[a] = origin[a] / origin[3];
    slice.Normal[a] = 0.0;
    for (int k = 0; k < 3; ++k)
      slice.Normal[a] += volume->GetMatrix()->GetElement(k, a) * normal[k];
  }
  return slice;
}

//------------------------------------------------------------------------------
bool vtkSparseGridRayCastMapper::OnAllRanks(const std::function<void()>& step)
{
  std::string error;
  try
  {
    step();
  }
  catch (const std::exception& e)
  {
    error = *e.what() ? e.what() : "unknown error";
  }
  catch (...)
  {
    error = "unknown error";
  }
  int mine = error.empty() ? 1 : 0, all = mine;
  if (this->Controller && this->Controller->GetNumberOfProcesses() > 1)
    this->Controller->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  if (all == 1)
    return true;
  vtkErrorMacro("Cannot render: " << (error.empty() ? "another rank could not" : error));
  // The next Render() starts afresh.
  this->Internal->Key.clear();
  this->Internal->Caster.reset();
  this->Internal->ProxyCaster.reset();
  return false;
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::Prepare(vtkRenderer* renderer, vtkVolume* volume, Pass& pass)
{
  std::string error;
  pass.Input = this->GetInput();
  pass.Grid = vtkSparseGridImage::Extract(pass.Input, error);
  if (!pass.Grid)
    throw std::runtime_error(error);
  renderer->GetTiledSizeAndOrigin(&pass.Width, &pass.Height, &pass.X0, &pass.Y0);
  if (pass.Width < 1 || pass.Height < 1)
    return;
  // The per-pixel buffers (image, depths, frame, preview sources, the pixel order): about 64 bytes
  // a pixel, and the interpolated preview (its input, output and pyramid) about 60 more, refused
  // up front rather than failing half-way; the local mode's merge of the ranks' frames (packed,
  // merged, the local depth) adds about 24.
  const bool local = this->CompositeMode == LOCAL_PIXELS;
  sparsegrid::RequireMemory((local ? 148.0 : 124.0) * pass.Width * pass.Height,
    "the ray caster's buffers for a " + std::to_string(pass.Width) + " x " +
      std::to_string(pass.Height) + " image");

  // Camera: world -> clip of the renderer times the volume's model matrix.
  vtkNew<vtkMatrix4x4> viewProjection;
  vtkMatrix4x4::Multiply4x4(renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
                              renderer->GetTiledAspectRatio(), -1, 1),
    volume->GetMatrix(), viewProjection);
  for (int k = 0; k < 16; ++k)
    pass.Camera.ViewProjection[k] = viewProjection->GetElement(k / 4, k % 4);
  pass.Camera.Width = pass.Width;
  pass.Camera.Height = pass.Height;
  pass.Settings = this->SettingsFor(volume);

  // Rays stop at the opaque geometry already drawn.
  pass.Window = renderer->GetRenderWindow();
  pass.DepthLimit.assign(static_cast<std::size_t>(pass.Width) * pass.Height, 1.0f);
  pass.Window->GetZbufferData(
    pass.X0, pass.Y0, pass.X0 + pass.Width - 1, pass.Y0 + pass.Height - 1, pass.DepthLimit.data());
  if (local)
  {
    pass.Frame = this->ReadFrame(pass.Window, pass.X0, pass.Y0, pass.Width, pass.Height);
    pass.LocalDepth = pass.DepthLimit;
    pass.Geometry = sparsegrid::PackFrame(pass.DepthLimit, pass.Frame);
  }
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::MergeGeometry(Pass& pass)
{
  // A compositor gives each rank only part of the geometry (ParaView draws an outline on rank 0
  // only), but a ray must stop at and blend over the nearest geometry of all ranks, as on one rank.
  Internals& in = *this->Internal;
  const std::size_t count = pass.DepthLimit.size();
  if (pass.Ranks == 1)
  {
    in.MergedFrame = std::move(pass.Geometry.Fragments);
  }
  else
  {
    // Merge only when some rank's geometry changed: progressive passes keep the frame.
    int changed = pass.Geometry.Hash != in.LocalFrameHash || in.MergedFrame.size() != count ? 1 : 0;
    int anyChanged = 0;
    this->Controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
    if (anyChanged)
    {
      in.MergedFrame.assign(count, 0);
      this->Controller->AllReduce(pass.Geometry.Fragments.data(), in.MergedFrame.data(),
        static_cast<vtkIdType>(count), vtkCommunicator::MIN_OP);
    }
  }
  in.LocalFrameHash = pass.Geometry.Hash;
  pass.DepthLimit = sparsegrid::FragmentDepths(in.MergedFrame);
}

//------------------------------------------------------------------------------
std::string vtkSparseGridRayCastMapper::RestartKey(const Pass& pass)
{
  // Anything that changes the image restarts the progressive sequence.
  const sparsegrid::RenderSettings& s = pass.Settings;
  std::ostringstream key;
  key.precision(17);
  for (double v : pass.Camera.ViewProjection)
    key << v << ' ';
  key << pass.Width << ' ' << pass.Height << ' ' << this->RenderMode << ' ' << this->SampleDistance
      << ' ' << this->Epsilon << ' ' << this->Evaluation << ' ' << this->LevelOfDetail << ' '
      << this->SkipEmptySpace << ' ' << this->XRayScale << ' ' << this->InteractiveProxy << ' '
      << this->ShowPreview << ' ' << s.Transfer.Min << ' ' << s.Transfer.Max << ' '
      << s.Transfer.UnitDistance << ' ' << s.Shade << ' ' << s.Ambient << ' ' << s.Diffuse << ' '
      << s.Specular << ' ' << s.SpecularPower << ' ' << pass.Ranks << ' '
      << (this->Selection ? this->Selection : "") << ' ' << pass.Grid->GetCoefficients() << ' '
      << pass.Input->GetMTime() << ' ';
  for (const auto& e : s.Transfer.Table)
    key << e[0] << ',' << e[1] << ',' << e[2] << ',' << e[3] << ' ';
  for (const auto& iso : s.Surfaces)
    key << iso.Value << ',' << iso.Color[0] << ',' << iso.Color[1] << ',' << iso.Color[2] << ','
        << iso.Opacity << ' ';
  for (int a = 0; a < 3; ++a)
    key << s.Slice.Origin[a] << ',' << s.Slice.Normal[a] << ' ';
  std::uint64_t depthHash = sparsegrid::HashStart;
  for (float z : pass.DepthLimit)
  {
    std::uint32_t bits;
    std::memcpy(&bits, &z, 4);
    depthHash = sparsegrid::HashWord(depthHash, bits);
  }
  key << depthHash;
  return key.str();
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::RestartIfChanged(Pass& pass)
{
  Internals& in = *this->Internal;
  std::string key = this->RestartKey(pass);
  if (key == in.Key)
    return;
  const sparsegrid::SparseGrid& grid = *pass.Grid;
  // The level-of-detail table depends on the data only: camera changes keep it.
  std::ostringstream data;
  data << grid.GetCoefficients() << ' ' << pass.Input->GetMTime();
  if (in.DataKey != data.str())
    in.Prepared = sparsegrid::RayPreparation();
  in.DataKey = data.str();
  in.Grid = grid;
  in.Settings = pass.Settings;
  // Checked now rather than at the first ray (the casters check them again).
  sparsegrid::RayCaster::CheckSettings(grid, pass.Settings);
  in.Caster.reset();
  in.ProxyCaster.reset();
  // Interactive passes begin with the proxy's rays, which only previews show.
  const bool proxy = this->InteractiveProxy && this->ShowPreview && this->RenderMode != SLICE;
  // The assignment depends only on size, ranks and selection: camera changes keep it.
  const sparsegrid::Selection selection =
    sparsegrid::SelectionFromName(this->Selection ? this->Selection : "default");
  if (!in.Distribution || in.Width != pass.Width || in.Height != pass.Height ||
    in.Distribution->GetNumberOfParts() != pass.Ranks || in.Choice != selection)
  {
    in.Order = sparsegrid::PixelOrder::Get(pass.Width, pass.Height);
    in.Distribution =
      std::make_unique<sparsegrid::RayDistribution>(in.Order, pass.Ranks, selection);
    in.Choice = selection;
  }
  in.RayEnds = sparsegrid::RayEnds(pass.Camera, grid.GetBounds(), pass.DepthLimit.data(),
    this->RenderMode == SLICE ? &pass.Settings.Slice : nullptr, this->NumberOfThreads);
  in.Planner.Restart(in.Distribution->GetNumberOfSlots(), proxy);
  in.Width = pass.Width;
  in.Height = pass.Height;
  in.Camera = pass.Camera;
  in.DepthLimit = std::move(pass.DepthLimit);
  in.Stats = sparsegrid::RayStatistics();
  in.GatherSeconds = in.DisplaySeconds = 0.0;
  in.Image.assign(4 * static_cast<std::size_t>(pass.Width) * pass.Height, 0);
  in.ProxyImage.assign(proxy ? in.Image.size() : 0, 0);
  in.Key = std::move(key);
}

//------------------------------------------------------------------------------
double vtkSparseGridRayCastMapper::PassBudget(vtkVolume* volume)
{
  // Whether a pass has a limit follows from settings alike on every rank.
  if (this->RaysPerPass > 0 || this->PassTime < 0.0)
    return 0.0;
  double budget = this->PassTime > 0.0 ? this->PassTime : volume->GetAllocatedRenderTime();
  if (this->PassTime == 0.0 && this->MaximumPassTime > 0.0)
    budget = std::min(budget, this->MaximumPassTime);
  return std::max(budget, 1e-6);
}

//------------------------------------------------------------------------------
sparsegrid::RayCaster& vtkSparseGridRayCastMapper::CasterFor(sparsegrid::RayLayer layer)
{
  Internals& in = *this->Internal;
  const bool exact = layer == sparsegrid::RayLayer::Exact;
  std::unique_ptr<sparsegrid::RayCaster>& caster = exact ? in.Caster : in.ProxyCaster;
  if (!caster)
  {
    sparsegrid::RenderSettings settings = in.Settings;
    if (!exact)
      settings.Evaluation = sparsegrid::EvaluationMethod::Proxy;
    caster = std::make_unique<sparsegrid::RayCaster>(*in.Grid, settings, in.Prepared);
    // What it made, for the casters of later sequences.
    const sparsegrid::RayPreparation& made = caster->GetPreparation();
    if (made.Walk)
      in.Prepared.Walk = made.Walk;
    if (made.Blocks)
      in.Prepared.Blocks = made.Blocks;
    if (made.Proxy)
      in.Prepared.Proxy = made.Proxy;
  }
  return *caster;
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::CastSlots(
  Pass& pass, sparsegrid::RayLayer layer, std::int64_t first, std::int64_t slots)
{
  // This rank's rays in these slots, found in time proportional to their number.
  Internals& in = *this->Internal;
  const std::vector<std::int64_t> rays = in.Distribution->PixelsOf(pass.Rank, first, first + slots);
  const std::int64_t count = static_cast<std::int64_t>(rays.size());
  std::vector<float> rgba(4 * static_cast<std::size_t>(count));
  std::vector<float> depth(static_cast<std::size_t>(count));
  // The statistics count the exact rays: the proxy's are previews.
  sparsegrid::RayStatistics previewStats;
  const bool exact = layer == sparsegrid::RayLayer::Exact;
  this->CasterFor(layer).Render(in.Camera, rays.data(), count, rgba.data(), depth.data(),
    in.DepthLimit.data(), this->NumberOfThreads, exact ? in.Stats : previewStats);
  const std::vector<std::int32_t> pixels = sparsegrid::PackPixels(rays.data(), count, rgba.data());
  pass.Pixels.insert(pass.Pixels.end(), pixels.begin(), pixels.end());
}

//------------------------------------------------------------------------------
std::vector<std::int32_t> vtkSparseGridRayCastMapper::CollectPixels(
  const std::vector<std::int32_t>& mine, bool everywhere)
{
  // Every rank's (pixel, RGBA8) pairs, on rank 0 or on every rank.
  const int ranks = this->Controller->GetNumberOfProcesses();
  vtkIdType length = static_cast<vtkIdType>(mine.size());
  std::vector<vtkIdType> lengths(ranks, 0), offsets(ranks, 0);
  if (everywhere)
    this->Controller->AllGather(&length, lengths.data(), 1);
  else
    this->Controller->Gather(&length, lengths.data(), 1, 0);
  std::vector<std::int32_t> received;
  if (everywhere || this->Controller->GetLocalProcessId() == 0)
  {
    for (int r = 1; r < ranks; ++r)
      offsets[r] = offsets[r - 1] + lengths[r - 1];
    received.resize(static_cast<std::size_t>(offsets[ranks - 1] + lengths[ranks - 1]));
  }
  if (everywhere)
    this->Controller->AllGatherV(
      mine.data(), received.data(), length, lengths.data(), offsets.data());
  else
    this->Controller->GatherV(
      mine.data(), received.data(), length, lengths.data(), offsets.data(), 0);
  return received;
}

//------------------------------------------------------------------------------
bool vtkSparseGridRayCastMapper::GatherPixels(Pass& pass)
{
  // Rank 0 gathers every rank's statistics; in gathered compositing also their new pixels.
  Internals& in = *this->Internal;
  const auto start = std::chrono::steady_clock::now();
  std::vector<double> stats = { static_cast<double>(in.Stats.Rays),
    static_cast<double>(in.Stats.Samples), in.Stats.Seconds };
  in.RankStats.assign(3 * static_cast<std::size_t>(pass.Ranks), 0.0);
  if (pass.Ranks > 1)
    this->Controller->Gather(stats.data(), in.RankStats.data(), 3, 0);
  else
    in.RankStats = stats;

  // Local compositing: every rank interpolates its pixels between all ranks' rays, so until the
  // image is complete every rank receives every new pixel.
  const bool local = this->CompositeMode == LOCAL_PIXELS;
  const bool complete = in.Planner.GetSlotsDone(sparsegrid::RayLayer::Exact) * pass.Ranks >=
    in.Order->GetNumberOfPixels();
  std::vector<std::int32_t> received;
  if (pass.Ranks == 1 || (local && complete))
    received = std::move(pass.Pixels);
  else
    received = this->CollectPixels(pass.Pixels, local);
  in.GatherSeconds += SecondsSince(start);
  const bool displays = this->CompositeMode == LOCAL_PIXELS || pass.Rank == 0;
  if (displays)
    sparsegrid::UnpackPixels(received.data(), received.size() / 2,
      in.Planner.GetLastPassLayer() == sparsegrid::RayLayer::Proxy ? in.ProxyImage : in.Image);
  return displays;
}

//------------------------------------------------------------------------------
std::vector<unsigned char> vtkSparseGridRayCastMapper::InterpolatedPreview(
  const std::vector<unsigned char>& rays, std::int64_t rendered, std::vector<std::int64_t>& sources)
{
  // The premultiplied RGBA8 of every pixel after the first `rendered` rays (all of them known
  // on this rank), each pixel its own source, or -1 where no ray has ended as its own yet.
  Internals& in = *this->Internal;
  const std::size_t pixels = in.RayEnds.size();
  std::vector<float> values(4 * pixels), filled;
  for (std::size_t k = 0; k < values.size(); ++k)
    values[k] = rays[k] / 255.0f;
  // Rays that miss the volume are transparent: nothing to interpolate, the frame shows there.
  // With every ray known (the proxy's whole layer) that is all the reconstruction would do.
  std::vector<unsigned char> valid(pixels);
  if (rendered >= static_cast<std::int64_t>(pixels))
  {
    for (std::size_t p = 0; p < pixels; ++p)
      valid[p] = in.RayEnds[p] != sparsegrid::RayMissesVolume;
  }
  else
  {
    std::vector<unsigned char> known(pixels, 0);
    const std::vector<std::int64_t>& order = in.Order->GetOrder();
    for (std::int64_t x = 0; x < rendered; ++x)
      known[static_cast<std::size_t>(order[x])] = 1;
    filled.assign(4 * pixels, 0.0f);
    valid = sparsegrid::Reconstruct(in.Width, in.Height, 4, values.data(), known.data(),
      in.RayEnds.data(), filled.data(), this->NumberOfThreads, sparsegrid::RayMissesVolume);
  }
  const std::vector<float>& colours = filled.empty() ? values : filled;
  std::vector<unsigned char> image(4 * pixels, 0);
  sources.assign(pixels, -1);
  for (std::size_t p = 0; p < pixels; ++p)
  {
    if (!valid[p])
      continue;
    sources[p] = static_cast<std::int64_t>(p);
    for (int c = 0; c < 4; ++c)
      image[4 * p + c] = sparsegrid::Quantize(colours[4 * p + c]);
  }
  return image;
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::Display(Pass& pass)
{
  // Rendered pixels, the rest interpolated (or, by rank, their block's source), composited over the
  // frame here rather than by GL blending, so that colour and alpha both come out right for a later
  // compositor.
  Internals& in = *this->Internal;
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t pixels = in.Order->GetNumberOfPixels();
  const std::int64_t rendered =
    std::min(pixels, in.Planner.GetSlotsDone(sparsegrid::RayLayer::Exact) * pass.Ranks);
  std::vector<std::int64_t> sources;
  std::vector<unsigned char> interpolated;
  if (this->ShowPreview && !this->ColorByRank && rendered < pixels &&
    in.Planner.GetPreviewLayer() == sparsegrid::RayLayer::Proxy)
  {
    // The proxy's rays interpolated, and the exact rays cast so far in their place.
    const std::int64_t previewed =
      std::min(pixels, in.Planner.GetSlotsDone(sparsegrid::RayLayer::Proxy) * pass.Ranks);
    interpolated = this->InterpolatedPreview(in.ProxyImage, previewed, sources);
    for (std::int64_t x = 0; x < rendered; ++x)
    {
      const auto pixel = static_cast<std::size_t>(in.Order->PixelAt(x));
      std::copy_n(&in.Image[4 * pixel], 4, &interpolated[4 * pixel]);
      sources[pixel] = static_cast<std::int64_t>(pixel);
    }
  }
  else if (this->ShowPreview && !this->ColorByRank && rendered < pixels)
  {
    // Every pixel shows itself, interpolated between rendered rays that end as its own does.
    interpolated = this->InterpolatedPreview(in.Image, rendered, sources);
  }
  else if (this->ShowPreview || rendered == pixels)
  {
    // Colour by rank shows which rank's ray stands in: the block preview.
    sources = sparsegrid::PreviewSources(*in.Order, rendered, in.RayEnds);
  }
  else
  {
    sources.assign(static_cast<std::size_t>(pixels), -1);
    for (std::int64_t x = 0; x < rendered; ++x)
    {
      const std::int64_t pixel = in.Order->PixelAt(x);
      sources[static_cast<std::size_t>(pixel)] = pixel;
    }
  }
  sparsegrid::CompositeInput input;
  input.Sources = &sources;
  input.Image = interpolated.empty() ? &in.Image : &interpolated;
  input.ColorByRank = this->ColorByRank;
  input.OwnerOf = [&in](std::int64_t pixel)
  { return in.Distribution->OwnerOf(in.Order->GetPositions()[static_cast<std::size_t>(pixel)]); };
  const int x1 = pass.X0 + pass.Width - 1, y1 = pass.Y0 + pass.Height - 1;
  if (this->CompositeMode == LOCAL_PIXELS)
  {
    // This rank's own geometry and depth stay as drawn except at its volume pixels, which already
    // hold every rank's geometry and so must win the depth composite.
    const std::array<double, 3> background = { this->CompositeBackground[0],
      this->CompositeBackground[1], this->CompositeBackground[2] };
    in.Shown = sparsegrid::CompositeLocal(
      input, pass.Rank, in.MergedFrame, in.DepthLimit, background, pass.Frame, pass.LocalDepth);
    pass.Window->SetRGBAPixelData(pass.X0, pass.Y0, x1, y1, pass.Frame.data(), 0, 0);
    // After the colour: drawing pixels may touch the depth buffer.
    pass.Window->SetZbufferData(pass.X0, pass.Y0, x1, y1, pass.LocalDepth.data());
  }
  else
  {
    std::vector<float> frame =
      this->ReadFrame(pass.Window, pass.X0, pass.Y0, pass.Width, pass.Height);
    in.Shown = sparsegrid::CompositeGathered(input, frame);
    pass.Window->SetRGBAPixelData(pass.X0, pass.Y0, x1, y1, frame.data(), 0, 0);
  }
  in.DisplaySeconds += SecondsSince(start);
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  if (vtkAlgorithm* producer = this->GetInputAlgorithm())
    producer->Update();
  // Each step that can fail runs on every rank and is agreed on before the next collective: a
  // failure anywhere stops all ranks at the same point, is reported, and the next Render()
  // starts afresh.
  Pass pass;
  pass.Ranks = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  pass.Rank = this->Controller ? this->Controller->GetLocalProcessId() : 0;
  if (!this->OnAllRanks([&] { this->Prepare(renderer, volume, pass); }) || pass.Width < 1 ||
    pass.Height < 1)
    return;
  if (this->CompositeMode == LOCAL_PIXELS)
    this->MergeGeometry(pass);
  if (!this->OnAllRanks([&] { this->RestartIfChanged(pass); }))
    return;
  // The planner decides the pass's layer and slots, with every rank alike.
  Internals& in = *this->Internal;
  sparsegrid::PassRequest request;
  request.Budget = this->PassBudget(volume);
  request.SlotsPerPass = this->RaysPerPass;
  request.Spent = SecondsSince(pass.Start);
  request.Overhead = in.OwnOverhead;
  in.Planner.SetSlotsWanted(SlotsWanted(this->RaysLimit, *in.Distribution));
  ControllerAgreement ranks(this->Controller);
  auto cast = [&](sparsegrid::RayLayer layer, std::int64_t first, std::int64_t slots)
  { this->CastSlots(pass, layer, first, slots); };
  auto progress = [this] { this->UpdateProgress(this->GetFractionDone()); };
  if (!this->OnAllRanks([&] { in.Planner.Pass(request, ranks, cast, progress); }))
    return;
  const auto shown = std::chrono::steady_clock::now();
  const bool displays = this->GatherPixels(pass);
  this->OnAllRanks(
    [&]
    {
      if (displays)
        this->Display(pass);
    });
  in.OwnOverhead = SecondsSince(shown);
}
