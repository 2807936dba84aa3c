/**
 * @class   vtkSparseGridWriter
 * @brief   writes the sparse grid of a sparse grid image to a .sgrid file
 *
 * The file is written to a temporary file beside FileName and renamed over it only when
 * complete, so a failed or interrupted write leaves the previous file intact. Errors (an input
 * that carries no sparse grid, an unwritable path) are reported with vtkErrorMacro and leave
 * GetErrorCode() non-zero. Under MPI (a global controller with several ranks) the grid is
 * replicated, so only rank 0 writes.
 *
 * Subclasses write the formats of other libraries (vtkSGppWriter, vtkTasmanianWriter).
 *
 * @sa vtkSparseGridReader vtkSparseGridImage
 */
#ifndef vtkSparseGridWriter_h
#define vtkSparseGridWriter_h

#include "SparseGridIOModule.h" // For export macro
#include "vtkWriter.h"

#ifndef __VTK_WRAP__
#include "sgSparseGrid.h" // For sparsegrid::SparseGrid
#endif

class SPARSEGRIDIO_EXPORT vtkSparseGridWriter : public vtkWriter
{
public:
  static vtkSparseGridWriter* New();
  vtkTypeMacro(vtkSparseGridWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .sgrid file to write. Default: none.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

protected:
  vtkSparseGridWriter();
  ~vtkSparseGridWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

#ifndef __VTK_WRAP__
  /// Writes `grid` to FileName (set). Subclasses write other formats here.
  /// @throws std::exception naming the problem.
  virtual void WriteGrid(const sparsegrid::SparseGrid& grid);
#endif

  char* FileName = nullptr;

private:
  vtkSparseGridWriter(const vtkSparseGridWriter&) = delete;
  void operator=(const vtkSparseGridWriter&) = delete;
};

#endif
