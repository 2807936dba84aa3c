#include "vtkImageDataToSparseGrid.h"

#include "sgLayout.h"
#include "sgVolume.h"
#include "vtkSparseGridImage.h"

#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDataSetAttributes.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix3x3.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <cmath>

vtkStandardNewMacro(vtkImageDataToSparseGrid);

namespace
{
/// The sparse grid bounds of an image from its pipeline information.
sparsegrid::Bounds BoundsOf(const int extent[6], const double origin[3], const double spacing[3])
{
  sparsegrid::UniformVolume volume;
  for (int d = 0; d < 3; ++d)
  {
    volume.Dims[d] = extent[2 * d + 1] - extent[2 * d] + 1;
    volume.Origin[d] = origin[d] + extent[2 * d] * spacing[d];
    volume.Spacing[d] = spacing[d];
  }
  sparsegrid::CheckVolume(volume);
  return volume.GetBounds();
}
} // namespace

//------------------------------------------------------------------------------
vtkImageDataToSparseGrid::vtkImageDataToSparseGrid()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

//------------------------------------------------------------------------------
void vtkImageDataToSparseGrid::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Level: " << this->Level << "\n";
  os << indent << "Boundary: " << this->Boundary << "\n";
  os << indent << "Component: " << this->Component << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}

//------------------------------------------------------------------------------
int vtkImageDataToSparseGrid::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (this->Level < sparsegrid::MinLevel || this->Level > sparsegrid::MaxLevel)
  {
    vtkErrorMacro("Level " << this->Level << " is outside [" << sparsegrid::MinLevel << ", "
                           << sparsegrid::MaxLevel << "].");
    return 0;
  }
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  int extent[6];
  double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
  in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  if (in->Has(vtkDataObject::ORIGIN()))
    in->Get(vtkDataObject::ORIGIN(), origin);
  if (in->Has(vtkDataObject::SPACING()))
    in->Get(vtkDataObject::SPACING(), spacing);
  vtkInformation* out = outputVector->GetInformationObject(0);
  try
  {
    vtkSparseGridImage::StoreInformation(this->Level, BoundsOf(extent, origin, spacing), out);
  }
  catch (const std::exception& error)
  {
    vtkErrorMacro(<< error.what());
    return 0;
  }
  out->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkImageDataToSparseGrid::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Every node may sample any voxel: ask for the whole input, on every rank (a piece request
  // would give each rank its own piece, and each rank a different grid).
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  int extent[6];
  in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent, 6);
  return 1;
}

//------------------------------------------------------------------------------
int vtkImageDataToSparseGrid::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  output->Initialize();
  vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector);
  if (!input || !array)
  {
    vtkErrorMacro("The input image has no point array to sample (set the array to process).");
    return 0;
  }
  if (this->Component >= array->GetNumberOfComponents())
  {
    vtkErrorMacro("Component " << this->Component << " does not exist: array '"
                               << (array->GetName() ? array->GetName() : "") << "' has "
                               << array->GetNumberOfComponents() << " component(s).");
    return 0;
  }
  if (!input->GetDirectionMatrix()->IsIdentity())
  {
    vtkErrorMacro("Oriented images (non-identity direction matrix) are not supported.");
    return 0;
  }
  const vtkIdType values = array->GetNumberOfTuples();
  for (vtkIdType k = 0; k < values; ++k)
  {
    if (!std::isfinite(array->GetComponent(k, this->Component)))
    {
      vtkErrorMacro("The input array holds a non-finite value at point " << k << ".");
      return 0;
    }
  }
  sparsegrid::UniformVolume volume;
  int dims[3];
  input->GetDimensions(dims);
  double bounds[6];
  input->GetBounds(bounds);
  for (int d = 0; d < 3; ++d)
  {
    volume.Dims[d] = dims[d];
    volume.Origin[d] = input->GetOrigin()[d] + input->GetExtent()[2 * d] * input->GetSpacing()[d];
    volume.Spacing[d] = input->GetSpacing()[d];
  }
  try
  {
    sparsegrid::FieldFunction sampler;
    switch (array->GetDataType())
    {
      vtkTemplateMacro(
        sampler = sparsegrid::TrilinearSampler(static_cast<const VTK_TT*>(array->GetVoidPointer(0)),
          array->GetNumberOfComponents(), this->Component, volume));
      default:
        vtkErrorMacro("Unsupported array type " << array->GetDataTypeAsString() << ".");
        return 0;
    }
    vtkSparseGridImage::Interpolate(output, this->Level, volume.GetBounds(), this->Boundary,
      array->GetName() ? array->GetName() : "value", sampler, this->NumberOfThreads);
    vtkSparseGridImage::KeepExtentOnFirstPiece(outputVector->GetInformationObject(0), output);
  }
  catch (const std::exception& error)
  {
    vtkErrorMacro("Cannot build the sparse grid: " << error.what());
    output->Initialize();
    return 0;
  }
  return 1;
}
