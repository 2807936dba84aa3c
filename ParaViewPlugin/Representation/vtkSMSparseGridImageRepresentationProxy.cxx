#include "vtkSMSparseGridImageRepresentationProxy.h"

#include "sgLook.h"
#include "vtkDataObject.h"
#include "vtkObjectFactory.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMTransferFunctionManager.h"
#include "vtkSMTransferFunctionProxy.h"
#include "vtkSparseGridImage.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkSMSparseGridImageRepresentationProxy);

namespace
{
/// ParaView's opacity function property as the transfer function manager created it.
bool IsDefaultOpacity(vtkSMProxy* opacity)
{
  vtkSMProperty* points = opacity ? opacity->GetProperty("Points") : nullptr;
  return points && points->IsValueDefault();
}

/// The colour map already serves data (ParaView marks a rescaled map) or keeps the range the
/// user or a state set: it is not fitted again.
bool IsInUse(vtkSMProxy* lookupTable)
{
  return vtkSMPropertyHelper(lookupTable, "ScalarRangeInitialized", true).GetAsInt() != 0 ||
    vtkSMPropertyHelper(lookupTable, "AutomaticRescaleRangeMode", true).GetAsInt() ==
    vtkSMTransferFunctionManager::NEVER;
}

/// The mean side of the data's box: the length of a typical ray through it.
double MeanSide(vtkPVDataInformation* information)
{
  const double* bounds = information->GetBounds();
  return ((bounds[1] - bounds[0]) + (bounds[3] - bounds[2]) + (bounds[5] - bounds[4])) / 3.0;
}
} // namespace

//------------------------------------------------------------------------------
void vtkSMSparseGridImageRepresentationProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VolumeTypeName: " << GetVolumeTypeName() << "\n";
}

//------------------------------------------------------------------------------
bool vtkSMSparseGridImageRepresentationProxy::SetRepresentationType(const char* type)
{
  const bool changed = this->Superclass::SetRepresentationType(type);
  if (changed && type && std::strcmp(type, GetVolumeTypeName()) == 0 &&
    !this->GetUsingScalarColoring())
  {
    this->ColorByValue();
  }
  return changed;
}

//------------------------------------------------------------------------------
bool vtkSMSparseGridImageRepresentationProxy::ColorByValue()
{
  auto* producer = vtkSMSourceProxy::SafeDownCast(vtkSMPropertyHelper(this, "Input").GetAsProxy());
  if (!producer)
    return false;
  const unsigned int port = vtkSMPropertyHelper(this, "Input").GetOutputPort();
  vtkPVDataInformation* information = producer->GetDataInformation(port);
  vtkPVDataSetAttributesInformation* fields = information->GetFieldDataInformation();
  vtkPVArrayInformation* valueName =
    fields->GetArrayInformation(vtkSparseGridImage::GetValueNameArrayName());
  if (!valueName || valueName->GetNumberOfStringValues() < 1) // one per rank
    return false;
  const std::string valueArray =
    vtkSparseGridImage::GetValueArrayName(valueName->GetStringValue(0));
  if (!fields->GetArrayInformation(valueArray.c_str()) ||
    !this->SetScalarColoring(valueArray.c_str(), vtkDataObject::FIELD))
    return false;
  this->FitTransferFunctions(information, valueArray.c_str());
  return true;
}

//------------------------------------------------------------------------------
void vtkSMSparseGridImageRepresentationProxy::FitTransferFunctions(
  vtkPVDataInformation* information, const char* valueArray)
{
  vtkSMProxy* lookupTable = vtkSMPropertyHelper(this, "LookupTable", true).GetAsProxy();
  vtkSMProxy* opacity = vtkSMPropertyHelper(this, "ScalarOpacityFunction", true).GetAsProxy();
  vtkPVArrayInformation* quantileInfo = information->GetFieldDataInformation()->GetArrayInformation(
    vtkSparseGridImage::GetQuantilesArrayName());
  const double unitDistance =
    vtkSMPropertyHelper(this, "ScalarOpacityUnitDistance", true).GetAsDouble();
  if (!lookupTable || !IsDefaultOpacity(opacity) || IsInUse(lookupTable) || !quantileInfo ||
    !(unitDistance > 0.0))
    return;
  std::vector<double> quantiles(quantileInfo->GetNumberOfComponents());
  for (int k = 0; k < quantileInfo->GetNumberOfComponents(); ++k)
    quantiles[k] = quantileInfo->GetComponentRange(k)[0];
  const double* range =
    information->GetFieldDataInformation()->GetArrayInformation(valueArray)->GetComponentRange(0);
  vtkSMTransferFunctionProxy::RescaleTransferFunction(lookupTable, range[0], range[1]);
  // The colour map and the opacity clamp values to the nodal range (the interpolant overshoots
  // it between nodes): so do the quantiles.
  for (double& quantile : quantiles)
    quantile = std::min(std::max(quantile, range[0]), range[1]);
  std::vector<double> points;
  try
  {
    for (const auto& point : sparsegrid::BalancedOpacityPoints(
           quantiles, range[0], range[1], MeanSide(information), unitDistance))
      points.insert(points.end(), { point[0], point[1], 0.5, 0.0 });
  }
  catch (const std::exception& error)
  {
    vtkWarningMacro("Default opacity for '" << valueArray << "' not fitted: " << error.what());
    return;
  }
  vtkSMPropertyHelper(opacity, "Points")
    .Set(points.data(), static_cast<unsigned int>(points.size()));
  opacity->UpdateVTKObjects();
}
