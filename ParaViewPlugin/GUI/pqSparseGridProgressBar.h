/**
 * @class   pqSparseGridProgressBar
 * @brief   the status bar's progress bar, held for the refinement of Sparse Grid Volumes, and
 *          render views kept from painting while a server request waits
 *
 * Between the refinement passes nothing reports progress, so pqProgressManager would hide the
 * bar; this holds it and shows the fraction of the rays done ("Refining Sparse Grid Volume (N%)").
 *
 * While held, the manager is locked to this object, so ParaView's own progress does not reach the
 * bar. That is what keeps the GUI alive: a progress message that changes the bar repaints it at
 * once, and the repaint composes the whole window, so a render view waiting to be painted renders
 * right there. When the message arrives while the client waits for a server's reply (the end of a
 * server request collects the server's pending progress), that render sends its own request
 * inside the first one and the client aborts on the reply it did not expect
 * (vtkSMSessionClient::OnWrongTagEvent). The one message let through is the built-in server's ray
 * progress of a long pass, which comes from the GUI's own render, with no server to wait for.
 *
 * ParaView's own progress repaints the bar that way too, whenever its percentage changes (a
 * filter that took longer than the progress handler's interval sends 100 %). So, in client-server
 * mode, the paint events of OpenGL widgets (the render views) are held back while ParaView's
 * progress runs (a server request is under way), and those widgets are painted when it ends.
 *
 * The manager counts its users; ParaView's own start and end of progress are tracked here so that
 * the count is right again when the bar is released, whichever of them happened while it was held.
 */
#ifndef pqSparseGridProgressBar_h
#define pqSparseGridProgressBar_h

#include <QList>
#include <QObject>
#include <QPointer>
#include <QString>
#include <QWidget>

class pqServer;
class vtkObject;

class pqSparseGridProgressBar : public QObject
{
  Q_OBJECT

public:
  pqSparseGridProgressBar(QObject* parent = nullptr);
  ~pqSparseGridProgressBar() override;

  /// Shows `fraction` (0..1, rounded down to a percent); holds the bar first if needed.
  void show(double fraction);
  /// Gives the bar back to ParaView; nothing when it is not held.
  void release();

Q_SIGNALS:
  // Connected to pqProgressManager's slots: a locked manager takes calls from its lock only.
  void progress(const QString& message, int percent);
  void enableProgress(bool enable);

protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

private Q_SLOTS:
  void onServerAdded(pqServer* server);
  void onServerProgress(vtkObject* handler);

private:
  void onParaViewProgressEnd();

  QList<QPointer<QWidget>> Postponed; ///< widgets whose paint waits for the request's end
  bool Held = false;
  bool InputWasUnblocked = false; ///< pqProgressManager's unblockEvents before the hold
  int ParaViewProgress = 0;       ///< ParaView's own progress now running (its starts less ends)
  int CountedProgress = 0;        ///< how many of those the manager's count holds
  Q_DISABLE_COPY(pqSparseGridProgressBar)
};

#endif
