#include "pqSparseGridRefinement.h"

#include "pqApplicationCore.h"
#include "pqRepresentation.h"
#include "pqServer.h"
#include "pqServerManagerModel.h"
#include "pqSparseGridProgressBar.h"
#include "pqView.h"
#include "vtkClientServerStream.h"
#include "vtkCommand.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMRenderViewProxy.h"
#include "vtkSMSession.h"
#include "vtkSMSessionProxyManager.h"
#include "vtkSparseGridVolumeRepresentation.h"

#include <QPointer>
#include <QTimer>

#include <algorithm>

//------------------------------------------------------------------------------
pqSparseGridRefinement::pqSparseGridRefinement(QObject* parent)
  : QObject(parent)
{
}

//------------------------------------------------------------------------------
pqSparseGridRefinement::~pqSparseGridRefinement() = default;

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onStartup()
{
  this->Bar = new pqSparseGridProgressBar(this);
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(model, &pqServerManagerModel::viewAdded, this, &pqSparseGridRefinement::watch);
  QObject::connect(model, &pqServerManagerModel::representationAdded, this,
    &pqSparseGridRefinement::onRepresentationAdded);
  QObject::connect(model, &pqServerManagerModel::preViewRemoved, this,
    [this](pqView* view) { this->clearProgress(view); });
  for (pqView* view : model->findItems<pqView*>())
  {
    this->watch(view);
  }
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onShutdown()
{
  this->clearProgress(nullptr);
  this->InteractorConnections->Disconnect();
  this->disconnect();
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::watch(pqView* view)
{
  auto* proxy = vtkSMRenderViewProxy::SafeDownCast(view->getProxy());
  if (!proxy)
  {
    return;
  }
  // Checked from the event loop, after the render that emitted endRender has fully finished.
  QObject::connect(view, &pqView::endRender, this, [this, view]() { this->refineLater(view, 0); });
  if (vtkRenderWindowInteractor* interactor = proxy->GetInteractor())
  {
    this->InteractorConnections->Connect(
      interactor, vtkCommand::StartInteractionEvent, this, SLOT(onStartInteraction()));
    this->InteractorConnections->Connect(
      interactor, vtkCommand::EndInteractionEvent, this, SLOT(onEndInteraction()));
  }
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onStartInteraction()
{
  this->Interacting = true;
  this->clearProgress(nullptr); // the interaction restarts the images
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onEndInteraction()
{
  this->Interacting = false;
  this->SinceInteraction.start();
}

//------------------------------------------------------------------------------
int pqSparseGridRefinement::delayLeft(pqView* view) const
{
  vtkSMProxy* settings =
    view->getServer()->proxyManager()->GetProxy("settings", "SparseGridSettings");
  if (!settings || !this->SinceInteraction.isValid())
  {
    return 0;
  }
  const int delay = vtkSMPropertyHelper(settings, "RefinementDelay", /*quiet*/ true).GetAsInt();
  return static_cast<int>(std::max<qint64>(0, delay - this->SinceInteraction.elapsed()));
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::refineLater(pqView* view, int milliseconds, bool delay)
{
  // One wait for the delay a view: the renders after two drags' ends would each start one.
  if (delay && this->Delayed.contains(view))
  {
    return;
  }
  if (delay)
  {
    this->Delayed.insert(view);
  }
  QPointer<pqView> guarded(view);
  QTimer::singleShot(milliseconds, this,
    [this, guarded, view, delay]()
    {
      if (delay)
      {
        this->Delayed.remove(view);
      }
      if (guarded)
      {
        this->refine(guarded);
      }
    });
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::refine(pqView* view)
{
  // While the user drags, the interaction renders; its final still render brings us back here.
  if (this->Interacting)
  {
    return;
  }
  pqServer* server = view->getServer();
  if (!server || server->isProcessingPending() || server->session()->GetPendingProgress())
  {
    this->refineLater(view, 50); // busy (a filter is executing): try again once it is idle
    return;
  }
  const double fraction = pqSparseGridRefinement::RefiningFraction(view);
  if (fraction < 0.0)
  {
    this->clearProgress(view);
    return;
  }
  if (const int wait = this->delayLeft(view))
  {
    this->refineLater(view, wait, true); // an interaction within the delay cancels it (Interacting)
    return;
  }
  this->showProgress(view, fraction);
  view->render(); // deferred and collapsed by pqView; its endRender brings us back
}

//------------------------------------------------------------------------------
double pqSparseGridRefinement::RefiningFraction(pqView* view)
{
  double fraction = -1.0;
  for (pqRepresentation* representation : view->getRepresentations())
  {
    vtkSMProxy* proxy = representation->getProxy();
    if (representation->isVisible() && pqSparseGridRefinement::IsRefining(proxy))
    {
      double done = 0.0;
      AskRenderServer(proxy, "GetFractionDone")->GetArgument(0, 0, &done);
      fraction = fraction < 0.0 ? done : std::min(fraction, done);
    }
  }
  return fraction;
}

//------------------------------------------------------------------------------
bool pqSparseGridRefinement::IsRefining(vtkSMProxy* representation)
{
  const vtkClientServerStream* result = AskRenderServer(representation, "GetRefining");
  bool refining = false;
  return result && result->GetArgument(0, 0, &refining) && refining;
}

//------------------------------------------------------------------------------
vtkSMProxy* pqSparseGridRefinement::SparseGridVolume(vtkSMProxy* representation)
{
  // The Sparse Grid Volume subproxy is the parent of the properties the representation exposes.
  vtkSMProperty* exposed =
    representation ? representation->GetProperty("SparseGridRaysPerPass") : nullptr;
  return exposed ? exposed->GetParent() : nullptr;
}

//------------------------------------------------------------------------------
const vtkClientServerStream* pqSparseGridRefinement::AskRenderServer(
  vtkSMProxy* representation, const char* method)
{
  vtkSMProxy* volume = pqSparseGridRefinement::SparseGridVolume(representation);
  if (!volume)
  {
    return nullptr;
  }
  vtkClientServerStream stream;
  stream << vtkClientServerStream::Invoke << VTKOBJECT(volume) << method
         << vtkClientServerStream::End;
  vtkSMSession* session = representation->GetSession();
  session->ExecuteStream(vtkPVSession::RENDER_SERVER_ROOT, stream);
  return &session->GetLastResult(vtkPVSession::RENDER_SERVER_ROOT);
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onRepresentationAdded(pqRepresentation* representation)
{
  // Built in, the one process renders and reports the rays' progress during a long render.
  vtkSMProxy* volume = pqSparseGridRefinement::SparseGridVolume(representation->getProxy());
  if (volume && representation->getServer()->isRemote())
  {
    vtkClientServerStream stream;
    stream << vtkClientServerStream::Invoke << VTKOBJECT(volume) << "SetRefinedByClient" << 1
           << vtkClientServerStream::End;
    volume->GetSession()->ExecuteStream(vtkPVSession::RENDER_SERVER, stream);
  }
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::showProgress(pqView* view, double fraction)
{
  this->Progress[view] = fraction;
  view->getProxy()->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
  this->updateProgressBar();
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::clearProgress(pqView* view)
{
  const QList<pqView*> views = view ? QList<pqView*>{ view } : this->Progress.keys();
  for (pqView* shown : views)
  {
    if (this->Progress.remove(shown))
    {
      double released = -1.0;
      shown->getProxy()->InvokeEvent(vtkCommand::ProgressEvent, &released);
    }
  }
  this->updateProgressBar();
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::updateProgressBar()
{
  if (!this->Bar)
  {
    return;
  }
  if (this->Progress.isEmpty())
  {
    this->Bar->release();
    return;
  }
  this->Bar->show(*std::min_element(this->Progress.begin(), this->Progress.end()));
}
