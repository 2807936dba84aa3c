/**
 * @class   pqSparseGridRefinement
 * @brief   continuous refinement of Sparse Grid Volume representations in the ParaView GUI
 *
 * Each render of a Sparse Grid Volume adds one progressive pass (SparseGridRaysPerPass rays per
 * server rank). After every render of a view this asks each visible Sparse Grid Volume of that
 * view, on the first render-server rank, whether the next render would add rays
 * (vtkSparseGridVolumeRepresentation::GetRefining) and, while one would, renders the view again
 * from the event loop. The GUI stays responsive between passes; no render is requested while the
 * user interacts, and the interaction's own renders restart the sequence (a camera change
 * restarts the mapper).
 *
 * Loaded by the plugin's auto-start interface in the GUI only; pvpython and pvbatch scripts
 * step the passes themselves with Render().
 */
#ifndef pqSparseGridRefinement_h
#define pqSparseGridRefinement_h

#include "vtkEventQtSlotConnect.h" // For the member
#include "vtkNew.h"                // For the member

#include <QObject>

class pqView;
class vtkSMProxy;

class pqSparseGridRefinement : public QObject
{
  Q_OBJECT

public:
  pqSparseGridRefinement(QObject* parent = nullptr);
  ~pqSparseGridRefinement() override;

  /// Auto-start hooks: watch the views that exist and those still to come.
  void onStartup();
  void onShutdown();

private Q_SLOTS:
  void onStartInteraction();
  void onEndInteraction();

private:
  void watch(pqView* view);
  /// Renders `view` again when one of its Sparse Grid Volumes is still refining.
  void refine(pqView* view);
  /// refine(view) from the event loop after `milliseconds`, unless the view is gone by then.
  void refineLater(pqView* view, int milliseconds);
  /// Whether a (visible) representation proxy is a Sparse Grid Volume whose next render would
  /// add rays, asked of the first render-server rank.
  static bool IsRefining(vtkSMProxy* representation);

  vtkNew<vtkEventQtSlotConnect> InteractorConnections; ///< its observers go with this object
  bool Interacting = false;                            ///< a view is being dragged now
  Q_DISABLE_COPY(pqSparseGridRefinement)
};

#endif
