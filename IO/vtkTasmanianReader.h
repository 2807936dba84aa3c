/**
 * @class   vtkTasmanianReader
 * @brief   reads a Tasmanian local polynomial grid file into a sparse grid image
 *
 * FileName is what `TasmanianSparseGrid::write` writes, ASCII or binary: a 3D local polynomial
 * grid of order 1 with one output and loaded values, rule localp, localp-zero or localp-boundary,
 * with or without a domain transform. It is read exactly, regular or adaptive: an adaptive grid
 * becomes the smallest regular grid that holds all its points (zero surpluses elsewhere), refused
 * before anything is allocated when that grid does not fit in memory. Anything else fails the
 * request with an error naming what is unsupported or malformed (sgTasmanian.h).
 *
 * @sa vtkTasmanianWriter vtkSGppReader vtkSparseGridImage
 */
#ifndef vtkTasmanianReader_h
#define vtkTasmanianReader_h

#include "SparseGridIOModule.h" // For export macro
#include "vtkSparseGridReader.h"

class SPARSEGRIDIO_EXPORT vtkTasmanianReader : public vtkSparseGridReader
{
public:
  static vtkTasmanianReader* New();
  vtkTypeMacro(vtkTasmanianReader, vtkSparseGridReader);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// 1 when the file starts like a Tasmanian grid file ("TASMANIAN SG" or binary "TSG").
  static int CanReadFile(const char* fileName);

protected:
  vtkTasmanianReader();
  ~vtkTasmanianReader() override = default;

#ifndef __VTK_WRAP__
  sparsegrid::SparseGrid ReadGrid() override;
#endif

private:
  vtkTasmanianReader(const vtkTasmanianReader&) = delete;
  void operator=(const vtkTasmanianReader&) = delete;
};

#endif
