/**
 * @file sgSparseGrid.h
 * @brief A 3D sparse grid, regular or adaptive: layout, world bounds, value name and hierarchical
 * coefficients.
 *
 * Conventions, stated once:
 * - Levels follow sgLayout.h. World bounds are {xmin, xmax, ymin, ymax, zmin, zmax}; the unit cube
 * is mapped affinely onto them.
 * - Coefficients are the hierarchical surpluses, double precision, in Layout order. They live in a
 *   shared buffer: copies of a SparseGrid share (and see changes to) the same coefficients, and a
 *   grid can wrap memory owned elsewhere (a VTK array, a numpy array) without copying.
 * - Bad arguments throw std::invalid_argument; a grid too large for the memory available throws
 *   OutOfMemory (sgMemory.h) before anything is allocated.
 * See docs/METHOD.md (Sparse grids: hierarchical surpluses).
 */
#ifndef sgSparseGrid_h
#define sgSparseGrid_h

#include "sgLayout.h"

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace sparsegrid
{

using Bounds = std::array<double, 6>;

/// The unit cube [0,1]^3.
constexpr Bounds UnitBounds = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };

/// @throws std::invalid_argument unless every bound is finite and each max exceeds its min.
void CheckBounds(const Bounds& bounds);

/// f(xyz, count, values): fills values[0..count) at the world points xyz[3*k..3*k+2].
using FieldFunction = std::function<void(const double* xyz, std::int64_t count, double* values)>;

class SparseGrid
{
public:
  /// A grid with all coefficients zero.
  SparseGrid(int level, const Bounds& bounds = UnitBounds, bool boundary = false,
    std::string valueName = "value");

  /// A grid over coefficients owned elsewhere: `coefficients` must hold Layout::CountPoints values
  /// and stay valid while the returned grid (or a copy) lives.
  SparseGrid(int level, const Bounds& bounds, bool boundary, std::string valueName,
    std::shared_ptr<double> coefficients);

  /// The grid of a set of hats: surpluses[k] belongs to points[k]. The grid stores them in its
  /// own order (Layout), which points() and GetLayout().Point(k) list; a set that is exactly a
  /// regular grid becomes that regular grid. Points need not be hierarchically closed: the
  /// interpolant is the sum of the hats given (see Layout::IsClosed).
  /// @throws std::invalid_argument for no points, a count mismatch, an invalid or repeated point,
  ///         or a surplus that is not finite, naming the point; OutOfMemory before allocating.
  static SparseGrid FromPoints(const std::vector<HierarchicalPoint>& points,
    const std::vector<double>& surpluses, const Bounds& bounds = UnitBounds, bool boundary = false,
    std::string valueName = "value");

  /// A grid of `layout` over coefficients owned elsewhere (GetNumberOfPoints() values).
  SparseGrid(std::shared_ptr<const Layout> layout, const Bounds& bounds, std::string valueName,
    std::shared_ptr<double> coefficients);

  /// Interpolant of f: f is called on chunks of at most `chunk` nodes, in coefficient order, from
  /// the calling thread; hierarchization then uses `threads` threads (0: all).
  static SparseGrid FromFunction(int level, const FieldFunction& f,
    const Bounds& bounds = UnitBounds, bool boundary = false, std::string valueName = "value",
    int threads = 0, std::int64_t chunk = 1 << 16);

  /// Makes this grid the interpolant of f, in place, as FromFunction does.
  void Interpolate(const FieldFunction& f, int threads = 0, std::int64_t chunk = 1 << 16);

  /// Interpolant of nodal values given in coefficient order (as WorldPoints lists the nodes).
  static SparseGrid FromNodalValues(int level, const std::vector<double>& values,
    const Bounds& bounds = UnitBounds, bool boundary = false, std::string valueName = "value",
    int threads = 0);

  const Layout& GetLayout() const { return *this->GridLayout; }
  const std::shared_ptr<const Layout>& GetLayoutPointer() const { return this->GridLayout; }
  bool IsRegular() const { return this->GridLayout->IsRegular(); }
  /// @throws std::logic_error for an adaptive grid.
  int GetLevel() const { return this->GridLayout->GetLevel(); }
  bool HasBoundary() const { return this->GridLayout->HasBoundary(); }
  std::int64_t GetNumberOfPoints() const { return this->GridLayout->GetNumberOfPoints(); }
  const Bounds& GetBounds() const { return this->WorldBounds; }
  const std::string& GetValueName() const { return this->ValueName; }
  void SetValueName(const std::string& name) { this->ValueName = name; }

  double* GetCoefficients() { return this->Coefficients.get(); }
  const double* GetCoefficients() const { return this->Coefficients.get(); }
  const std::shared_ptr<double>& GetCoefficientBuffer() const { return this->Coefficients; }

  /// World coordinates of the nodes of coefficients [begin, end), three per node.
  void WorldPoints(std::int64_t begin, std::int64_t end, double* xyz) const;

  /// Nodal values -> hierarchical surpluses, in place: O(N) by the unidirectional principle for
  /// regular and hierarchically closed grids; for other point sets level sum by level sum, each
  /// surplus the value minus the coarser hats' interpolant at its node.
  void Hierarchize(int threads = 0);
  /// Hierarchical surpluses -> nodal values, in place; the inverse of Hierarchize.
  void Dehierarchize(int threads = 0);
  /// A copy of this grid whose coefficients are the values at its nodes (Dehierarchize).
  SparseGrid NodalGrid(int threads = 0) const;

  /// max_i |alpha_(l,i)| for every subspace, in Layout order.
  std::vector<double> SubspaceMaxAbs(int threads = 0) const;

  /// Bytes held by the coefficients of a grid of this level (for memory checks and reports).
  static double CoefficientBytes(int level, bool boundary);

private:
  /// Huge pages for the coefficients, which evaluation reads at random (AdviseHugePages).
  void AdviseCoefficientPages() const;

  std::shared_ptr<const Layout> GridLayout;
  Bounds WorldBounds;
  std::string ValueName;
  std::shared_ptr<double> Coefficients;
};

} // namespace sparsegrid

#endif
