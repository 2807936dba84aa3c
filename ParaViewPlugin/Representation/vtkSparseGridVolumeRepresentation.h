/**
 * @class   vtkSparseGridVolumeRepresentation
 * @brief   ParaView representation "Sparse Grid Volume": ray casts sparse grid images on the server
 *
 * Renders a sparse grid image with vtkSparseGridRayCastMapper on every render-server rank; each
 * rank renders only its own rays (the implicit slot scheme) and draws them with their depth, and
 * IceT composites the ranks by depth. The data is replicated (every rank holds the whole grid), so
 * nothing is redistributed, and distributed rendering is required: the client never evaluates the
 * grid. Colours and opacities come from ParaView's colour map (LookupTable) and opacity editor
 * (ScalarOpacityFunction). Each render adds one progressive pass per rank: RaysPerPass rays, or as
 * many as PassTime (or the time ParaView allots the render: a preview while interacting) allows;
 * the GUI renders again while GetRefining() holds (pqSparseGridRefinement).
 *
 * Progress: built in (and in pvbatch), the mapper's progress events during a long pass (a still
 * render) are this algorithm's, with the progress text "Refining Sparse Grid Volume", which
 * ParaView's progress handler, observing every representation, shows in the status bar. Server
 * processes report none: their progress would reach the GUI while its render waits for their
 * image, and the status bar's repaint then breaks the view's OpenGL state. Between passes the GUI
 * shows GetFractionDone() itself, in both modes.
 *
 * @sa vtkSparseGridRayCastMapper vtkPVDataRepresentation
 */
#ifndef vtkSparseGridVolumeRepresentation_h
#define vtkSparseGridVolumeRepresentation_h

#include "SparseGridRepresentationModule.h" // For export macro
#include "vtkNew.h"                         // For members
#include "vtkPVDataRepresentation.h"
#include "vtkSmartPointer.h" // For members
#include "vtkWeakPointer.h"  // For members

class vtkImageData;
class vtkPiecewiseFunction;
class vtkImplicitFunction;
class vtkPVRenderView;
class vtkScalarsToColors;
class vtkSparseGridRayCastMapper;
class vtkVolume;
class vtkVolumeProperty;
class vtkColorTransferFunction;
class vtkPiecewiseFunction;

class SPARSEGRIDREPRESENTATION_EXPORT vtkSparseGridVolumeRepresentation
  : public vtkPVDataRepresentation
{
public:
  static vtkSparseGridVolumeRepresentation* New();
  vtkTypeMacro(vtkSparseGridVolumeRepresentation, vtkPVDataRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(
    vtkInformationRequestKey* request, vtkInformation* inInfo, vtkInformation* outInfo) override;
  void SetVisibility(bool visible) override;

  ///@{
  /// Forwarded to the vtkVolumeProperty.
  void SetLookupTable(vtkScalarsToColors* lookupTable);
  void SetScalarOpacityFunction(vtkPiecewiseFunction* opacity);
  void SetScalarOpacityUnitDistance(double distance);
  void SetShade(bool shade);
  void SetAmbient(double value);
  void SetDiffuse(double value);
  void SetSpecular(double value);
  void SetSpecularPower(double value);
  /// The plane of the Slice render mode (ParaView's plane widget edits it).
  void SetSliceFunction(vtkImplicitFunction* plane);
  ///@}

  ///@{
  /// Forwarded to the mapper (vtkSparseGridRayCastMapper documents them).
  void SetRenderMode(int mode);
  void SetSampleDistance(double distance);
  void SetEpsilon(double epsilon);
  void SetEvaluation(int method);
  void SetLevelOfDetail(int mode);
  void SetSkipEmptySpace(bool skip);
  void SetNumberOfThreads(int threads);
  void SetXRayScale(double scale);
  void SetRaysPerPass(vtkIdType rays);
  void SetPassTime(double seconds);
  void SetRaysLimit(vtkIdType rays);
  void SetShowPreview(bool show);
  void SetInteractiveProxy(bool proxy);
  void SetColorByRank(bool color);
  void AddIsoSurface(double value, double r, double g, double b, double opacity);
  void RemoveAllIsoSurfaces();
  ///@}

  /// Whether the next render would refine the image: shown, and the mapper's progressive
  /// sequence is neither complete nor interrupted (vtkSparseGridRayCastMapper::IsRefining). The
  /// GUI keeps rendering while this holds: continuous refinement.
  bool GetRefining();

  /// The fraction of the image's rays cast since the last restart (the mapper's).
  double GetFractionDone();

  /// Set on the server ranks by a client-server GUI, which renders again while GetRefining()
  /// holds: a still render then lasts at most ClientPassSeconds (with Pass Time 0; screenshots
  /// excepted), so the client shows the progress between passes. A client waiting for one long
  /// render could not: it may not repaint then (docs/ARCHITECTURE.md). Not a property, so not in
  /// states or traces.
  void SetRefinedByClient(bool refined);
  static constexpr double ClientPassSeconds = 1.0;

  /// The text of this representation's progress, which the GUI shows between passes too.
  static const char* GetRefiningProgressText();

  /// The mapper, for statistics (GetRankRays, GetLoadBalance, GetFractionDone ...).
  vtkSparseGridRayCastMapper* GetMapper();

protected:
  vtkSparseGridVolumeRepresentation();
  ~vtkSparseGridVolumeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;
  // Used while ParaView gives no colour map and opacity function (Show() colours by nothing, and
  // Solid Color removes them): the scripts' look (sgLook) from the grid's nodal values.
  void UpdateDefaultTransferFunction();
  vtkNew<vtkColorTransferFunction> DefaultColors;
  vtkNew<vtkPiecewiseFunction> DefaultOpacity;

  vtkSmartPointer<vtkSparseGridRayCastMapper> Mapper;
  /// The mapper's progress becomes this algorithm's, which ParaView's progress handler observes.
  void ForwardProgress(vtkObject* mapper, unsigned long event, void* fraction);
  /// Whether the rays' progress is reported from this process: built in and in batch, not on a
  /// server, whose progress would reach the GUI in the middle of its render.
  static bool ReportsRayProgress();
  vtkSmartPointer<vtkImageData> Cache;
  double DataBounds[6];
  /// The view whose settings (FXAA off, no interactive image reduction) this holds while shown.
  /// Every Sparse Grid Volume shown in a view holds them; the last one hidden or removed restores
  /// what the view had.
  vtkWeakPointer<vtkPVRenderView> HeldView;
  void HoldViewSettings(vtkPVRenderView* view);
  void RestoreViewSettings();
  bool RefinedByClient = false; ///< SetRefinedByClient

private:
  vtkSparseGridVolumeRepresentation(const vtkSparseGridVolumeRepresentation&) = delete;
  void operator=(const vtkSparseGridVolumeRepresentation&) = delete;
};

#endif
