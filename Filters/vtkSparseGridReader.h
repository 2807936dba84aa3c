/**
 * @class   vtkSparseGridReader
 * @brief   reads a .sgrid file into a sparse grid image
 *
 * The output is a sparse grid image (vtkSparseGridImage): the whole grid on every request and on
 * every MPI rank (the data is replicated, never split into pieces). The file format is documented
 * in sgFormat.h and docs/FORMAT.md; a malformed file fails the request with an error naming the
 * defect.
 *
 * @sa vtkSparseGridWriter vtkSparseGridImage
 */
#ifndef vtkSparseGridReader_h
#define vtkSparseGridReader_h

#include "SparseGridFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"

class SPARSEGRIDFILTERS_EXPORT vtkSparseGridReader : public vtkImageAlgorithm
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

  char* FileName = nullptr;

private:
  vtkSparseGridReader(const vtkSparseGridReader&) = delete;
  void operator=(const vtkSparseGridReader&) = delete;
};

#endif
