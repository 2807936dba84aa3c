#include "pqSparseGridRefinement.h"

#include "pqApplicationCore.h"
#include "pqRepresentation.h"
#include "pqServer.h"
#include "pqServerManagerModel.h"
#include "pqView.h"
#include "vtkClientServerStream.h"
#include "vtkCommand.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"
#include "vtkSMRenderViewProxy.h"
#include "vtkSMSession.h"

#include <QPointer>
#include <QTimer>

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
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(model, &pqServerManagerModel::viewAdded, this, &pqSparseGridRefinement::watch);
  for (pqView* view : model->findItems<pqView*>())
  {
    this->watch(view);
  }
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onShutdown()
{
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
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onEndInteraction()
{
  this->Interacting = false;
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::refineLater(pqView* view, int milliseconds)
{
  QPointer<pqView> guarded(view);
  QTimer::singleShot(milliseconds, this,
    [this, guarded]()
    {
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
  for (pqRepresentation* representation : view->getRepresentations())
  {
    if (representation->isVisible() &&
      pqSparseGridRefinement::IsRefining(representation->getProxy()))
    {
      view->render(); // deferred and collapsed by pqView; its endRender brings us back
      return;
    }
  }
}

//------------------------------------------------------------------------------
bool pqSparseGridRefinement::IsRefining(vtkSMProxy* representation)
{
  // The Sparse Grid Volume subproxy is the parent of the properties the representation exposes.
  vtkSMProperty* exposed =
    representation ? representation->GetProperty("SparseGridRaysPerPass") : nullptr;
  if (!exposed)
  {
    return false;
  }
  // Asked of the first render-server rank, where the rays are cast (an information property would
  // be read from the client's copy, which renders nothing in client-server mode).
  vtkClientServerStream stream;
  stream << vtkClientServerStream::Invoke << VTKOBJECT(exposed->GetParent()) << "GetRefining"
         << vtkClientServerStream::End;
  vtkSMSession* session = representation->GetSession();
  session->ExecuteStream(vtkPVSession::RENDER_SERVER_ROOT, stream);
  bool refining = false;
  return session->GetLastResult(vtkPVSession::RENDER_SERVER_ROOT).GetArgument(0, 0, &refining) &&
    refining;
}
