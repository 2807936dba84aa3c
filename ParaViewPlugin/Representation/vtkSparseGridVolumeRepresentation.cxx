#include "vtkSparseGridVolumeRepresentation.h"

#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkImageData.h"
#include "vtkImplicitFunction.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVRenderView.h"
#include "vtkPiecewiseFunction.h"
#include "vtkProcessModule.h"
#include "vtkRenderer.h"
#include "vtkSparseGridImage.h"
#include "vtkSparseGridRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include "sgLook.h"

#include <algorithm>
#include <optional>
#include <vector>

vtkStandardNewMacro(vtkSparseGridVolumeRepresentation);

namespace
{
/// vtkPVView's flag between PrepareForScreenshot and CleanupAfterScreenshot, whose getter it
/// keeps protected: a member pointer taken in a subclass's scope calls it.
struct ScreenshotFlag : vtkPVView
{
  static bool Of(vtkPVView* view) { return (view->*(&ScreenshotFlag::GetInCaptureScreenshot))(); }
};

/// The settings of a view held by the Sparse Grid Volumes shown in it, and what they were.
struct ViewHold
{
  vtkWeakPointer<vtkPVRenderView> View;
  int Holders = 0;
  bool FXAAWasOn = false;
  int ReductionFactor = 1; ///< the interactive image reduction factor before the hold
};

/// The hold of `view`, made when there is none (holds of deleted views are dropped first).
ViewHold& HoldOf(vtkPVRenderView* view)
{
  static std::vector<ViewHold> holds;
  holds.erase(std::remove_if(holds.begin(), holds.end(), [](const ViewHold& h) { return !h.View; }),
    holds.end());
  for (ViewHold& hold : holds)
    if (hold.View == view)
      return hold;
  holds.push_back({ view, 0, false, 1 });
  return holds.back();
}
} // namespace

//------------------------------------------------------------------------------
vtkSparseGridVolumeRepresentation::vtkSparseGridVolumeRepresentation()
  : Mapper(vtkSmartPointer<vtkSparseGridRayCastMapper>::New())
{
  // Every rank draws its own pixels with their depth; IceT composites them.
  this->Mapper->SetCompositeMode(vtkSparseGridRayCastMapper::LOCAL_PIXELS);
  this->Volume->SetMapper(this->Mapper);
  this->Volume->SetProperty(this->Property);
  this->Property->SetInterpolationTypeToLinear();
  this->Property->SetColor(this->DefaultColors);
  this->Property->SetScalarOpacity(this->DefaultOpacity);
  vtkMath::UninitializeBounds(this->DataBounds);
  this->Mapper->AddObserver(
    vtkCommand::ProgressEvent, this, &vtkSparseGridVolumeRepresentation::ForwardProgress);
}

//------------------------------------------------------------------------------
vtkSparseGridVolumeRepresentation::~vtkSparseGridVolumeRepresentation() = default;

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RefinedByClient: " << this->RefinedByClient << "\n";
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}

//------------------------------------------------------------------------------
bool vtkSparseGridVolumeRepresentation::ReportsRayProgress()
{
  // A server's progress reaches its client while the client's render waits for the server's
  // image; ParaView 5.11's GUI then repaints its status bar, which composes the window with OpenGL
  // and leaves the view's OpenGL state broken ("Error in cache state" warnings as the image is
  // pushed). Built in, the render runs in the GUI's own process and the bar repaints safely.
  const int process = vtkProcessModule::GetProcessType();
  return process == vtkProcessModule::PROCESS_CLIENT || process == vtkProcessModule::PROCESS_BATCH;
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::ForwardProgress(vtkObject*, unsigned long, void* fraction)
{
  // The rays' progress lies strictly between 0 and 1; the mapper's pipeline update reports 0 and 1
  // around its (empty) execution, which is no refinement.
  const double done = *static_cast<double*>(fraction);
  if (!(done > 0.0 && done < 1.0) || !ReportsRayProgress())
    return;
  // Named only while the rays progress: the representation's own updates keep the class name.
  this->SetProgressText(vtkSparseGridVolumeRepresentation::GetRefiningProgressText());
  this->UpdateProgress(done);
  this->SetProgressText(nullptr);
}

//------------------------------------------------------------------------------
int vtkSparseGridVolumeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkSparseGridVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  this->Cache = nullptr;
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
    if (input && vtkSparseGridImage::IsSparseGridImage(input))
    {
      this->Cache = vtkSmartPointer<vtkImageData>::New();
      this->Cache->ShallowCopy(input);
      this->Cache->GetBounds(this->DataBounds);
      this->UpdateDefaultTransferFunction();
    }
    else if (input && input->GetNumberOfPoints() > 0)
    {
      vtkErrorMacro("Sparse Grid Volume needs a sparse grid image (a Sparse Grid Source, reader or "
                    "Volume To Sparse Grid output).");
    }
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------
int vtkSparseGridVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request, inInfo, outInfo))
  {
    return 0;
  }
  if (request == vtkPVView::REQUEST_UPDATE())
  {
    // Replicated data stays where it is; the rays must be cast on the server ranks.
    vtkPVRenderView::SetPiece(inInfo, this, this->Cache);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
    // The mapper's collectives need every rank in every frame, even one IceT finds empty.
    outInfo->Set(vtkPVRenderView::RENDER_EMPTY_IMAGES(), 1);
  }
  else if (request == vtkPVView::REQUEST_UPDATE_LOD())
  {
    vtkPVRenderView::SetRequiresDistributedRenderingLOD(inInfo, this, true);
  }
  else if (request == vtkPVView::REQUEST_RENDER())
  {
    vtkDataObject* piece = vtkPVView::GetDeliveredPiece(inInfo, this);
    this->Mapper->SetInputDataObject(piece);
    bool show = this->GetVisibility() && vtkSparseGridImage::IsSparseGridImage(piece);
    auto* view = vtkPVRenderView::SafeDownCast(inInfo->Get(vtkPVView::VIEW()));
    vtkMultiProcessController* controller = this->Mapper->GetController();
    if (show && view && !view->GetRemoteRenderingAvailable() && controller &&
      controller->GetNumberOfProcesses() > 1)
    {
      // A rank without a display renders nothing, and the others would wait for it forever in
      // the mapper's collectives.
      vtkErrorMacro(
        "Sparse Grid Volume: a render-server rank cannot render (no display); not drawn.");
      show = false;
    }
    if (view)
    {
      // The view's background now; while rendering, the compositor replaces it by transparent
      // black (FixBackground) and blends the composite over it.
      this->Mapper->SetCompositeBackground(view->GetBackground());
      if (this->GetVisibility())
        this->HoldViewSettings(view);
      // A screenshot takes the whole image in its one render.
      this->Mapper->SetMaximumPassTime(
        this->RefinedByClient && !ScreenshotFlag::Of(view) ? ClientPassSeconds : 0.0);
    }
    this->Volume->SetVisibility(show);
  }
  return 1;
}

