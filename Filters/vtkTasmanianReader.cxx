#include "vtkTasmanianReader.h"

#include "sgTasmanian.h"
#include "vtkSparseGridImage.h"

#include "vtkObjectFactory.h"

#include <fstream>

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
  std::ifstream in(fileName, std::ios::binary);
  std::string start(12, '\0');
  in.read(&start[0], static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  return sparsegrid::LooksLikeTasmanian(start) ? 1 : 0;
}

//------------------------------------------------------------------------------
sparsegrid::SparseGrid vtkTasmanianReader::ReadGrid()
{
  return sparsegrid::ReadTasmanian(this->FileName, "value", &vtkSparseGridImage::NewCoefficients);
}
