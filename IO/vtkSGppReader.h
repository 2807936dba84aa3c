/**
 * @class   vtkSGppReader
 * @brief   reads an SG++ grid and its surpluses into a sparse grid image
 *
 * FileName is what SG++'s `Grid::serialize()` writes, SurplusFileName what `DataVector::toFile`
 * writes (or plain numbers, numpy.savetxt) in the grid's point order; without a SurplusFileName the
 * reader takes FileName with its extension replaced by ".alpha". `linear` and `linearBoundary` 3D
 * grids with a bounding box are read exactly, regular or adaptive: an adaptive grid becomes the
 * smallest regular grid that holds all its points (zero surpluses elsewhere), refused before
 * anything is allocated when that grid does not fit in memory. Any other grid type, dimension,
 * stretching or a malformed file fails the request with an error naming the problem (sgSGpp.h).
 *
 * @sa vtkSGppWriter vtkTasmanianReader vtkSparseGridImage
 */
#ifndef vtkSGppReader_h
#define vtkSGppReader_h

#include "SparseGridIOModule.h" // For export macro
#include "vtkSparseGridReader.h"

#include <string> // For the surplus file name

class SPARSEGRIDIO_EXPORT vtkSGppReader : public vtkSparseGridReader
{
public:
  static vtkSGppReader* New();
  vtkTypeMacro(vtkSGppReader, vtkSparseGridReader);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The surplus vector file. Default: none, meaning FileName with the extension ".alpha".
  vtkSetFilePathMacro(SurplusFileName);
  vtkGetFilePathMacro(SurplusFileName);
  ///@}

  /// The surplus file this reader reads: SurplusFileName, or the one derived from FileName.
  std::string GetSurplusFileToRead();

  /// 1 when the file starts like an SG++ grid serialization (of any grid type).
  static int CanReadFile(const char* fileName);

protected:
  vtkSGppReader();
  ~vtkSGppReader() override;

#ifndef __VTK_WRAP__
  sparsegrid::SparseGrid ReadGrid() override;
#endif

  char* SurplusFileName = nullptr;

private:
  vtkSGppReader(const vtkSGppReader&) = delete;
  void operator=(const vtkSGppReader&) = delete;
};

#endif
