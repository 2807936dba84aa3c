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
 * Refinement delay: after an interaction ends, refinement renders wait until the Sparse Grid
 * settings' RefinementDelay (milliseconds, Edit > Settings > Sparse Grid) has passed since its
 * end; an interaction that starts meanwhile cancels them. ParaView's Non-Interactive Render Delay
 * still decides when the view's own still render comes; this delay is for the passes after it.
 *
 * In client-server mode it tells every Sparse Grid Volume's server ranks so
 * (vtkSparseGridVolumeRepresentation::SetRefinedByClient): a still render then lasts at most
 * about a second and the rest of the image comes in passes, with the progress shown between them,
 * where one long render would keep the GUI waiting without it.
 *
 * Progress: while it renders refinement passes, the status bar's progress bar shows the fraction
 * of the image's rays done ("Refining Sparse Grid Volume", the smallest fraction of the refining
 * views), held between the passes (pqSparseGridProgressBar, which says why ParaView's own progress
 * is kept off it meanwhile) and released when the images are complete or an interaction starts.
 * Built in, the representation's progress events update it during a long pass. Every change is also
 * reported as vtkCommand::ProgressEvent of the view's proxy with a double: the fraction shown, or
 * -1 once the bar is released (for scripts and tests, which cannot see the Qt widgets).
 *
 * Loaded by the plugin's auto-start interface in the GUI only; pvpython and pvbatch scripts
 * step the passes themselves with Render().
 */
#ifndef pqSparseGridRefinement_h
#define pqSparseGridRefinement_h

#include "vtkEventQtSlotConnect.h" // For the member
#include "vtkNew.h"                // For the member

#include <QElapsedTimer>
#include <QMap>
#include <QObject>
#include <QSet>

class pqRepresentation;
class pqSparseGridProgressBar;
class pqView;
class vtkClientServerStream;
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
  /// refine(view) from the event loop after `milliseconds`, unless the view is gone by then;
  /// `delay`: the wait for the refinement delay's end, of which a view has one at a time.
  void refineLater(pqView* view, int milliseconds, bool delay = false);
  /// Milliseconds of the refinement delay still to wait since the last interaction ended.
  int delayLeft(pqView* view) const;
  /// The smallest fraction done of the visible Sparse Grid Volumes of `view` whose next render
  /// would add rays, asked of the first render-server rank; -1 when none would.
  static double RefiningFraction(pqView* view);
  /// Whether a representation proxy is a Sparse Grid Volume whose next render would add rays.
  static bool IsRefining(vtkSMProxy* representation);
  /// Client-server: tells a new Sparse Grid Volume on every server rank that this GUI refines it,
  /// so its still renders are passes too, with the progress shown between them.
  void onRepresentationAdded(pqRepresentation* representation);
  /// The Sparse Grid Volume subproxy of a representation proxy; null for other representations.
  static vtkSMProxy* SparseGridVolume(vtkSMProxy* representation);
  /// The result of a method of the Sparse Grid Volume subproxy, run on the first render-server
  /// rank (an information property would be read from the client's copy, which renders nothing
  /// in client-server mode); null when the proxy is no Sparse Grid Volume.
  static const vtkClientServerStream* AskRenderServer(
    vtkSMProxy* representation, const char* method);

  /// Shows `fraction` as the refinement progress of `view`.
  void showProgress(pqView* view, double fraction);
  /// Takes `view`'s progress away (all views' when null); releases the bar when none is left.
  void clearProgress(pqView* view);
  /// The progress bar shows the smallest fraction of the views refining.
  void updateProgressBar();

  vtkNew<vtkEventQtSlotConnect> InteractorConnections; ///< its observers go with this object
  bool Interacting = false;                            ///< a view is being dragged now
  QElapsedTimer SinceInteraction;                      ///< since the last interaction ended
  QMap<pqView*, double> Progress;                      ///< fraction done of each refining view
  QSet<pqView*> Delayed;                               ///< views waiting for the delay's end
  pqSparseGridProgressBar* Bar = nullptr;              ///< a child of this, from onStartup
  Q_DISABLE_COPY(pqSparseGridRefinement)
};

#endif
