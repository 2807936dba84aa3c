/**
 * @class   vtkSparseGridProbe
 * @brief   evaluates a sparse grid at the points of any data set
 *
 * Ports as in vtkProbeFilter: input 0 says where to evaluate (a plane, a line, a small
 * vtkImageData region, any data set), the source (port 1, SetSourceConnection) is a sparse grid
 * image. The output is the input with two more point arrays: the values (named after the sparse
 * grid's value name) and `vtkValidPointMask` (1 inside the grid's bounds, 0 outside, where the
 * value is 0). Nothing is expanded: only the requested points are evaluated. A request whose
 * output arrays exceed MemoryLimit fails with an error.
 *
 * @sa vtkSparseGridImage vtkProbeFilter
 */
#ifndef vtkSparseGridProbe_h
#define vtkSparseGridProbe_h

#include "SparseGridFiltersModule.h" // For export macro
#include "vtkDataSetAlgorithm.h"

class SPARSEGRIDFILTERS_EXPORT vtkSparseGridProbe : public vtkDataSetAlgorithm
{
public:
  static vtkSparseGridProbe* New();
  vtkTypeMacro(vtkSparseGridProbe, vtkDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The sparse grid image to evaluate (port 1).
  void SetSourceConnection(vtkAlgorithmOutput* source);

  ///@{
  /// Largest size of the new output arrays, in megabytes. Default: 4096.
  vtkSetClampMacro(MemoryLimit, double, 0.0, 1e12);
  vtkGetMacro(MemoryLimit, double);
  ///@}

  ///@{
  /// Truncation tolerance in data units: values are within Epsilon of the full interpolant.
  /// Default: 0 (exact).
  vtkSetClampMacro(Epsilon, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Epsilon, double);
  ///@}

  ///@{
  /// Threads (0: all cores). Default: 0.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkSparseGridProbe();
  ~vtkSparseGridProbe() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double MemoryLimit = 4096.0;
  double Epsilon = 0.0;
  int NumberOfThreads = 0;

private:
  vtkSparseGridProbe(const vtkSparseGridProbe&) = delete;
  void operator=(const vtkSparseGridProbe&) = delete;
};

#endif
