#include "vtkSparseGridProbe.h"

#include "sgEvaluator.h"
#include "vtkSparseGridImage.h"

#include "vtkCharArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <vector>

vtkStandardNewMacro(vtkSparseGridProbe);

//------------------------------------------------------------------------------
vtkSparseGridProbe::vtkSparseGridProbe()
{
  this->SetNumberOfInputPorts(2);
}

//------------------------------------------------------------------------------
void vtkSparseGridProbe::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MemoryLimit: " << this->MemoryLimit << " MB\n";
  os << indent << "Epsilon: " << this->Epsilon << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}

//------------------------------------------------------------------------------
void vtkSparseGridProbe::SetSourceConnection(vtkAlgorithmOutput* source)
{
  this->SetInputConnection(1, source);
}

//------------------------------------------------------------------------------
int vtkSparseGridProbe::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkDataSet" : "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
int vtkSparseGridProbe::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (!this->Superclass::RequestUpdateExtent(request, inputVector, outputVector))
  {
    return 0;
  }
  // The sparse grid is always needed whole.
  vtkInformation* source = inputVector[1]->GetInformationObject(0);
  if (source && source->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    int extent[6];
    source->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
    source->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent, 6);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSparseGridProbe::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0], 0);
  vtkDataObject* source = vtkDataObject::GetData(inputVector[1], 0);
  vtkDataSet* output = vtkDataSet::GetData(outputVector, 0);
  std::string error;
  const std::optional<sparsegrid::SparseGrid> carried = vtkSparseGridImage::Extract(source, error);
  if (!carried)
  {
    vtkErrorMacro("The source is not a sparse grid image: " << error);
    return 0;
  }
  const sparsegrid::SparseGrid& grid = *carried;
  const vtkIdType count = input->GetNumberOfPoints();
  const double bytes = 9.0 * static_cast<double>(count) + 24.0 * static_cast<double>(count);
  if (bytes > this->MemoryLimit * 1e6)
  {
    vtkErrorMacro("Probing " << count << " points needs " << bytes / 1e6
                             << " MB, above the MemoryLimit of " << this->MemoryLimit << " MB.");
    return 0;
  }
  output->ShallowCopy(input);
  try
  {
    std::vector<double> xyz(3 * static_cast<std::size_t>(count));
    for (vtkIdType k = 0; k < count; ++k)
    {
      input->GetPoint(k, &xyz[3 * k]);
    }
    vtkNew<vtkDoubleArray> values;
    values->SetName(grid.GetValueName().c_str());
    values->SetNumberOfTuples(count);
    sparsegrid::Evaluator(grid, this->Epsilon, this->NumberOfThreads)
      .Evaluate(xyz.data(), count, values->GetPointer(0));
    vtkNew<vtkCharArray> mask;
    mask->SetName("vtkValidPointMask");
    mask->SetNumberOfTuples(count);
    const sparsegrid::Bounds& b = grid.GetBounds();
    for (vtkIdType k = 0; k < count; ++k)
    {
      const double* p = &xyz[3 * k];
      const bool inside = p[0] >= b[0] && p[0] <= b[1] && p[1] >= b[2] && p[1] <= b[3] &&
        p[2] >= b[4] && p[2] <= b[5];
      mask->SetValue(k, inside ? 1 : 0);
    }
    output->GetPointData()->AddArray(values);
    output->GetPointData()->AddArray(mask);
    output->GetPointData()->SetActiveScalars(values->GetName());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Probing failed: " << e.what());
    return 0;
  }
  return 1;
}
