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
  QPointer<pqView> guarded(view);
  QObject::connect(view, &pqView::endRender, this, [this, guarded]() {
    QTimer::singleShot(0, this, [this, guarded]() {
      if (guarded)
      {
        this->refine(guarded);
      }
    });
  });
  if (vtkRenderWindowInteractor* interactor = proxy->GetInteractor())
  {
    interactor->AddObserver(
      vtkCommand::StartInteractionEvent, this, &pqSparseGridRefinement::onStartInteraction);
    interactor->AddObserver(
      vtkCommand::EndInteractionEvent, this, &pqSparseGridRefinement::onEndInteraction);
  }
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onStartInteraction()
{
  ++this->Interactions;
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::onEndInteraction()
{
  this->Interactions = std::max(0, this->Interactions - 1);
}

//------------------------------------------------------------------------------
void pqSparseGridRefinement::refine(pqView* view)
{
  // While the user drags, the interaction renders; its final still render brings us back here.
  if (this->Interactions > 0)
  {
    return;
  }
  pqServer* server = view->getServer();
  if (!server || server->isProcessingPending() || server->session()->GetPendingProgress())
  {
    // Busy (a filter is executing): try again once it is idle.
    QPointer<pqView> guarded(view);
    QTimer::singleShot(50, this, [this, guarded]() {
      if (guarded)
      {
        this->refine(guarded);
      }
    });
    return;
  }
  for (pqRepresentation* representation : view->getRepresentations())
  {
    if (representation->isVisible() && pqSparseGridRefinement::IsRefining(representation->getProxy()))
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
  vtkSMProperty* exposed = representation ? representation->GetProperty("SparseGridRaysPerPass") : nullptr;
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
