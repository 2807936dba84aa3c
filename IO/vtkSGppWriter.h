/**
 * @class   vtkSGppWriter
 * @brief   writes the sparse grid of a sparse grid image as an SG++ grid and surplus file
 *
 * FileName receives the grid as SG++'s `Grid::serialize()` writes it (`linear`, or
 * `linearBoundary` with boundary level 1 for grids with boundary), SurplusFileName the surpluses
 * as `DataVector::toFile` writes them, exact to the last bit; without a SurplusFileName the writer
 * uses FileName with the extension ".alpha". SG++ reads both back with `Grid.unserialize` and
 * `DataVector.fromFile`. Each file is written atomically; only rank 0 writes.
 *
 * @sa vtkSGppReader vtkSparseGridWriter
 */
#ifndef vtkSGppWriter_h
#define vtkSGppWriter_h

#include "SparseGridIOModule.h" // For export macro
#include "vtkSparseGridWriter.h"

class SPARSEGRIDIO_EXPORT vtkSGppWriter : public vtkSparseGridWriter
{
public:
  static vtkSGppWriter* New();
  vtkTypeMacro(vtkSGppWriter, vtkSparseGridWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The surplus vector file. Default: none, meaning FileName with the extension ".alpha".
  vtkSetFilePathMacro(SurplusFileName);
  vtkGetFilePathMacro(SurplusFileName);
  ///@}

protected:
  vtkSGppWriter() = default;
  ~vtkSGppWriter() override;

#ifndef __VTK_WRAP__
  void WriteGrid(const sparsegrid::SparseGrid& grid) override;
#endif

  char* SurplusFileName = nullptr;

private:
  vtkSGppWriter(const vtkSGppWriter&) = delete;
  void operator=(const vtkSGppWriter&) = delete;
};

#endif
