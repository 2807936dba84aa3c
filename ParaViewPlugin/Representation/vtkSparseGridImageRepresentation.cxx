#include "vtkSparseGridImageRepresentation.h"

#include "vtkImageData.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkSparseGridImage.h"

#include <cstring>
#include <sstream>

vtkStandardNewMacro(vtkSparseGridImageRepresentation);

namespace
{
constexpr const char* OutlineKey = "Outline";
constexpr const char* VolumeKey = "Sparse Grid Volume";
} // namespace

//------------------------------------------------------------------------------
void vtkSparseGridImageRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Allowed types: " << OutlineKey << ", " << VolumeKey << "\n";
}

//------------------------------------------------------------------------------
bool vtkSparseGridImageRepresentation::IsAllowed(const char* key)
{
  return key && (std::strcmp(key, OutlineKey) == 0 || std::strcmp(key, VolumeKey) == 0);
}

//------------------------------------------------------------------------------
void vtkSparseGridImageRepresentation::AddRepresentation(
  const char* key, vtkPVDataRepresentation* repr)
{
  if (vtkSparseGridImageRepresentation::IsAllowed(key))
  {
    this->Superclass::AddRepresentation(key, repr);
  }
}

//------------------------------------------------------------------------------
std::string vtkSparseGridImageRepresentation::RefusalMessage(const char* key)
{
  // The shown representation holds the input where the data lives (rank 0 keeps its extent).
  vtkPVDataRepresentation* shown = this->GetActiveRepresentation();
  vtkDataObject* data =
    shown && shown->GetNumberOfInputConnections(0) > 0 ? shown->GetInputDataObject(0, 0) : nullptr;
  const int level = vtkSparseGridImage::GetLevel(data);
  auto* image = vtkImageData::SafeDownCast(data);
  std::ostringstream message;
  message << "The '" << (key ? key : "(none)") << "' representation would expand the ";
  if (level > 0)
  {
    message << "level-" << level << " ";
  }
  message << "sparse grid image to its equivalent full grid";
  if (level > 0 && image)
  {
    int dimensions[3];
    image->GetDimensions(dimensions);
    message << " of " << double(dimensions[0]) * dimensions[1] * dimensions[2] << " points";
  }
  message << "; refused, the Outline is shown instead. Show sparse grids as 'Sparse Grid Volume' "
             "or 'Outline'. To slice one at the view's resolution, choose the Sparse Grid Volume's "
             "Slice mode; the Sparse Grid Slice filter makes a slice as data.";
  return message.str();
}

//------------------------------------------------------------------------------
void vtkSparseGridImageRepresentation::SetActiveRepresentation(const char* key)
{
  if (vtkSparseGridImageRepresentation::IsAllowed(key))
  {
    this->Superclass::SetActiveRepresentation(key);
    return;
  }
  // The server manager first pushes the XML default ("Surface") before the domain's choice;
  // refuse that one silently. Report the others once per process group: the client in
  // client-server mode, rank 0 of the servers.
  const bool initial = !this->GetActiveRepresentation() && key && std::strcmp(key, "Surface") == 0;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (!initial && (!controller || controller->GetLocalProcessId() == 0))
  {
    vtkErrorMacro(<< this->RefusalMessage(key));
  }
  this->Superclass::SetActiveRepresentation(OutlineKey);
}
