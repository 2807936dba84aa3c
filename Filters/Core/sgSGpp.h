/**
 * @file sgSGpp.h
 * @brief SG++ 3.x grids: its grid serialization (Grid::serialize) and surplus vectors, both ways.
 *
 * SG++'s `linear` grid has exactly the hats of sgLayout.h without boundary, `linearBoundary` the
 * hats with boundary (level 0 index 0 and 1 are 1 - x and x), so its (level, index) pairs are ours
 * and its surpluses are our coefficients. A grid file is what `Grid::serialize()` writes:
 *
 *   <type>                       linear | linearBoundary (any other type is refused)
 *   <version> <dim> <count>      storage version 1..9, dim must be 3
 *   <stretching>                 version >= 5: 0 = bounding box (1, 2 = stretching, refused)
 *   <lo hi dirichletLo dirichletHi> x dim   version >= 3: the bounding box
 *   count x { <dim> <l_1 i_1 ... l_d i_d> [<leaf>] [<distribution>] }
 *                                leaf from version 2 (not 4); distribution in versions 6..8
 *   <boundary level>             linearBoundary only
 *
 * A surplus file is what `DataVector::toFile` writes, "[a, b, ...]", or plain numbers separated by
 * white space (numpy.savetxt), in the order of the grid's points. Any grid, regular or adaptive,
 * loads as its embedding (sgEmbedding.h).
 */
#ifndef sgSGpp_h
#define sgSGpp_h

#include "sgEmbedding.h"

#include <string>
#include <vector>

namespace sparsegrid
{

/// The points of an SG++ grid in the order of its storage.
struct SGppGrid
{
  bool Boundary = false;
  Bounds WorldBounds = UnitBounds;
  std::vector<HierarchicalPoint> Points;
};

/// Parses `Grid::serialize()` text; `where` starts every message.
/// @throws FormatError naming the defect (unsupported type, dimension, stretching, a bad token).
SGppGrid ParseSGppGrid(const std::string& text, const std::string& where);

/// Parses a surplus vector. @throws FormatError naming the defect.
std::vector<double> ParseSGppSurpluses(const std::string& text, const std::string& where);

/// An SG++ grid with these surpluses (in the grid's point order): an adaptive grid of its points,
/// or the regular grid they make up.
SparseGrid FromSGpp(const std::string& gridText, const std::vector<double>& surpluses,
  const std::string& valueName, const std::string& where);

/// Reads a grid file and its surplus file. @throws FormatError, std::runtime_error (unreadable
/// file, naming it), OutOfMemory.
SparseGrid ReadSGpp(const std::string& gridPath, const std::string& surplusPath,
  const std::string& valueName = "value");

/// `grid` as SG++ serializes a grid of these points (version 9, boundary level 1), and its
/// surpluses as `DataVector::toString` writes them, exact to the last bit.
std::string SGppGridText(const SparseGrid& grid);
std::string SGppSurplusText(const SparseGrid& grid);

/// The surplus file that goes with a grid file: its path with the extension replaced by ".alpha".
std::string DefaultSurplusPath(const std::string& gridPath);

/// Writes both files, each atomically (sgFiles.h).
void WriteSGpp(const SparseGrid& grid, const std::string& gridPath, const std::string& surplusPath);

} // namespace sparsegrid

#endif
