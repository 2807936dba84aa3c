/**
 * @class   vtkTasmanianWriter
 * @brief   writes the sparse grid of a sparse grid image as a Tasmanian grid file
 *
 * The file is what `TasmanianSparseGrid::write` writes for the same interpolant: a local
 * polynomial grid of order 1 with one output, rule localp-boundary for grids with boundary
 * (Tasmanian 8.3 and later) or localp-zero, the grid's bounds as domain transform, surpluses and
 * nodal values; Tasmanian reads it with `read()`. ASCII unless Binary is on. The file is written
 * atomically; only rank 0 writes.
 *
 * @sa vtkTasmanianReader vtkSparseGridWriter
 */
#ifndef vtkTasmanianWriter_h
#define vtkTasmanianWriter_h

#include "SparseGridIOModule.h" // For export macro
#include "vtkSparseGridWriter.h"

class SPARSEGRIDIO_EXPORT vtkTasmanianWriter : public vtkSparseGridWriter
{
public:
  static vtkTasmanianWriter* New();
  vtkTypeMacro(vtkTasmanianWriter, vtkSparseGridWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Write Tasmanian's binary format instead of ASCII. Default: off.
  vtkSetMacro(Binary, bool);
  vtkGetMacro(Binary, bool);
  vtkBooleanMacro(Binary, bool);
  ///@}

protected:
  vtkTasmanianWriter() = default;
  ~vtkTasmanianWriter() override = default;

#ifndef __VTK_WRAP__
  void WriteGrid(const sparsegrid::SparseGrid& grid) override;
#endif

  bool Binary = false;

private:
  vtkTasmanianWriter(const vtkTasmanianWriter&) = delete;
  void operator=(const vtkTasmanianWriter&) = delete;
};

#endif
