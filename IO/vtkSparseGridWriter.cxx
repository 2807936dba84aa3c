#include "vtkSparseGridWriter.h"

#include "sgFormat.h"
#include "vtkSparseGridImage.h"

#include "vtkErrorCode.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkSparseGridWriter);

//------------------------------------------------------------------------------
vtkSparseGridWriter::vtkSparseGridWriter() = default;

//------------------------------------------------------------------------------
vtkSparseGridWriter::~vtkSparseGridWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkSparseGridWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}

//------------------------------------------------------------------------------
int vtkSparseGridWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkSparseGridWriter::WriteGrid(const sparsegrid::SparseGrid& grid)
{
  sparsegrid::WriteGrid(grid, this->FileName);
}

//------------------------------------------------------------------------------
void vtkSparseGridWriter::WriteData()
{
  this->SetErrorCode(vtkErrorCode::NoError);
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set: nothing written.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  // The grid is replicated on every rank: one file, written by rank 0.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetLocalProcessId() > 0)
  {
    return;
  }
  std::string error;
  const std::optional<sparsegrid::SparseGrid> carried =
    vtkSparseGridImage::Extract(this->GetInput(), error);
  if (!carried)
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << error);
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  const sparsegrid::SparseGrid& grid = *carried;
  try
  {
    this->WriteGrid(grid);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot write sparse grid: " << e.what());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
  }
}
