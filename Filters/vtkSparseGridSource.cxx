#include "vtkSparseGridSource.h"

#include "sgLayout.h"
#include "sgScenes.h"
#include "vtkSparseGridImage.h"

#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"

vtkStandardNewMacro(vtkSparseGridSource);

//------------------------------------------------------------------------------
vtkSparseGridSource::vtkSparseGridSource()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
void vtkSparseGridSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Scene: " << this->GetSceneName() << "\n";
  os << indent << "Level: " << this->Level << "\n";
  os << indent << "Boundary: " << this->Boundary << "\n";
  os << indent << "Frequency: " << this->Frequency << "\n";
  os << indent << "Alpha: " << this->Alpha << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "NumberOfBlobs: " << this->NumberOfBlobs << "\n";
  os << indent << "OrbitalScale: " << this->OrbitalScale << "\n";
  os << indent << "Radius: " << this->Radius << "\n";
  os << indent << "Decades: " << this->Decades << "\n";
  os << indent << "Width: " << this->Width << "\n";
  os << indent << "Adaptive: " << this->Adaptive << "\n";
  os << indent << "RefinementThreshold: " << this->RefinementThreshold << "\n";
  os << indent << "MaximumNumberOfPoints: " << this->MaximumNumberOfPoints << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}

//------------------------------------------------------------------------------
bool vtkSparseGridSource::SetSceneName(const char* name)
{
  try
  {
    this->SetScene(static_cast<int>(sparsegrid::SceneFromName(name ? name : "")));
    return true;
  }
  catch (const std::invalid_argument& error)
  {
    vtkErrorMacro(<< error.what());
    return false;
  }
}

//------------------------------------------------------------------------------
const char* vtkSparseGridSource::GetSceneName()
{
  return sparsegrid::SceneName(static_cast<sparsegrid::Scene>(this->Scene)).c_str();
}

//------------------------------------------------------------------------------
sparsegrid::SparseGrid vtkSparseGridSource::Build() const
{
  sparsegrid::SceneParameters parameters;
  parameters.Frequency = this->Frequency;
  parameters.Alpha = this->Alpha;
  parameters.Seed = static_cast<unsigned>(this->Seed);
  parameters.Blobs = this->NumberOfBlobs;
  parameters.Scale = this->OrbitalScale;
  parameters.Radius = this->Radius;
  parameters.Decades = this->Decades;
  parameters.Width = this->Width;
  const auto scene = static_cast<sparsegrid::Scene>(this->Scene);
  if (this->Adaptive)
  {
    return sparsegrid::MakeAdaptiveScene(scene, this->Level, this->RefinementThreshold,
      this->MaximumNumberOfPoints, parameters, this->Boundary, this->NumberOfThreads);
  }
  sparsegrid::SparseGrid grid = vtkSparseGridImage::NewGrid(
    this->Level, sparsegrid::SceneBounds, this->Boundary, sparsegrid::SceneName(scene));
  grid.Interpolate(sparsegrid::SceneFunction(scene, parameters), this->NumberOfThreads);
  return grid;
}

//------------------------------------------------------------------------------
int vtkSparseGridSource::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  this->GridOfInformation.reset();
  if (this->Level < sparsegrid::MinLevel || this->Level > sparsegrid::MaxLevel)
  {
    vtkErrorMacro("Level " << this->Level << " is outside [" << sparsegrid::MinLevel << ", "
                           << sparsegrid::MaxLevel << "].");
    return 0;
  }
  int level = this->Level;
  if (this->Adaptive)
  {
    try
    {
      this->GridOfInformation = std::make_shared<sparsegrid::SparseGrid>(this->Build());
      level = this->GridOfInformation->GetLayout().GetFinestLevel();
    }
    catch (const std::exception& error)
    {
      vtkErrorMacro("Cannot build the sparse grid: " << error.what());
      return 0;
    }
  }
  vtkInformation* info = outputVector->GetInformationObject(0);
  vtkSparseGridImage::StoreInformation(level, sparsegrid::SceneBounds, info);
  info->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkSparseGridSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  try
  {
    std::shared_ptr<sparsegrid::SparseGrid> grid = std::move(this->GridOfInformation);
    vtkSparseGridImage::Store(grid ? *grid : this->Build(), output);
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
