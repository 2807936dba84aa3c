#include "vtkSparseGridReader.h"

#include "sgFormat.h"
#include "vtkSparseGridImage.h"

#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkSparseGridReader);

//------------------------------------------------------------------------------
vtkSparseGridReader::vtkSparseGridReader()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkSparseGridReader::~vtkSparseGridReader()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkSparseGridReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "InformationNeedsGrid: " << (this->InformationNeedsGrid ? "yes" : "no") << "\n";
}

//------------------------------------------------------------------------------
int vtkSparseGridReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return 0;
  }
  return sparsegrid::FileStart(fileName, 8) == "SGVISGRD" ? 1 : 0;
}

//------------------------------------------------------------------------------
sparsegrid::SparseGrid vtkSparseGridReader::ReadGrid()
{
  return sparsegrid::ReadGrid(this->FileName, &vtkSparseGridImage::NewCoefficients);
}

//------------------------------------------------------------------------------
int vtkSparseGridReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  this->GridOfInformation.reset();
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set: nothing to read.");
    return 0;
  }
  try
  {
    vtkInformation* info = outputVector->GetInformationObject(0);
    if (this->InformationNeedsGrid)
    {
      this->GridOfInformation = std::make_shared<sparsegrid::SparseGrid>(this->ReadGrid());
      const sparsegrid::SparseGrid& grid = *this->GridOfInformation;
      vtkSparseGridImage::StoreInformation(
        grid.GetLayout().GetFinestLevel(), grid.GetBounds(), info);
    }
    else
    {
      const sparsegrid::GridHeader header = sparsegrid::ReadGridHeader(this->FileName);
      vtkSparseGridImage::StoreInformation(header.Level, header.WorldBounds, info);
    }
    info->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  }
  catch (const std::exception& error)
  {
    vtkErrorMacro("Cannot read sparse grid: " << error.what());
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkSparseGridReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  try
  {
    std::shared_ptr<sparsegrid::SparseGrid> grid = std::move(this->GridOfInformation);
    vtkSparseGridImage::Store(grid ? *grid : this->ReadGrid(), output);
    vtkSparseGridImage::KeepExtentOnFirstPiece(outputVector->GetInformationObject(0), output);
  }
  catch (const std::exception& error)
  {
    vtkErrorMacro("Cannot read sparse grid: " << error.what());
    output->Initialize();
    return 0;
  }
  return 1;
}
