#include "pqSparseGridProgressBar.h"

#include "pqApplicationCore.h"
#include "pqCoreUtilities.h"
#include "pqProgressManager.h"
#include "pqServer.h"
#include "pqServerManagerModel.h"
#include "vtkCommand.h"
#include "vtkPVProgressHandler.h"
#include "vtkSMSession.h"
#include "vtkSparseGridVolumeRepresentation.h"

#include <QApplication>
#include <QEvent>
#include <QOpenGLWidget>

namespace
{
pqProgressManager* Manager()
{
  pqApplicationCore* core = pqApplicationCore::instance();
  return core ? core->getProgressManager() : nullptr; // null once the application is going away
}

/// Built in, a render inside a request has no server reply to confuse.
bool ServesRemotely()
{
  pqApplicationCore* core = pqApplicationCore::instance();
  for (pqServer* server :
    core ? core->getServerManagerModel()->findItems<pqServer*>() : QList<pqServer*>())
  {
    if (server->isRemote())
    {
      return true;
    }
  }
  return false;
}
} // namespace

//------------------------------------------------------------------------------
pqSparseGridProgressBar::pqSparseGridProgressBar(QObject* parent)
  : QObject(parent)
{
  pqProgressManager* manager = Manager();
  QObject::connect(
    this, &pqSparseGridProgressBar::progress, manager, &pqProgressManager::setProgress);
  QObject::connect(
    this, &pqSparseGridProgressBar::enableProgress, manager, &pqProgressManager::setEnableProgress);
  QObject::connect(
    manager, &pqProgressManager::progressStartEvent, this, [this]() { ++this->ParaViewProgress; });
  QObject::connect(manager, &pqProgressManager::progressEndEvent, this,
    &pqSparseGridProgressBar::onParaViewProgressEnd);
  QApplication::instance()->installEventFilter(this); // the views' widgets come and go
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(
    model, &pqServerManagerModel::serverAdded, this, &pqSparseGridProgressBar::onServerAdded);
  for (pqServer* server : model->findItems<pqServer*>())
  {
    this->onServerAdded(server);
  }
}

//------------------------------------------------------------------------------
pqSparseGridProgressBar::~pqSparseGridProgressBar()
{
  this->release();
}

//------------------------------------------------------------------------------
bool pqSparseGridProgressBar::eventFilter(QObject* watched, QEvent* event)
{
  auto* widget = qobject_cast<QOpenGLWidget*>(watched);
  if (event->type() == QEvent::Paint && this->ParaViewProgress > 0 && widget && ServesRemotely())
  {
    if (!this->Postponed.contains(widget))
    {
      this->Postponed.append(widget);
    }
    return true;
  }
  return this->QObject::eventFilter(watched, event);
}

//------------------------------------------------------------------------------
void pqSparseGridProgressBar::onParaViewProgressEnd()
{
  if (--this->ParaViewProgress > 0)
  {
    return;
  }
  for (const QPointer<QWidget>& widget : this->Postponed)
  {
    if (widget)
    {
      widget->update(); // a paint event from the event loop
    }
  }
  this->Postponed.clear();
}

//------------------------------------------------------------------------------
void pqSparseGridProgressBar::onServerAdded(pqServer* server)
{
  pqCoreUtilities::connect(server->session()->GetProgressHandler(), vtkCommand::ProgressEvent, this,
    SLOT(onServerProgress(vtkObject*)));
}

//------------------------------------------------------------------------------
void pqSparseGridProgressBar::onServerProgress(vtkObject* caller)
{
  // The locked manager ignores the handler; the rays' progress of a long pass is shown instead.
  auto* handler = vtkPVProgressHandler::SafeDownCast(caller);
  const char* refining = vtkSparseGridVolumeRepresentation::GetRefiningProgressText();
  if (this->Held && handler && QString(handler->GetLastProgressText()) == refining)
  {
    Q_EMIT this->progress(refining, handler->GetLastProgress());
  }
}

//------------------------------------------------------------------------------
void pqSparseGridProgressBar::show(double fraction)
{
  pqProgressManager* manager = Manager();
  if (!manager)
  {
    return;
  }
  if (!this->Held)
  {
    if (manager->isLocked())
    {
      return; // another owner (a save-animation dialog) shows its own progress
    }
    manager->lockProgress(this);
    this->Held = true;
    this->CountedProgress = this->ParaViewProgress;
    Q_EMIT this->enableProgress(true);
    // A held bar blocks mouse and key presses, which must reach the views (an interaction stops
    // the passes).
    this->InputWasUnblocked = manager->unblockEvents(true);
  }
  // As ParaView's progress handler rounds: down to a whole percent.
  Q_EMIT this->progress(vtkSparseGridVolumeRepresentation::GetRefiningProgressText(),
    static_cast<int>(fraction * 100.0));
}

//------------------------------------------------------------------------------
void pqSparseGridProgressBar::release()
{
  pqProgressManager* manager = Manager();
  if (!this->Held || !manager)
  {
    return;
  }
  this->Held = false;
  manager->unblockEvents(this->InputWasUnblocked);
  manager->unlockProgress(this);
  // The manager missed ParaView's starts and ends while locked: count what is running now.
  for (; this->CountedProgress < this->ParaViewProgress; ++this->CountedProgress)
  {
    manager->setEnableProgress(true);
  }
  for (; this->CountedProgress > this->ParaViewProgress; --this->CountedProgress)
  {
    manager->setEnableProgress(false);
  }
  manager->setEnableProgress(false); // the hold's own
}
