/**
 * @class   vtkSparseGridReader
 * @brief   reads a .sgrid file into a sparse grid image
 *
 * The output is a sparse grid image (vtkSparseGridImage): the whole grid on every request and on
 * every MPI rank (the data is replicated, never split into pieces). The file format is documented
 * in sgFormat.h and docs/FORMAT.md; a malformed file fails the request with an error naming the
 * defect.
 *
 * Subclasses read the grids of other libraries (vtkSGppReader, vtkTasmanianReader).
 *
 * @sa vtkSparseGridWriter vtkSparseGridImage
 */
#ifndef vtkSparseGridReader_h
#define vtkSparseGridReader_h

#include "SparseGridIOModule.h" // For export macro
#include "vtkImageAlgorithm.h"

#ifndef __VTK_WRAP__
#include "sgFormat.h" // For sparsegrid::GridHeader
#include <memory>     // For the grid read with the information
#endif

class SPARSEGRIDIO_EXPORT vtkSparseGridReader : public vtkImageAlgorithm
{
public:
  static vtkSparseGridReader* New();
  vtkTypeMacro(vtkSparseGridReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .sgrid file to read. Default: none.
  vtkSetFilePathMacro(FileName);
  vtkGetFilePathMacro(FileName);
  ///@}

  /// 1 when the file starts with the .sgrid magic (for reader factories and ParaView).
  static int CanReadFile(const char* fileName);

protected:
  vtkSparseGridReader();
  ~vtkSparseGridReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

#ifndef __VTK_WRAP__
  /// The file's grid, its coefficients in a VTK array (vtkSparseGridImage::NewCoefficients).
  /// Subclasses read other formats here. @throws std::exception naming the defect.
  virtual sparsegrid::SparseGrid ReadGrid();

  /// Formats without a header (SG++, Tasmanian) set this: RequestInformation then reads the whole
  /// grid, and RequestData uses that grid instead of reading the file again.
  bool InformationNeedsGrid = false;
  std::shared_ptr<sparsegrid::SparseGrid> GridOfInformation;
#endif

  char* FileName = nullptr;

private:
  vtkSparseGridReader(const vtkSparseGridReader&) = delete;
  void operator=(const vtkSparseGridReader&) = delete;
};

#endif