//------------------------------------------------------------------------------
bool vtkSparseGridVolumeRepresentation::AddToView(vtkView* view)
{
  if (vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view))
  {
    renderView->GetRenderer()->AddVolume(this->Volume);
    return this->Superclass::AddToView(view);
  }
  return false;
}

//------------------------------------------------------------------------------
bool vtkSparseGridVolumeRepresentation::RemoveFromView(vtkView* view)
{
  if (vtkPVRenderView* renderView = vtkPVRenderView::SafeDownCast(view))
  {
    this->RestoreViewSettings();
    renderView->GetRenderer()->RemoveVolume(this->Volume);
    return this->Superclass::RemoveFromView(view);
  }
  return false;
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::SetVisibility(bool visible)
{
  this->Superclass::SetVisibility(visible);
  this->Volume->SetVisibility(visible);
  if (!visible)
    this->RestoreViewSettings();
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::HoldViewSettings(vtkPVRenderView* view)
{
  if (this->HeldView != view)
  {
    this->RestoreViewSettings();
    ++HoldOf(view).Holders;
    this->HeldView = view;
  }
  ViewHold& hold = HoldOf(view);
  // FXAA runs before volumes on one rank but over the composite, volume included, on several
  // (and on the client, which has no data but smooths the image it receives): the image would
  // depend on the rank count. Checked on every update: a user may turn it on while held.
  if (view->GetUseFXAA())
  {
    hold.FXAAWasOn = true;
    view->SetUseFXAA(false);
  }
  // Interactive renders on several ranks draw a reduced image through a changed projection: the
  // volume would cast rays for the whole window, of which the compositor keeps a corner, and
  // restart at every switch between interactive and still renders. Its own passes, sized by the
  // interactive time, are the reduction instead.
  if (view->GetInteractiveRenderImageReductionFactor() > 1)
  {
    hold.ReductionFactor = view->GetInteractiveRenderImageReductionFactor();
    view->SetInteractiveRenderImageReductionFactor(1);
  }
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::RestoreViewSettings()
{
  if (!this->HeldView)
    return;
  ViewHold& hold = HoldOf(this->HeldView);
  if (--hold.Holders == 0)
  {
    if (hold.FXAAWasOn)
      this->HeldView->SetUseFXAA(true);
    if (hold.ReductionFactor > 1)
      this->HeldView->SetInteractiveRenderImageReductionFactor(hold.ReductionFactor);
    hold.View = nullptr; // dropped with the next lookup
  }
  this->HeldView = nullptr;
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::UpdateDefaultTransferFunction()
{
  std::string error;
  const std::optional<sparsegrid::SparseGrid> grid =
    vtkSparseGridImage::Extract(this->Cache, error);
  if (!grid)
    return;
  // The look the VTK scripts give the grid (sgLook.h), from its nodal values.
  const sparsegrid::ValueLevels levels = sparsegrid::LevelsOfGrid(*grid);
  this->DefaultColors->RemoveAllPoints();
  for (const auto& point :
    sparsegrid::ColorPoints(levels.Start, levels.Hi, sparsegrid::ColorMaps().front().first))
    this->DefaultColors->AddRGBPoint(point[0], point[1], point[2], point[3]);
  this->DefaultOpacity->RemoveAllPoints();
  for (const auto& point : sparsegrid::OpacityPoints(levels))
    this->DefaultOpacity->AddPoint(point[0], point[1]);
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::SetLookupTable(vtkScalarsToColors* lookupTable)
{
  auto* colors = vtkColorTransferFunction::SafeDownCast(lookupTable);
  this->Property->SetColor(colors ? colors : this->DefaultColors.GetPointer());
}

void vtkSparseGridVolumeRepresentation::SetScalarOpacityFunction(vtkPiecewiseFunction* opacity)
{
  this->Property->SetScalarOpacity(opacity ? opacity : this->DefaultOpacity.GetPointer());
}

void vtkSparseGridVolumeRepresentation::SetScalarOpacityUnitDistance(double distance)
{
  this->Property->SetScalarOpacityUnitDistance(distance);
}

void vtkSparseGridVolumeRepresentation::SetShade(bool shade)
{
  this->Property->SetShade(shade);
}

void vtkSparseGridVolumeRepresentation::SetSliceFunction(vtkImplicitFunction* plane)
{
  this->Property->SetSliceFunction(plane);
}

void vtkSparseGridVolumeRepresentation::SetAmbient(double value)
{
  this->Property->SetAmbient(value);
}

void vtkSparseGridVolumeRepresentation::SetDiffuse(double value)
{
  this->Property->SetDiffuse(value);
}

void vtkSparseGridVolumeRepresentation::SetSpecular(double value)
{
  this->Property->SetSpecular(value);
}

void vtkSparseGridVolumeRepresentation::SetSpecularPower(double value)
{
  this->Property->SetSpecularPower(value);
}

//------------------------------------------------------------------------------
void vtkSparseGridVolumeRepresentation::SetRefinedByClient(bool refined)
{
  this->RefinedByClient = refined;
}

void vtkSparseGridVolumeRepresentation::SetRenderMode(int mode)
{
  this->Mapper->SetRenderMode(mode);
}

void vtkSparseGridVolumeRepresentation::SetSampleDistance(double distance)
{
  this->Mapper->SetSampleDistance(distance);
}

void vtkSparseGridVolumeRepresentation::SetEpsilon(double epsilon)
{
  this->Mapper->SetEpsilon(epsilon);
}

void vtkSparseGridVolumeRepresentation::SetEvaluation(int method)
{
  this->Mapper->SetEvaluation(method);
}

void vtkSparseGridVolumeRepresentation::SetLevelOfDetail(int mode)
{
  this->Mapper->SetLevelOfDetail(mode);
}

void vtkSparseGridVolumeRepresentation::SetSkipEmptySpace(bool skip)
{
  this->Mapper->SetSkipEmptySpace(skip);
}

void vtkSparseGridVolumeRepresentation::SetNumberOfThreads(int threads)
{
  this->Mapper->SetNumberOfThreads(threads);
}

void vtkSparseGridVolumeRepresentation::SetXRayScale(double scale)
{
  this->Mapper->SetXRayScale(scale);
}

void vtkSparseGridVolumeRepresentation::SetRaysPerPass(vtkIdType rays)
{
  this->Mapper->SetRaysPerPass(rays);
}

void vtkSparseGridVolumeRepresentation::SetPassTime(double seconds)
{
  this->Mapper->SetPassTime(seconds);
}

void vtkSparseGridVolumeRepresentation::SetRaysLimit(vtkIdType rays)
{
  this->Mapper->SetRaysLimit(rays);
}

void vtkSparseGridVolumeRepresentation::SetShowPreview(bool show)
{
  this->Mapper->SetShowPreview(show);
}

void vtkSparseGridVolumeRepresentation::SetInteractiveProxy(bool proxy)
{
  this->Mapper->SetInteractiveProxy(proxy);
}

void vtkSparseGridVolumeRepresentation::SetColorByRank(bool color)
{
  this->Mapper->SetColorByRank(color);
}

void vtkSparseGridVolumeRepresentation::AddIsoSurface(
  double value, double r, double g, double b, double opacity)
{
  this->Mapper->AddIsoSurface(value, r, g, b, opacity);
}

void vtkSparseGridVolumeRepresentation::RemoveAllIsoSurfaces()
{
  this->Mapper->RemoveAllIsoSurfaces();
}

bool vtkSparseGridVolumeRepresentation::GetRefining()
{
  return this->GetVisibility() && this->Volume->GetVisibility() && this->Mapper->IsRefining();
}

const char* vtkSparseGridVolumeRepresentation::GetRefiningProgressText()
{
  return "Refining Sparse Grid Volume";
}

double vtkSparseGridVolumeRepresentation::GetFractionDone()
{
  return this->Mapper->GetFractionDone();
}

vtkSparseGridRayCastMapper* vtkSparseGridVolumeRepresentation::GetMapper()
{
  return this->Mapper;
}
