#include "sgSGpp.h"

#include "sgFiles.h"
#include "sgMemory.h"

#include <limits>

namespace sparsegrid
{

namespace
{
constexpr int NewestVersion = 9;
constexpr std::int64_t MaxIndex = std::numeric_limits<std::uint32_t>::max();

/// The bounding box (version >= 3) or the unit cube (versions 1 and 2).
Bounds ParseBoundingBox(TokenReader& in, int version)
{
  Bounds bounds = UnitBounds;
  if (version >= 5)
  {
    const std::int64_t stretching = in.NextInteger("the stretching flag", 0, 2);
    if (stretching != 0)
    {
      throw FormatError(in.Where() + "the grid is stretched (" +
        (stretching == 1 ? "analytic" : "discrete") +
        " stretching), which is not supported: only bounding boxes are");
    }
  }
  if (version >= 3)
  {
    for (int d = 0; d < 3; ++d)
    {
      const std::string axis = std::string(1, "xyz"[d]);
      bounds[2 * d] = in.NextReal("the bounding box's lower " + axis);
      bounds[2 * d + 1] = in.NextReal("the bounding box's upper " + axis);
      in.NextInteger("the Dirichlet flag of the lower " + axis, 0, 1);
      in.NextInteger("the Dirichlet flag of the upper " + axis, 0, 1);
    }
  }
  try
  {
    CheckBounds(bounds);
  }
  catch (const std::invalid_argument& error)
  {
    throw FormatError(in.Where() + "invalid bounding box: " + error.what());
  }
  return bounds;
}

HierarchicalPoint ParsePoint(TokenReader& in, int version)
{
  static const std::string dimension = "the dimension", level = "a level", index = "an index",
                           leaf = "the leaf flag", distribution = "the point distribution";
  in.NextInteger(dimension, 3, 3);
  HierarchicalPoint point;
  for (int d = 0; d < 3; ++d)
  {
    point.Level[d] = static_cast<int>(in.NextInteger(level, 0, MaxIndex));
    point.Index[d] = in.NextInteger(index, 0, MaxIndex);
  }
  if (version >= 2 && version != 4)
  {
    in.NextInteger(leaf, 0, 1);
  }
  if (version >= 6 && version <= 8)
  {
    in.Next(distribution);
  }
  return point;
}

/// SG++'s leaf flag: no child of the hat along any dimension is in the grid. The boundary hats'
/// child is the level-1 hat; a hat of level l >= 1 has two, of level l + 1.
bool IsLeaf(const Layout& layout, const HierarchicalPoint& p)
{
  for (int d = 0; d < 3; ++d)
  {
    HierarchicalPoint child = p;
    child.Level[d] = p.Level[d] + 1;
    const std::int64_t first = p.Level[d] == 0 ? 1 : 2 * p.Index[d] - 1;
    const std::int64_t last = p.Level[d] == 0 ? 1 : 2 * p.Index[d] + 1;
    for (child.Index[d] = first; child.Index[d] <= last; child.Index[d] += 2)
    {
      if (child.Level[d] <= MaxLevel && layout.Find(child) >= 0)
        return false;
    }
  }
  return true;
}
} // namespace

//------------------------------------------------------------------------------
SGppGrid ParseSGppGrid(const std::string& text, const std::string& where)
{
  TokenReader in(text, where);
  const std::string type = in.Next("the grid type");
  SGppGrid grid;
  if (type == "linearBoundary")
  {
    grid.Boundary = true;
  }
  else if (type != "linear")
  {
    throw FormatError(where + "SG++ grid type '" + type.substr(0, 40) +
      "' is not supported: only 'linear' and 'linearBoundary' grids can be read");
  }
  const int version = static_cast<int>(in.NextInteger("the storage version", 1, 1 << 30));
  if (version > NewestVersion)
  {
    throw FormatError(where + "storage version " + std::to_string(version) +
      " is newer than the newest this reader knows (" + std::to_string(NewestVersion) + ")");
  }
  const std::int64_t dimension = in.NextInteger("the dimension", 0, 1 << 30);
  if (dimension != 3)
  {
    throw FormatError(where + "the grid has dimension " + std::to_string(dimension) +
      ": only 3-dimensional grids can be read");
  }
  const std::int64_t count = in.NextInteger("the point count", 1, std::int64_t(1) << 40);
  // Every point takes at least 13 bytes of text ("3 1 1 1 1 1 1 "): more is a truncated file.
  if (count > static_cast<std::int64_t>(in.Remaining() / 13))
  {
    throw FormatError(where + "truncated: " + std::to_string(count) + " points cannot fit in the " +
      std::to_string(in.Remaining()) + " bytes left");
  }
  grid.WorldBounds = ParseBoundingBox(in, version);
  grid.Points.reserve(static_cast<std::size_t>(count));
  for (std::int64_t k = 0; k < count; ++k)
  {
    try
    {
      grid.Points.push_back(ParsePoint(in, version));
    }
    catch (const FormatError& error)
    {
      throw FormatError(error.what() + (" (point " + std::to_string(k) + ")"));
    }
  }
  if (grid.Boundary)
  {
    in.NextInteger("the boundary level", 0, 1 << 30);
  }
  if (!in.AtEnd())
  {
    throw FormatError(where + "unexpected text after the last point: '" +
      in.Next("trailing text").substr(0, 40) + "'");
  }
  return grid;
}

//------------------------------------------------------------------------------
std::vector<double> ParseSGppSurpluses(const std::string& text, const std::string& where)
{
  // "[a, b, c]" becomes "a b c"; a bracket anywhere else is an error below.
  std::string plain = text;
  const std::size_t open = plain.find_first_not_of(" \t\r\n");
  const bool bracketed = open != std::string::npos && plain[open] == '[';
  if (bracketed)
  {
    const std::size_t close = plain.find_last_not_of(" \t\r\n");
    if (plain[close] != ']')
    {
      throw FormatError(where + "truncated: the surplus vector does not end with ']'");
    }
    plain[open] = plain[close] = ' ';
    for (char& c : plain)
      c = c == ',' ? ' ' : c;
  }
  TokenReader in(plain, where);
  std::vector<double> surpluses;
  const std::string surplus = "a surplus";
  while (!in.AtEnd())
  {
    try
    {
      surpluses.push_back(in.NextReal(surplus));
    }
    catch (const FormatError& error)
    {
      throw FormatError(error.what() + (" (surplus " + std::to_string(surpluses.size()) + ")"));
    }
  }
  if (surpluses.empty())
  {
    throw FormatError(where + "holds no surpluses");
  }
  return surpluses;
}

//------------------------------------------------------------------------------
SparseGrid FromSGpp(const std::string& gridText, const std::vector<double>& surpluses,
  const std::string& valueName, const std::string& where)
{
  const SGppGrid grid = ParseSGppGrid(gridText, where);
  if (surpluses.size() != grid.Points.size())
  {
    throw FormatError(where + "the grid has " + std::to_string(grid.Points.size()) +
      " points but there are " + std::to_string(surpluses.size()) + " surpluses");
  }
  return PointGrid(grid.Points, surpluses, grid.WorldBounds, grid.Boundary, valueName, where);
}

//------------------------------------------------------------------------------
SparseGrid ReadSGpp(
  const std::string& gridPath, const std::string& surplusPath, const std::string& valueName)
{
  const std::string gridText = ReadWholeFile(gridPath);
  const std::vector<double> surpluses =
    ParseSGppSurpluses(ReadWholeFile(surplusPath), "'" + surplusPath + "': ");
  return FromSGpp(gridText, surpluses, valueName, "'" + gridPath + "': ");
}

//------------------------------------------------------------------------------
std::string SGppGridText(const SparseGrid& grid)
{
  const Layout& layout = grid.GetLayout();
  std::string text = grid.HasBoundary() ? "linearBoundary\n" : "linear\n";
  text +=
    std::to_string(NewestVersion) + " 3 " + std::to_string(layout.GetNumberOfPoints()) + "\n0\n";
  for (int d = 0; d < 3; ++d)
  {
    text +=
      ExactReal(grid.GetBounds()[2 * d]) + ' ' + ExactReal(grid.GetBounds()[2 * d + 1]) + " 0 0 ";
  }
  text += '\n';
  ForEachPoint(layout,
    [&](std::int64_t, const HierarchicalPoint& p)
    {
      text += "3\n";
      for (int d = 0; d < 3; ++d)
      {
        text += std::to_string(p.Level[d]) + ' ' + std::to_string(p.Index[d]) + ' ';
      }
      text += IsLeaf(layout, p) ? "\n1\n" : "\n0\n";
    });
  if (grid.HasBoundary())
  {
    text += "1\n";
  }
  return text;
}

//------------------------------------------------------------------------------
std::string SGppSurplusText(const SparseGrid& grid)
{
  const double* alpha = grid.GetCoefficients();
  const std::int64_t count = grid.GetNumberOfPoints();
  std::string text = "[";
  for (std::int64_t k = 0; k < count; ++k)
  {
    text += (k ? ", " : "") + ExactReal(alpha[k]);
  }
  return text + "]";
}

//------------------------------------------------------------------------------
std::string DefaultSurplusPath(const std::string& gridPath)
{
  std::string path = gridPath;
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
  {
    path.erase(dot);
  }
  return path + ".alpha";
}

//------------------------------------------------------------------------------
void WriteSGpp(const SparseGrid& grid, const std::string& gridPath, const std::string& surplusPath)
{
  // Both texts are built in memory: about 60 bytes a point.
  RequireMemory(60.0 * static_cast<double>(grid.GetNumberOfPoints()),
    "the SG++ files of " + std::to_string(grid.GetNumberOfPoints()) + " points");
  AtomicFile gridFile(gridPath);
  gridFile.Write(SGppGridText(grid));
  AtomicFile surplusFile(surplusPath);
  surplusFile.Write(SGppSurplusText(grid));
  gridFile.Commit();
  surplusFile.Commit();
}

} // namespace sparsegrid
