/**
 * @class   vtkImageDataToSparseGrid
 * @brief   builds a level-n sparse grid image from a uniform volume's point array
 *
 * The sparse grid spans the input image's bounds. Its nodal values are trilinear samples of the
 * input array (the array to process, default: the active point scalars; Component selects one
 * component of a multi-component array), then hierarchized. Real volumes do not vanish on the
 * box, so Boundary (default on) adds the boundary hats; without them the grid is forced to 0 on
 * the faces. Oriented images (non-identity direction matrix), 2D images, non-finite values and
 * levels or sizes that do not fit fail the request with an error.
 *
 * @sa vtkSparseGridImage vtkSparseGridProbe
 */
#ifndef vtkImageDataToSparseGrid_h
#define vtkImageDataToSparseGrid_h

#include "SparseGridFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"

class SPARSEGRIDFILTERS_EXPORT vtkImageDataToSparseGrid : public vtkImageAlgorithm
{
public:
  static vtkImageDataToSparseGrid* New();
  vtkTypeMacro(vtkImageDataToSparseGrid, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Sparse grid level n (finest mesh 2^-n of the box). Default: 8.
  vtkSetMacro(Level, int);
  vtkGetMacro(Level, int);
  ///@}

  ///@{
  /// Whether the grid has boundary hats (level 0). Default: on.
  vtkSetMacro(Boundary, bool);
  vtkGetMacro(Boundary, bool);
  vtkBooleanMacro(Boundary, bool);
  ///@}

  ///@{
  /// Component of the input array to sample. Default: 0.
  vtkSetClampMacro(Component, int, 0, 1024);
  vtkGetMacro(Component, int);
  ///@}

  ///@{
  /// Threads for hierarchization (0: all cores). Default: 0.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkImageDataToSparseGrid();
  ~vtkImageDataToSparseGrid() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Level = 8;
  bool Boundary = true;
  int Component = 0;
  int NumberOfThreads = 0;

private:
  vtkImageDataToSparseGrid(const vtkImageDataToSparseGrid&) = delete;
  void operator=(const vtkImageDataToSparseGrid&) = delete;
};

#endif
