#include "vtkTasmanianReader.h"

#include "sgFiles.h"
#include "sgTasmanian.h"
#include "vtkSparseGridImage.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkTasmanianReader);

//------------------------------------------------------------------------------
vtkTasmanianReader::vtkTasmanianReader()
{
  this->InformationNeedsGrid = true;
}

//------------------------------------------------------------------------------
void vtkTasmanianReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}

//------------------------------------------------------------------------------
int vtkTasmanianReader::CanReadFile(const char* fileName)
{
  if (!fileName)
  {
    return 0;
  }
  return sparsegrid::LooksLikeTasmanian(sparsegrid::FileStart(fileName, 12)) ? 1 : 0;
}

//------------------------------------------------------------------------------
sparsegrid::SparseGrid vtkTasmanianReader::ReadGrid()
{
  return sparsegrid::ReadTasmanian(this->FileName);
}
