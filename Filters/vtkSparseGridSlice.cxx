#include "vtkSparseGridSlice.h"

#include "sgEvaluator.h"
#include "sgSlice.h"
#include "vtkSparseGridImage.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>
#include <exception>

vtkStandardNewMacro(vtkSparseGridSlice);

//------------------------------------------------------------------------------
void vtkSparseGridSlice::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Origin: (" << this->Origin[0] << ", " << this->Origin[1] << ", "
     << this->Origin[2] << ")\n";
  os << indent << "Normal: (" << this->Normal[0] << ", " << this->Normal[1] << ", "
     << this->Normal[2] << ")\n";
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}

//------------------------------------------------------------------------------
int vtkSparseGridSlice::GetMinimumResolution()
{
  return sparsegrid::MinSliceResolution;
}

//------------------------------------------------------------------------------
int vtkSparseGridSlice::GetMaximumResolution()
{
  return sparsegrid::MaxSliceResolution;
}

//------------------------------------------------------------------------------
int vtkSparseGridSlice::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
int vtkSparseGridSlice::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  output->Initialize();
  std::string error;
  const std::optional<sparsegrid::SparseGrid> carried = vtkSparseGridImage::Extract(input, error);
  if (!carried)
  {
    vtkErrorMacro("The input is not a sparse grid image: " << error);
    return 0;
  }
  const sparsegrid::SparseGrid& grid = *carried;
  const sparsegrid::Vector3 origin = { this->Origin[0], this->Origin[1], this->Origin[2] };
  const sparsegrid::Vector3 normal = { this->Normal[0], this->Normal[1], this->Normal[2] };
  const bool firstPiece = !outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) ||
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) <= 0;
  try
  {
    vtkNew<vtkDoubleArray> values;
    values->SetName(grid.GetValueName().c_str());
    if (!firstPiece)
    {
      // Every piece holds the whole grid: piece 0 makes the slice, the others check the request
      // the same way and stay empty, so nothing depends on the number of pieces.
      sparsegrid::MakeSliceMesh(grid.GetBounds(), origin, normal, this->Resolution);
      output->GetPointData()->SetScalars(values);
      return 1;
    }
    const sparsegrid::SliceMesh mesh =
      sparsegrid::MakeSliceMesh(grid.GetBounds(), origin, normal, this->Resolution);
    const vtkIdType count = mesh.GetNumberOfPoints();

    vtkNew<vtkDoubleArray> coordinates;
    coordinates->SetNumberOfComponents(3);
    coordinates->SetNumberOfTuples(count);
    std::copy(mesh.Points.begin(), mesh.Points.end(), coordinates->GetPointer(0));
    vtkNew<vtkPoints> points;
    points->SetData(coordinates);

    values->SetNumberOfTuples(count);
    sparsegrid::Evaluator(grid, 0.0, this->NumberOfThreads)
      .Evaluate(mesh.Points.data(), count, values->GetPointer(0));

    vtkNew<vtkIdTypeArray> offsets;
    offsets->SetNumberOfTuples(static_cast<vtkIdType>(mesh.Offsets.size()));
    std::copy(mesh.Offsets.begin(), mesh.Offsets.end(), offsets->GetPointer(0));
    vtkNew<vtkIdTypeArray> connectivity;
    connectivity->SetNumberOfTuples(static_cast<vtkIdType>(mesh.Connectivity.size()));
    std::copy(mesh.Connectivity.begin(), mesh.Connectivity.end(), connectivity->GetPointer(0));
    vtkNew<vtkCellArray> polys;
    if (!mesh.Offsets.empty())
    {
      polys->SetData(offsets, connectivity);
    }

    output->SetPoints(points);
    output->SetPolys(polys);
    output->GetPointData()->SetScalars(values);
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro("Slicing failed: " << e.what());
    return 0;
  }
  return 1;
}
