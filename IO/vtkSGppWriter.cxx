#include "vtkSGppWriter.h"

#include "sgSGpp.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkSGppWriter);

//------------------------------------------------------------------------------
vtkSGppWriter::~vtkSGppWriter()
{
  this->SetSurplusFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkSGppWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SurplusFileName: " << (this->SurplusFileName ? this->SurplusFileName : "(none)")
     << "\n";
}

//------------------------------------------------------------------------------
void vtkSGppWriter::WriteGrid(const sparsegrid::SparseGrid& grid)
{
  const bool named = this->SurplusFileName && *this->SurplusFileName;
  sparsegrid::WriteSGpp(grid, this->FileName,
    named ? std::string(this->SurplusFileName) : sparsegrid::DefaultSurplusPath(this->FileName));
}
