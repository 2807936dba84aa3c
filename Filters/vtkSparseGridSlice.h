/**
 * @class   vtkSparseGridSlice
 * @brief   a plane through a sparse grid image, sampled straight from the grid
 *
 * The input is a sparse grid image (vtkSparseGridImage); the output is a vtkPolyData: the part of
 * the plane (Origin, Normal) inside the grid's box as a mesh of quads, clipped to the box at its
 * edges, with one point array named after the grid's value (vtkSparseGridImage::GetValueName),
 * the interpolant evaluated at every point (threaded, sgEvaluator). The mesh is a lattice with
 * Resolution points along the longer side of the plane's part inside the box and nearly square
 * cells (sgSlice.h). A normal along a coordinate axis gives an axis-aligned lattice of exact
 * coordinates. Only the slice's points are evaluated: a level-20 grid, whose full grid would
 * hold 10^18 points, slices in O(Resolution^2) memory.
 *
 * The default Resolution, 512, samples the slice about as finely as a typical view shows it. It
 * is a property, not taken from the view: a filter runs on the data server, which knows nothing
 * of the views that show its output.
 *
 * Pieces: every piece of a sparse grid producer's output holds the whole grid, so piece 0 makes
 * the whole slice and the other pieces an empty polydata. The slice, its picture and ParaView's
 * data information then do not depend on the number of ranks.
 *
 * An input that is not a sparse grid image, a zero or non-finite normal, a non-finite origin or a
 * resolution outside 2..4096 fail the request with an error. A plane that misses the box gives an
 * empty output.
 *
 * @sa vtkSparseGridImage vtkSparseGridProbe
 */
#ifndef vtkSparseGridSlice_h
#define vtkSparseGridSlice_h

#include "SparseGridFiltersModule.h" // For export macro
#include "vtkPolyDataAlgorithm.h"

class SPARSEGRIDFILTERS_EXPORT vtkSparseGridSlice : public vtkPolyDataAlgorithm
{
public:
  static vtkSparseGridSlice* New();
  vtkTypeMacro(vtkSparseGridSlice, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// A point of the plane, in world coordinates. Default: (0, 0, 0).
  vtkSetVector3Macro(Origin, double);
  vtkGetVector3Macro(Origin, double);
  ///@}

  ///@{
  /// The plane's normal (any length but zero). Default: (0, 0, 1).
  vtkSetVector3Macro(Normal, double);
  vtkGetVector3Macro(Normal, double);
  ///@}

  ///@{
  /// Lattice points along the longer side of the plane's part inside the box, 2..4096 (checked
  /// when the filter runs). Default: 512.
  vtkSetMacro(Resolution, int);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /// Threads of the evaluation (0: all cores). The result does not depend on it. Default: 0.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /// The smallest and largest Resolution accepted.
  static int GetMinimumResolution();
  static int GetMaximumResolution();

protected:
  vtkSparseGridSlice() = default;
  ~vtkSparseGridSlice() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Origin[3] = { 0.0, 0.0, 0.0 };
  double Normal[3] = { 0.0, 0.0, 1.0 };
  int Resolution = 512;
  int NumberOfThreads = 0;

private:
  vtkSparseGridSlice(const vtkSparseGridSlice&) = delete;
  void operator=(const vtkSparseGridSlice&) = delete;
};

#endif
