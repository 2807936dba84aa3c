#include "vtkSparseGridRayCastMapper.h"

#include "sgPixelOrder.h"
#include "sgPreview.h"
#include "sgMemory.h"
#include "sgRayCaster.h"
#include "sgRayDistribution.h"
#include "vtkSparseGridImage.h"

#include "vtkAlgorithm.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommunicator.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

vtkStandardNewMacro(vtkSparseGridRayCastMapper);
vtkCxxSetObjectMacro(vtkSparseGridRayCastMapper, Controller, vtkMultiProcessController);

namespace
{
double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

constexpr int TableSize = 256;

/// A distinct colour per rank for the colour-by-rank view.
std::array<double, 3> RankColor(int rank)
{
  const double hue = std::fmod(rank * 0.6180339887498949, 1.0) * 6.0;
  const int sector = static_cast<int>(hue);
  const double f = hue - sector;
  const double v = 1.0, s = 0.75, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector % 6)
  {
    case 0:
      return { v, t, p };
    case 1:
      return { q, v, p };
    case 2:
      return { p, v, t };
    case 3:
      return { p, q, v };
    case 4:
      return { t, p, v };
    default:
      return { v, p, q };
  }
}

unsigned char Quantize(float v)
{
  return static_cast<unsigned char>(std::lround(std::min(1.0f, std::max(0.0f, v)) * 255.0f));
}

/// A pixel as (depth bits, RGBA8): the smallest value is the nearest fragment, and ties between
/// ranks resolve the same way in any reduction order.
unsigned long long PackFragment(float depth, const float* rgba)
{
  std::uint32_t bits;
  std::memcpy(&bits, &depth, 4);
  std::uint32_t color = 0;
  for (int c = 0; c < 4; ++c)
    color |= static_cast<std::uint32_t>(Quantize(rgba[c])) << (8 * c);
  return (static_cast<unsigned long long>(bits) << 32) | color;
}
/// The slots a progressive sequence renders in all: every slot, or those a ray limit leaves.
std::int64_t SlotsWanted(vtkIdType raysLimit, const sparsegrid::RayDistribution& distribution)
{
  const std::int64_t all = distribution.GetNumberOfSlots();
  return raysLimit > 0 ? std::min<std::int64_t>(raysLimit, all) : all;
}
} // namespace

struct vtkSparseGridRayCastMapper::Internals
{
  std::vector<sparsegrid::IsoSurface> Surfaces;
  std::string Key;
  std::unique_ptr<sparsegrid::RayCaster> Caster;
  std::string DataKey; ///< the grid the Caster's level-of-detail table was built for
  std::shared_ptr<const sparsegrid::PixelOrder> Order;
  std::unique_ptr<sparsegrid::RayDistribution> Distribution;
  sparsegrid::Selection Choice = sparsegrid::DefaultSelection;
  std::int64_t SlotsDone = 0;
  int Passes = 0;
  std::atomic<bool> Interrupted{ false };
  int Width = 0, Height = 0;
  sparsegrid::RayCamera Camera;
  std::vector<float> DepthLimit;
  std::vector<unsigned char> RayEnds; ///< how each pixel's ray ends (sparsegrid::RayEnd), for previews
  std::vector<unsigned char> Image; // premultiplied RGBA8 of the rendered pixels (rank 0, or own)
  std::vector<unsigned char> Shown; // rank 0: what was last drawn (straight RGBA8)
  std::uint64_t LocalFrameHash = 0;           // local mode: this rank's geometry last merged
  std::vector<unsigned long long> MergedFrame; // local mode: every rank's nearest geometry
  sparsegrid::RayStatistics Stats;
  std::vector<double> RankStats; // rank 0: rays, samples, seconds per rank
  double GatherSeconds = 0.0, DisplaySeconds = 0.0;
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
void vtkSparseGridRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  const char* modes[] = { "dvr", "xray", "mip", "iso" };
  os << indent << "RenderMode: " << modes[this->RenderMode] << "\n";
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "Epsilon: " << this->Epsilon << "\n";
  os << indent << "Evaluation: " << this->Evaluation << "\n";
  os << indent << "LevelOfDetail: " << this->LevelOfDetail << "\n";
  os << indent << "SkipEmptySpace: " << this->SkipEmptySpace << "\n";
  os << indent << "XRayScale: " << this->XRayScale << "\n";
  os << indent << "IsoSurfaces: " << this->Internal->Surfaces.size() << "\n";
  os << indent << "RaysPerPass: " << this->RaysPerPass << "\n";
  os << indent << "RaysLimit: " << this->RaysLimit << "\n";
  os << indent << "ShowPreview: " << this->ShowPreview << "\n";
  os << indent << "ColorByRank: " << this->ColorByRank << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Selection: " << (this->Selection ? this->Selection : "(none)") << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "CompositeMode: " << (this->CompositeMode == LOCAL_PIXELS ? "local" : "gather") << "\n";
  os << indent << "FractionDone: " << this->GetFractionDone() << "\n";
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
void vtkSparseGridRayCastMapper::AddIsoSurface(double value, double r, double g, double b, double opacity)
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
  const std::int64_t done = std::min(total, in.SlotsDone * in.Distribution->GetNumberOfParts());
  return static_cast<double>(done) / static_cast<double>(total);
}

