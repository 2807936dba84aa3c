/**
 * @class   vtkSparseGridImage
 * @brief   carries a sparse grid inside a vtkImageData: the "sparse grid image"
 *
 * A sparse grid image is a plain vtkImageData whose origin, spacing and extent describe the
 * equivalent full grid of the sparse grid (so bounds, outlines and information panels are right)
 * and which holds no point arrays. The sparse grid itself travels in field data, which survives
 * shallow copies, deep copies and ParaView's data delivery:
 *
 * - `SparseGridHeader` (vtkDoubleArray, 9 values): layout version (1: a regular grid, 2: an
 *   adaptive grid), level (an adaptive grid's finest level), boundary (0/1), xmin, xmax, ymin,
 *   ymax, zmin, zmax
 * - for an adaptive grid (a point set, sgLayout.h) only: `SparseGridSubspaces`
 *   (vtkTypeInt64Array, 4 components: l1, l2, l3, hat count per subspace in storage order) and
 *   `SparseGridHats` (vtkTypeUInt32Array, 3 components: the hat numbers of the incomplete
 *   subspaces' hats), as the .sgrid format's version 2 holds them
 * - `SparseGridCoefficients` (vtkDoubleArray, one component): the hierarchical surpluses in
 *   storage order (sgLayout.h)
 * - `SparseGridValueName` (vtkStringArray, 1 value): what the values are
 * - an array named after the value ("value" when the name is empty or taken; vtkDoubleArray,
 *   2 values): the minimum and maximum of the values at the nodes, as GetValueRange gives them.
 *   ParaView colours by it (Color By) and takes the colour map's range from it. The three arrays
 *   above are not hidden from ParaView's array lists: filters that pass only listed arrays
 *   (Pass Arrays) would drop them, and with them the grid.
 * - `SparseGridValueQuantiles` (vtkDoubleArray, one tuple of 33 components): the quantiles at
 *   0, 1/32, ..., 1 of the interpolant's values at 4096 points spread through the box
 *   (sgStatistics.h), hidden from array lists (GUI_HIDE); ParaView's default opacity map is
 *   chosen from them.
 * - `SparseGridSummary` (vtkStringArray, 1 value): level, boundary, points, memory of the
 *   coefficients and the equivalent full grid, for ParaView's Information panel (hidden from
 *   array lists; empty but on pieces other than 0, see KeepExtentOnFirstPiece).
 * The last two are derived: an image without them is still a sparse grid image.
 *
 * The equivalent full grid spans the bounds with 2^n cells per axis (boundary nodes included);
 * above level 20 it is shown with 2^20 cells so that its point count stays within vtkIdType.
 * Nothing allocates that full grid.
 *
 * @sa vtkSparseGridReader vtkSparseGridWriter
 */
#ifndef vtkSparseGridImage_h
#define vtkSparseGridImage_h

#include "SparseGridFiltersModule.h" // For export macro
#include "vtkObject.h"

#include <string> // For value names and error messages

#ifndef __VTK_WRAP__
#include "sgSparseGrid.h" // For sparsegrid::SparseGrid
#include <optional>       // For Extract
#endif

class vtkDataObject;
class vtkDoubleArray;
class vtkTypeInt64Array;
class vtkTypeUInt32Array;
class vtkImageData;
class vtkInformation;

