#include "vtkSGppReader.h"

#include "sgFiles.h"
#include "sgSGpp.h"
#include "vtkSparseGridImage.h"

#include "vtkObjectFactory.h"

#include <algorithm>
#include <cctype>
#include <sstream>

vtkStandardNewMacro(vtkSGppReader);

//------------------------------------------------------------------------------
vtkSGppReader::vtkSGppReader()
{
  this->InformationNeedsGrid = true;
}

//------------------------------------------------------------------------------
vtkSGppReader::~vtkSGppReader()
{
  this->SetSurplusFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkSGppReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SurplusFileName: " << (this->SurplusFileName ? this->SurplusFileName : "(none)")
     << "\n";
}

//------------------------------------------------------------------------------
std::string vtkSGppReader::GetSurplusFileToRead()
{
  if (this->SurplusFileName && *this->SurplusFileName)
  {
    return this->SurplusFileName;
  }
  return this->FileName ? sparsegrid::DefaultSurplusPath(this->FileName) : std::string();
}

//------------------------------------------------------------------------------
int vtkSGppReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return 0;
  }
  // The first bytes only: a large binary file must not be read as one huge token.
  std::istringstream in(sparsegrid::FileStart(fileName, 256));
  std::string type;
  int version = 0, dimension = 0;
  in >> type >> version >> dimension;
  // Any SG++ grid type: the reader then names the types it cannot read.
  const bool word = !type.empty() && type.size() < 64 &&
    std::all_of(type.begin(), type.end(), [](unsigned char c) { return std::isalnum(c) != 0; });
  return in && word && version > 0 && dimension > 0 ? 1 : 0;
}

//------------------------------------------------------------------------------
sparsegrid::SparseGrid vtkSGppReader::ReadGrid()
{
  return sparsegrid::ReadSGpp(this->FileName, this->GetSurplusFileToRead());
}