//------------------------------------------------------------------------------
int vtkSparseGridRayCastMapper::GetNumberOfPassesDone()
{
  return this->Internal->Passes;
}

//------------------------------------------------------------------------------
bool vtkSparseGridRayCastMapper::IsRefining()
{
  const Internals& in = *this->Internal;
  return in.Caster && in.Distribution && !in.Interrupted &&
    in.SlotsDone < SlotsWanted(this->RaysLimit, *in.Distribution);
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::Interrupt()
{
  this->Internal->Interrupted = true;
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
  return rank >= 0 && rank < this->GetNumberOfRanks() ? this->Internal->RankStats[3 * rank + 2] : -1.0;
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
void vtkSparseGridRayCastMapper::MergeGeometry(std::vector<float>& depth, const std::vector<float>& frame)
{
  // A compositor gives each rank only part of the geometry (ParaView draws an outline on rank 0
  // only), but a ray must stop at and blend over the nearest geometry of all ranks, as on one rank.
  Internals& in = *this->Internal;
  const std::size_t count = depth.size();
  std::vector<unsigned long long> packed(count);
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (std::size_t p = 0; p < count; ++p)
  {
    packed[p] = PackFragment(depth[p], &frame[4 * p]);
    hash = (hash ^ packed[p]) * 0x100000001b3ULL;
  }
  const int ranks = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  if (ranks == 1)
  {
    in.MergedFrame = std::move(packed);
  }
  else
  {
    // Merge only when some rank's geometry changed: progressive passes keep the frame.
    int changed = hash != in.LocalFrameHash || in.MergedFrame.size() != count ? 1 : 0;
    int anyChanged = 0;
    this->Controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
    if (anyChanged)
    {
      in.MergedFrame.assign(count, 0);
      this->Controller->AllReduce(packed.data(), in.MergedFrame.data(),
        static_cast<vtkIdType>(count), vtkCommunicator::MIN_OP);
    }
  }
  in.LocalFrameHash = hash;
  for (std::size_t p = 0; p < count; ++p)
  {
    const std::uint32_t bits = static_cast<std::uint32_t>(in.MergedFrame[p] >> 32);
    std::memcpy(&depth[p], &bits, 4);
  }
}

//------------------------------------------------------------------------------
void vtkSparseGridRayCastMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  Internals& in = *this->Internal;
  if (vtkAlgorithm* producer = this->GetInputAlgorithm())
  {
    producer->Update();
  }
  vtkDataSet* input = this->GetInput();
  std::string error;
  const std::optional<sparsegrid::SparseGrid> carried = vtkSparseGridImage::Extract(input, error);
  const int ranks = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  const int rank = this->Controller ? this->Controller->GetLocalProcessId() : 0;
  // Every rank must take the same way through the collectives below: a failure anywhere stops all.
  auto everywhere = [&](bool ok) {
    int mine = ok ? 1 : 0, all = mine;
    if (ranks > 1)
      this->Controller->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
    return all == 1;
  };
  if (!everywhere(carried.has_value()))
  {
    if (carried)
      vtkErrorMacro("Cannot render: another rank could not");
    else
      vtkErrorMacro("Cannot render: " << error);
    return;
  }
  const sparsegrid::SparseGrid& grid = *carried;
  error.clear();

  int width, height, x0, y0;
  renderer->GetTiledSizeAndOrigin(&width, &height, &x0, &y0);
  if (width < 1 || height < 1)
    return;
  // The per-pixel buffers (image, depths, frame, preview sources, the pixel order): about 64 bytes
  // a pixel, refused up front rather than failing half-way; the local mode's merge of the ranks'
  // frames (packed, merged, the local depth) adds about 24.
  const double bytesPerPixel = this->CompositeMode == LOCAL_PIXELS ? 88.0 : 64.0;
  try
  {
    sparsegrid::RequireMemory(bytesPerPixel * width * height,
      "the ray caster's buffers for a " + std::to_string(width) + " x " + std::to_string(height) + " image");
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (!everywhere(error.empty()))
  {
    vtkErrorMacro("Cannot render: " << (error.empty() ? "another rank could not" : error));
    return;
  }

  // Camera: world -> clip of the renderer times the volume's model matrix.
  vtkNew<vtkMatrix4x4> viewProjection;
  vtkMatrix4x4::Multiply4x4(renderer->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
                              renderer->GetTiledAspectRatio(), -1, 1),
    volume->GetMatrix(), viewProjection);
  sparsegrid::RayCamera camera;
  for (int k = 0; k < 16; ++k)
    camera.ViewProjection[k] = viewProjection->GetElement(k / 4, k % 4);
  camera.Width = width;
  camera.Height = height;

  // Settings from the mapper and the volume property.
  sparsegrid::RenderSettings settings;
  settings.Mode = static_cast<sparsegrid::RenderMode>(this->RenderMode);
  settings.StepSize = this->SampleDistance;
  settings.Epsilon = this->Epsilon;
  settings.Evaluation = static_cast<sparsegrid::EvaluationMethod>(this->Evaluation);
  settings.LevelOfDetail =
    this->LevelOfDetail == GLOBAL ? sparsegrid::Truncation::Global : sparsegrid::Truncation::Blockwise;
  settings.SkipEmptySpace = this->SkipEmptySpace;
  settings.XRayScale = this->XRayScale;
  settings.Surfaces = in.Surfaces;
  vtkVolumeProperty* property = volume->GetProperty();
  vtkColorTransferFunction* colors = property->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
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
  settings.Transfer.Min = range[0];
  settings.Transfer.Max = range[1];
  settings.Transfer.UnitDistance = property->GetScalarOpacityUnitDistance(0);
  settings.Transfer.Table.resize(TableSize);
  for (int k = 0; k < TableSize; ++k)
  {
    const double v = range[0] + (range[1] - range[0]) * k / (TableSize - 1);
    double rgb[3];
    colors->GetColor(v, rgb);
    settings.Transfer.Table[k] = { static_cast<float>(rgb[0]), static_cast<float>(rgb[1]),
      static_cast<float>(rgb[2]), static_cast<float>(opacity->GetValue(v)) };
  }
  settings.Shade = property->GetShade(0) != 0;
  settings.Ambient = property->GetAmbient(0);
  settings.Diffuse = property->GetDiffuse(0);
  settings.Specular = property->GetSpecular(0);
  settings.SpecularPower = property->GetSpecularPower(0);

  // Rays stop at the opaque geometry already drawn.
  vtkRenderWindow* window = renderer->GetRenderWindow();
  const std::size_t pixelCount = static_cast<std::size_t>(width) * height;
  std::vector<float> depthLimit(pixelCount, 1.0f);
  window->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, depthLimit.data());
  const bool local = this->CompositeMode == LOCAL_PIXELS;
  std::vector<float> frame; // the frame so far (background and geometry)
  std::vector<float> localDepth;
  if (local)
  {
    frame = this->ReadFrame(window, x0, y0, width, height);
    localDepth = depthLimit;
    this->MergeGeometry(depthLimit, frame);
  }

  // Anything that changes the image restarts the progressive sequence.
  std::ostringstream key;
  key.precision(17);
  for (double v : camera.ViewProjection)
    key << v << ' ';
  key << width << ' ' << height << ' ' << this->RenderMode << ' ' << this->SampleDistance << ' '
      << this->Epsilon << ' ' << this->Evaluation << ' ' << this->LevelOfDetail << ' '
      << this->SkipEmptySpace << ' ' << this->XRayScale << ' ' << range[0] << ' ' << range[1] << ' '
      << settings.Transfer.UnitDistance << ' ' << settings.Shade << ' ' << settings.Ambient << ' '
      << settings.Diffuse << ' ' << settings.Specular << ' ' << settings.SpecularPower << ' '
      << ranks << ' ' << (this->Selection ? this->Selection : "") << ' '
      << grid.GetCoefficients() << ' ' << input->GetMTime() << ' ';
  for (const auto& e : settings.Transfer.Table)
    key << e[0] << ',' << e[1] << ',' << e[2] << ',' << e[3] << ' ';
  for (const auto& s : in.Surfaces)
    key << s.Value << ',' << s.Color[0] << ',' << s.Color[1] << ',' << s.Color[2] << ',' << s.Opacity << ' ';
  std::uint64_t depthHash = 0xcbf29ce484222325ULL;
  for (float z : depthLimit)
  {
    std::uint32_t bits;
    std::memcpy(&bits, &z, 4);
    depthHash = (depthHash ^ bits) * 0x100000001b3ULL;
  }
  key << depthHash;

  try
  {
    if (key.str() != in.Key)
    {
      in.Key = key.str();
      // The level-of-detail table depends on the data only: camera changes keep it.
      std::ostringstream data;
      data << grid.GetCoefficients() << ' ' << input->GetMTime();
      std::shared_ptr<const sparsegrid::WalkTerms> walk;
      if (in.Caster && in.DataKey == data.str())
        walk = in.Caster->GetSharedWalkTerms();
      in.DataKey = data.str();
      in.Caster = std::make_unique<sparsegrid::RayCaster>(grid, settings, walk);
      // The assignment depends only on size, ranks and selection: camera changes keep it.
      const sparsegrid::Selection selection =
        sparsegrid::SelectionFromName(this->Selection ? this->Selection : "default");
      if (!in.Distribution || in.Width != width || in.Height != height ||
        in.Distribution->GetNumberOfParts() != ranks || in.Choice != selection)
      {
        in.Order = sparsegrid::PixelOrder::Get(width, height);
        in.Distribution = std::make_unique<sparsegrid::RayDistribution>(in.Order, ranks, selection);
        in.Choice = selection;
      }
      in.SlotsDone = 0;
      in.Passes = 0;
      in.Interrupted = false;
      in.Width = width;
      in.Height = height;
      in.Camera = camera;
      in.DepthLimit = std::move(depthLimit);
      in.RayEnds = sparsegrid::RayEnds(camera, grid.GetBounds(), in.DepthLimit.data());
      in.Stats = sparsegrid::RayStatistics();
      in.GatherSeconds = in.DisplaySeconds = 0.0;
      in.Image.assign(4 * static_cast<std::size_t>(width) * height, 0);
    }
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (!everywhere(error.empty()))
  {
    vtkErrorMacro("Cannot render: " << (error.empty() ? "another rank could not" : error));
    in.Key.clear();
    in.Caster.reset();
    return;
  }

  // One pass: this rank's rays in the next slots, found in time proportional to their number.
  const std::int64_t wanted = SlotsWanted(this->RaysLimit, *in.Distribution);
  std::int64_t slots = 0;
  if (!in.Interrupted && in.SlotsDone < wanted)
  {
    slots = this->RaysPerPass > 0 ? std::min<std::int64_t>(this->RaysPerPass, wanted - in.SlotsDone)
                                  : wanted - in.SlotsDone;
  }
  const std::vector<std::int64_t> rays = in.Distribution->PixelsOf(rank, in.SlotsDone, in.SlotsDone + slots);
  const std::int64_t count = static_cast<std::int64_t>(rays.size());
  std::vector<float> rgba(4 * static_cast<std::size_t>(count));
  std::vector<float> depth(static_cast<std::size_t>(count));
  in.Caster->Render(in.Camera, rays.data(), count, rgba.data(), depth.data(), in.DepthLimit.data(),
    this->NumberOfThreads, in.Stats);
  in.SlotsDone += slots;
  ++in.Passes;

  // The seed's stream: every rank sends (index, RGBA8) of its new pixels to rank 0.
  std::vector<int> packet(2 * static_cast<std::size_t>(count));
  for (std::int64_t k = 0; k < count; ++k)
  {
    std::uint32_t color = 0;
    for (int c = 0; c < 4; ++c)
      color |= static_cast<std::uint32_t>(Quantize(rgba[4 * k + c])) << (8 * c);
    packet[2 * k] = static_cast<int>(rays[static_cast<std::size_t>(k)]);
    std::memcpy(&packet[2 * k + 1], &color, 4);
  }
  const auto gatherStart = std::chrono::steady_clock::now();
  std::vector<double> stats = { static_cast<double>(in.Stats.Rays),
    static_cast<double>(in.Stats.Samples), in.Stats.Seconds };
  in.RankStats.assign(3 * static_cast<std::size_t>(ranks), 0.0);
  if (ranks > 1)
    this->Controller->Gather(stats.data(), in.RankStats.data(), 3, 0);
  else
    in.RankStats = stats;

  if (local)
  {
    // Each rank keeps and draws its own pixels; a compositor (IceT) merges them by depth.
    in.GatherSeconds += SecondsSince(gatherStart);
    for (std::int64_t k = 0; k < count; ++k)
    {
      std::memcpy(&in.Image[4 * static_cast<std::size_t>(rays[k])], &packet[2 * k + 1], 4);
    }
  }
  else
  {
    std::vector<int> received;
    if (ranks > 1)
    {
      vtkIdType length = static_cast<vtkIdType>(packet.size());
      std::vector<vtkIdType> lengths(ranks, 0), offsets(ranks, 0);
      this->Controller->Gather(&length, lengths.data(), 1, 0);
      if (rank == 0)
      {
        for (int r = 1; r < ranks; ++r)
          offsets[r] = offsets[r - 1] + lengths[r - 1];
        received.resize(static_cast<std::size_t>(offsets[ranks - 1] + lengths[ranks - 1]));
      }
      this->Controller->GatherV(packet.data(), received.data(), length, lengths.data(), offsets.data(), 0);
    }
    else
    {
      received = std::move(packet);
    }
    in.GatherSeconds += SecondsSince(gatherStart);
    if (rank != 0)
      return;
    for (std::size_t k = 0; 2 * k < received.size(); ++k)
      std::memcpy(&in.Image[4 * static_cast<std::size_t>(received[2 * k])], &received[2 * k + 1], 4);
  }
  const auto displayStart = std::chrono::steady_clock::now();

  // Draw: rendered pixels, the rest from their preview source, blended over the geometry. In
  // local mode only the pixels whose source is one of this rank's rays, with their depth.
  const std::int64_t pixels = in.Order->GetNumberOfPixels();
  const std::int64_t rendered = std::min(pixels, in.SlotsDone * ranks);
  std::vector<std::int64_t> sources;
  if (this->ShowPreview || rendered == pixels)
  {
    // A ray stands in only for rays that end as it does (cross, stopped by geometry, miss).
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
  // The volume is composited over the frame here rather than by GL blending, so colour and alpha
  // both come out right for a later compositor.
  if (!local)
    frame = this->ReadFrame(window, x0, y0, width, height);
  in.Shown.assign(4 * static_cast<std::size_t>(pixels), 0);
  const std::vector<std::int64_t>* positions = (local || this->ColorByRank) ? &in.Order->GetPositions() : nullptr;
  // Local mode: this rank's own geometry and depth stay as drawn except at its volume pixels,
  // which already hold every rank's geometry and so must win the depth composite.
  std::vector<float> zbuffer = std::move(localDepth);
  float background[3];
  for (int k = 0; k < 3; ++k) // as a frame buffer holds it, the same on every rank
    background[k] = Quantize(static_cast<float>(this->CompositeBackground[k])) / 255.0f;
  for (std::int64_t p = 0; p < pixels; ++p)
  {
    const std::int64_t source = sources[static_cast<std::size_t>(p)];
    if (source < 0)
      continue;
    const int owner = positions
      ? in.Distribution->OwnerOf((*positions)[static_cast<std::size_t>(source)])
      : 0;
    if (local && owner != rank)
      continue;
    const unsigned char* c = &in.Image[4 * static_cast<std::size_t>(source)];
    float out[4] = { 0.0f, 0.0f, 0.0f, 0.0f };
    const float a = c[3] / 255.0f;
    if (this->ColorByRank)
    {
      const auto rc = RankColor(owner);
      const float shade = 0.35f + 0.65f * a;
      out[0] = static_cast<float>(rc[0]) * shade;
      out[1] = static_cast<float>(rc[1]) * shade;
      out[2] = static_cast<float>(rc[2]) * shade;
      out[3] = 1.0f;
    }
    else if (a > 0.0f)
    {
      for (int k = 0; k < 3; ++k)
        out[k] = std::min(1.0f, c[k] / 255.0f / a);
      out[3] = a;
    }
    for (int k = 0; k < 4; ++k)
      in.Shown[4 * static_cast<std::size_t>(p) + k] = Quantize(out[k]);
    float* f = &frame[4 * static_cast<std::size_t>(p)];
    if (local)
    {
      if (out[3] <= 0.0f)
        continue; // identical on every rank: left to the compositor
      // Over the nearest geometry of all ranks, or the compositor's background behind it.
      const unsigned long long merged = in.MergedFrame[static_cast<std::size_t>(p)];
      float under[3];
      for (int k = 0; k < 3; ++k)
        under[k] = in.DepthLimit[static_cast<std::size_t>(p)] < 1.0f
          ? static_cast<float>((merged >> (8 * k)) & 0xff) / 255.0f
          : background[k];
      for (int k = 0; k < 3; ++k)
        f[k] = out[3] * out[k] + (1.0f - out[3]) * under[k];
      f[3] = 1.0f;
      zbuffer[static_cast<std::size_t>(p)] = 0.0f;
      continue;
    }
    for (int k = 0; k < 3; ++k)
      f[k] = out[3] * out[k] + (1.0f - out[3]) * f[k];
    f[3] = out[3] + (1.0f - out[3]) * f[3];
  }
  window->SetRGBAPixelData(x0, y0, x0 + width - 1, y0 + height - 1, frame.data(), 0, 0);
  if (local) // after the colour: drawing pixels may touch the depth buffer
    window->SetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, zbuffer.data());
  in.DisplaySeconds += SecondsSince(displayStart);
}