class SPARSEGRIDFILTERS_EXPORT vtkSparseGridImage : public vtkObject
{
public:
  static vtkSparseGridImage* New();
  vtkTypeMacro(vtkSparseGridImage, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// True when `data` is an image that carries a complete, consistent sparse grid.
  static bool IsSparseGridImage(vtkDataObject* data);

  /// Level of the sparse grid `data` carries (an adaptive grid's finest level), or -1 when it
  /// carries none.
  static int GetLevel(vtkDataObject* data);

  /// True when `data` carries an adaptive grid (a point set).
  static bool IsAdaptive(vtkDataObject* data);

  ///@{
  /// The subspace records and hat numbers of the adaptive grid `data` carries (shared), or
  /// nullptr for a regular grid or none.
  static vtkTypeInt64Array* GetSubspaces(vtkDataObject* data);
  static vtkTypeUInt32Array* GetHats(vtkDataObject* data);
  ///@}

  /// Number of coefficients of the sparse grid `data` carries, or -1.
  static vtkIdType GetNumberOfCoefficients(vtkDataObject* data);

  /// Cells per axis of the equivalent full grid shown for a level-n grid.
  static int GetFullGridCells(int level);

  ///@{
  /// Parts of the sparse grid `data` carries, for scripting: the coefficient array (shared, not
  /// copied; nullptr when there is no sparse grid), boundary flag (-1 when none), bounds and value
  /// name (false / empty when none).
  static vtkDoubleArray* GetCoefficients(vtkDataObject* data);
  static int GetBoundary(vtkDataObject* data);
  static bool GetBounds(vtkDataObject* data, double bounds[6]);
  static std::string GetValueName(vtkDataObject* data);
  ///@}

  /// The range of the values at the sparse grid's nodes, from its coefficients (one
  /// dehierarchized copy: O(N) time and memory, nothing expanded). The interpolant may reach a
  /// little beyond it between nodes. False when `data` carries no sparse grid.
  static bool GetValueRange(vtkDataObject* data, double range[2]);

  /// The name of the value-range array for a value name: the name itself, or "value" when it is
  /// empty or an internal array's name.
  static std::string GetValueArrayName(const std::string& valueName);

  ///@{
  /// Names of the field arrays holding the value name and the value quantiles.
  static const char* GetValueNameArrayName();
  static const char* GetQuantilesArrayName();
  ///@}

  /// Makes `image` the sparse grid image of a level-n grid whose surpluses are `coefficients`
  /// (shared, not copied). Returns false, with an error, when the count or bounds do not fit.
  static bool Create(vtkImageData* image, int level, bool boundary, const double bounds[6],
    const char* valueName, vtkDoubleArray* coefficients);

  /// Makes `image` the sparse grid image of an adaptive grid: `subspaces` and `hats` as described
  /// above (copied), `coefficients` its surpluses (shared, not copied). Returns false, with an
  /// error, when they are inconsistent.
  static bool CreateAdaptive(vtkImageData* image, vtkTypeInt64Array* subspaces,
    vtkTypeUInt32Array* hats, bool boundary, const double bounds[6], const char* valueName,
    vtkDoubleArray* coefficients);

#ifndef __VTK_WRAP__
  /// A zero grid whose coefficients live in a new vtkDoubleArray, so that Store() hands them to
  /// an image without copying.
  static sparsegrid::SparseGrid NewGrid(
    int level, const sparsegrid::Bounds& bounds, bool boundary, const std::string& valueName);

  /// Storage for `count` coefficients inside a new vtkDoubleArray (a sparsegrid::ReadGrid
  /// allocator).
  static std::shared_ptr<double> NewCoefficients(std::int64_t count);

  /// Makes `image` the sparse grid image of `grid`: geometry and field data; point data cleared.
  /// Coefficients made by NewGrid()/NewCoefficients() or taken from another image are shared, any
  /// others are copied once. The value range takes one dehierarchized copy (O(N)), the value
  /// quantiles 4096 evaluations.
  static void Store(const sparsegrid::SparseGrid& grid, vtkImageData* image);

  /// Every piece of a producer's output carries the whole grid (its field data); only piece 0
  /// keeps the image's extent, so that what sums over pieces (points, cells and memory in
  /// ParaView's data information, and the defaults ParaView derives from them, such as the
  /// opacity unit distance) does not depend on the number of ranks; the summary too, which is
  /// empty on the other pieces (ParaView joins the strings of all pieces). Call after Store.
  static void KeepExtentOnFirstPiece(vtkInformation* outInfo, vtkImageData* image);

  /// Makes `image` the sparse grid image of the level-n interpolant of `field` (coefficients in a
  /// new vtkDoubleArray, no copies). @throws what sparsegrid::SparseGrid::Interpolate throws.
  static void Interpolate(vtkImageData* image, int level, const sparsegrid::Bounds& bounds,
    bool boundary, const std::string& valueName, const sparsegrid::FieldFunction& field,
    int threads);

  /// Writes the geometry of the equivalent full grid of a level-n grid into pipeline information
  /// (WHOLE_EXTENT, ORIGIN, SPACING), for RequestInformation.
  static void StoreInformation(int level, const sparsegrid::Bounds& bounds, vtkInformation* info);

  /// The sparse grid `data` carries, sharing its coefficients (no copy); empty, with `error` set
  /// to what is missing or inconsistent, when it carries none.
  static std::optional<sparsegrid::SparseGrid> Extract(vtkDataObject* data, std::string& error);
#endif

protected:
  vtkSparseGridImage() = default;
  ~vtkSparseGridImage() override = default;

private:
  vtkSparseGridImage(const vtkSparseGridImage&) = delete;
  void operator=(const vtkSparseGridImage&) = delete;
};

#endif
