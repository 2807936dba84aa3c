#include "vtkTasmanianWriter.h"

#include "sgTasmanian.h"

#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkTasmanianWriter);

//------------------------------------------------------------------------------
void vtkTasmanianWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Binary: " << (this->Binary ? "on" : "off") << "\n";
}

//------------------------------------------------------------------------------
void vtkTasmanianWriter::WriteGrid(const sparsegrid::SparseGrid& grid)
{
  sparsegrid::WriteTasmanian(grid, this->FileName, this->Binary);
}
