#include "sgTasmanian.h"

#include "sgFiles.h"
#include "sgMemory.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>

namespace sparsegrid
{

namespace
{
/// Tasmanian's rule numbers in binary files (its table of TypeOneDRule) and names in ASCII ones.
enum class Rule
{
  LocalP = 37,
  LocalPZero = 38,
  SemiLocalP = 39,
  LocalPBoundary = 42
};

const char* RuleName(Rule rule)
{
  switch (rule)
  {
    case Rule::LocalP:
      return "localp";
    case Rule::LocalPZero:
      return "localp-zero";
    case Rule::SemiLocalP:
      return "semi-localp";
    default:
      return "localp-boundary";
  }
}

using Tuple = std::array<std::int64_t, 3>;
constexpr std::int64_t MaxPointNumber = std::int64_t(1) << 30;
constexpr std::int64_t MaxInt = std::numeric_limits<std::int32_t>::max();

/// One of a pair of alternatives: its ASCII word and its binary code.
struct Marker
{
  const char* Word;
  char Code;
};

/// What a file holds that matters for evaluation.
struct TasmanianGrid
{
  Rule GridRule = Rule::LocalP;
  Bounds Domain = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  std::vector<Tuple> Points;
  std::vector<double> Surpluses;
};

/// ASCII fields: whitespace-separated tokens.
class AsciiFields
{
public:
  static constexpr bool Binary = false;
  AsciiFields(const std::string& bytes, const std::string& where)
    : In(bytes, where)
  {
  }
  std::int64_t Int(const std::string& what, std::int64_t lo, std::int64_t hi)
  {
    return this->In.NextInteger(what, lo, hi);
  }
  double Real(const std::string& what) { return this->In.NextReal(what); }
  bool Flag(const std::string& what) { return this->In.NextInteger(what, 0, 1) == 1; }
  std::string Word(const std::string& what) { return this->In.Next(what); }
  /// True for `yes`, false for `no`, an error naming both for anything else.
  bool Choice(const std::string& what, Marker yes, Marker no)
  {
    const std::string word = this->Word(what);
    if (word != yes.Word && word != no.Word)
      throw FormatError(this->Where() + what + " must be '" + yes.Word + "' or '" + no.Word +
        "', got '" + word.substr(0, 40) + "'");
    return word == yes.Word;
  }
  /// Fewest bytes one integer takes ("0 ").
  static constexpr std::size_t IntBytes = 2;
  std::size_t Remaining() const { return this->In.Remaining(); }
  bool AtEnd() { return this->In.AtEnd(); }
  const std::string& Where() const { return this->In.Where(); }

private:
  TokenReader In;
};

/// Binary fields: little-endian int32 and float64, one-byte flags 'y'/'n'.
class BinaryFields
{
public:
  static constexpr bool Binary = true;
  BinaryFields(const std::string& bytes, std::string where)
    : Bytes(bytes)
    , Location(std::move(where))
  {
  }
  std::int64_t Int(const std::string& what, std::int64_t lo, std::int64_t hi)
  {
    std::int32_t value;
    this->Take(&value, sizeof(value), what);
    if (value < lo || value > hi)
    {
      throw FormatError(this->Location + what + " is " + std::to_string(value) + ", outside [" +
        std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return value;
  }
  double Real(const std::string& what)
  {
    double value;
    this->Take(&value, sizeof(value), what);
    return value;
  }
  char Char(const std::string& what)
  {
    char value;
    this->Take(&value, 1, what);
    return value;
  }
  /// True for `yes`, false for `no`, an error naming both for anything else.
  bool Choice(const std::string& what, Marker yes, Marker no)
  {
    const char code = this->Char(what);
    if (code != yes.Code && code != no.Code)
    {
      throw FormatError(this->Location + what + " must be '" + yes.Code + "' or '" + no.Code +
        "', got byte " + std::to_string(static_cast<unsigned char>(code)));
    }
    return code == yes.Code;
  }
  bool Flag(const std::string& what) { return this->Choice(what, { "", 'y' }, { "", 'n' }); }
  static constexpr std::size_t IntBytes = 4;
  std::size_t Remaining() const { return this->Bytes.size() - this->Position; }
  bool AtEnd() const { return this->Position == this->Bytes.size(); }
  const std::string& Where() const { return this->Location; }

private:
  void Take(void* out, std::size_t bytes, const std::string& what)
  {
    if (this->Remaining() < bytes)
    {
      throw FormatError(this->Location + "truncated: the file ended before " + what);
    }
    std::memcpy(out, this->Bytes.data() + this->Position, bytes);
    this->Position += bytes;
  }

  const std::string& Bytes;
  std::string Location;
  std::size_t Position = 0;
};

/// A count of items of `bytesEach` that must fit in the rest of the file.
template <class Fields>
std::int64_t Count(Fields& in, const std::string& what, std::size_t bytesEach)
{
  const std::int64_t count = in.Int(what, 0, MaxInt);
  if (static_cast<std::uint64_t>(count) * bytesEach > in.Remaining())
  {
    throw FormatError(in.Where() + "truncated: " + what + " is " + std::to_string(count) +
      " but only " + std::to_string(in.Remaining()) + " bytes are left");
  }
  return count;
}

template <class Fields>
void SkipInts(Fields& in, std::int64_t count, const std::string& what)
{
  if (static_cast<std::uint64_t>(count) * Fields::IntBytes > in.Remaining())
  {
    throw FormatError(in.Where() + "truncated: the file ended before " + what);
  }
  for (std::int64_t k = 0; k < count; ++k)
    in.Int(what, std::numeric_limits<std::int32_t>::min(), MaxInt);
}

/// A multi-index set: dimension, count, count tuples in strictly increasing lexicographic order.
template <class Fields>
std::vector<Tuple> ReadIndexSet(Fields& in, const std::string& what)
{
  in.Int("the dimension of the " + what, 3, 3);
  const std::int64_t count = Count(in, "the number of " + what, 3 * Fields::IntBytes);
  std::vector<Tuple> set(static_cast<std::size_t>(count));
  const std::string number = "a point number of the " + what;
  for (std::int64_t k = 0; k < count; ++k)
  {
    for (int d = 0; d < 3; ++d)
      set[k][d] = in.Int(number, 0, MaxPointNumber);
    if (k > 0 && !(set[k - 1] < set[k]))
    {
      throw FormatError(in.Where() + "the " + what + " " + std::to_string(k - 1) + " and " +
        std::to_string(k) + " repeat or are not in Tasmanian's sorted order");
    }
  }
  return set;
}

template <class Fields>
Rule ReadRule(Fields& in)
{
  std::string name;
  if constexpr (Fields::Binary)
  {
    const std::int64_t id = in.Int("the rule", 0, MaxInt);
    for (Rule rule : { Rule::LocalP, Rule::LocalPZero, Rule::SemiLocalP, Rule::LocalPBoundary })
      if (id == static_cast<int>(rule))
        name = RuleName(rule);
    if (name.empty())
      throw FormatError(
        in.Where() + "rule number " + std::to_string(id) + " is not a local polynomial rule");
  }
  else
  {
    name = in.Word("the rule");
  }
  for (Rule rule : { Rule::LocalP, Rule::LocalPZero, Rule::LocalPBoundary })
    if (name == RuleName(rule))
      return rule;
  throw FormatError(in.Where() + "rule '" + name.substr(0, 40) +
    "' is not supported: only localp, localp-zero and localp-boundary grids can be read");
}

std::string OrderName(std::int64_t order)
{
  return order == 0 ? "0 (piecewise constant)"
    : order == -1   ? "-1 (the highest the hierarchy allows)"
                    : std::to_string(order);
}

/// d, outputs, order, top level and rule, checked.
template <class Fields>
Rule ReadShape(Fields& in)
{
  const std::string& where = in.Where();
  const std::int64_t dimensions = in.Int("the number of dimensions", 0, MaxInt);
  if (dimensions != 3)
    throw FormatError(where + "the grid has " + std::to_string(dimensions) +
      " dimensions: only 3-dimensional grids can be read");
  const std::int64_t outputs = in.Int("the number of outputs", 0, MaxInt);
  if (outputs != 1)
    throw FormatError(where + "the grid has " + std::to_string(outputs) +
      " outputs: only grids with one output can be read");
  const std::int64_t order = in.Int("the order", -1, MaxInt);
  if (order != 1)
    throw FormatError(where + "local polynomials of order " + OrderName(order) +
      " are not supported: only order 1 (piecewise linear)");
  in.Int("the top level", 0, MaxInt);
  return ReadRule(in);
}

/// The tree Tasmanian walks to evaluate: roots, then child lists in CSR form.
template <class Fields>
void SkipTree(Fields& in, std::int64_t points)
{
  const std::int64_t roots = Count(in, "the number of roots", Fields::IntBytes);
  if (roots == 0)
    return;
  SkipInts(in, roots, "the roots");
  SkipInts(in, points, "the child offsets");
  const std::int64_t children = in.Int("the number of children", 0, MaxInt); // the last offset
  SkipInts(in, std::max<std::int64_t>(children, 1), "the children");
}

template <class Fields>
Bounds ReadDomain(Fields& in)
{
  Bounds domain = { -1.0, 1.0, -1.0, 1.0, -1.0, 1.0 };
  const bool custom = in.Choice("the domain", { "custom", 'y' }, { "canonical", 'n' });
  if (custom)
  {
    for (int k = 0; k < 6; ++k)
    {
      // ASCII lists (a, b) per dimension, binary all a then all b.
      const int d = Fields::Binary ? k % 3 : k / 2;
      const int side = Fields::Binary ? k / 3 : k % 2;
      domain[2 * d + side] = in.Real("the domain transform");
    }
  }
  try
  {
    CheckBounds(domain);
  }
  catch (const std::invalid_argument& error)
  {
    throw FormatError(in.Where() + "invalid domain transform: " + error.what());
  }
  return domain;
}

/// Conformal map, level limits and construction state.
template <class Fields>
void ReadTrailer(Fields& in)
{
  if (in.Choice("the conformal map", { "asinconformal", 'a' }, { "nonconformal", 'n' }))
    throw FormatError(in.Where() +
      "the grid has an asin conformal map (setConformalTransformASIN), "
      "which is not supported");
  if (in.Choice("the level limits", { "limited", 'y' }, { "unlimited", 'n' }))
    for (int d = 0; d < 3; ++d) // they only restrict Tasmanian's own later refinement
      in.Int("a level limit", -1, MaxInt);
  if (in.Choice("the construction state", { "constructing", 'c' }, { "static", 's' }))
    throw FormatError(in.Where() +
      "the grid is in dynamic construction (beginConstruction): call "
      "finishConstruction() before writing it");
}

template <class Fields>
TasmanianGrid ReadBody(Fields& in)
{
  const std::string& where = in.Where();
  TasmanianGrid grid;
  grid.GridRule = ReadShape(in);
  if (in.Flag("the points flag"))
    grid.Points = ReadIndexSet(in, "points");
  std::vector<Tuple> needed;
  bool hasSurpluses = false;
  auto readSurpluses = [&]
  {
    hasSurpluses = in.Flag("the surpluses flag");
    if (hasSurpluses)
    {
      if (static_cast<std::uint64_t>(grid.Points.size()) * (Fields::Binary ? 8 : 2) >
        in.Remaining())
        throw FormatError(where + "truncated: the file ended before the surpluses");
      grid.Surpluses.resize(grid.Points.size());
      const std::string surplus = "a surplus";
      for (std::size_t k = 0; k < grid.Points.size(); ++k)
        grid.Surpluses[k] = in.Real(surplus);
    }
  };
  auto readNeeded = [&]
  {
    if (in.Flag("the needed points flag"))
      needed = ReadIndexSet(in, "needed points");
  };
  if constexpr (Fields::Binary)
  {
    readNeeded();
    readSurpluses();
  }
  else
  {
    readSurpluses();
    readNeeded();
  }
  if (grid.Points.empty())
    throw FormatError(where +
      "no values are loaded (only the points Tasmanian needs): call "
      "loadNeededPoints() before writing the grid");
  if (!hasSurpluses)
    throw FormatError(where + "the grid has points but no surpluses");
  if (in.Flag("the parents flag"))
  {
    const int perPoint = (grid.GridRule == Rule::LocalPBoundary ? 2 : 1) * 3;
    SkipInts(in, perPoint * static_cast<std::int64_t>(grid.Points.size()), "the parents");
  }
  SkipTree(in, static_cast<std::int64_t>(grid.Points.size()));
  in.Int("the number of outputs of the values", 1, 1);
  const std::int64_t values = Count(in, "the number of values", 1);
  const std::string value = "a value";
  if (in.Flag("the values flag"))
    for (std::int64_t k = 0; k < values; ++k)
      in.Real(value);
  grid.Domain = ReadDomain(in);
  ReadTrailer(in);
  return grid;
}

TasmanianGrid ReadAscii(const std::string& bytes, const std::string& where)
{
  AsciiFields in(bytes, where);
  const char* header[] = { "TASMANIAN", "SG" };
  for (const char* word : header)
    if (in.Word("the header") != word)
      throw FormatError(where + "not a Tasmanian file (it must start with 'TASMANIAN SG')");
  in.Word("the version");
  for (const char* word : { "WARNING:", "do", "not", "edit", "this", "manually" })
    if (in.Word("the header") != word)
      throw FormatError(
        where + "the header lacks Tasmanian's 'WARNING: do not edit this manually'");
  const std::string type = in.Word("the grid type");
  if (type != "localpolynomial")
    throw FormatError(where + "a Tasmanian '" + type.substr(0, 40) +
      "' grid: only local polynomial grids can be read");
  TasmanianGrid grid = ReadBody(in);
  for (const char* word : { "TASMANIAN", "SG", "end" })
    if (in.Word("the end mark") != word)
      throw FormatError(where + "the file does not end with 'TASMANIAN SG end'");
  if (!in.AtEnd())
    throw FormatError(where + "unexpected text after 'TASMANIAN SG end'");
  return grid;
}

TasmanianGrid ReadBinary(const std::string& bytes, const std::string& where)
{
  BinaryFields in(bytes, where);
  char magic[4];
  for (char& c : magic)
    c = in.Char("the header");
  if (std::memcmp(magic, "TSG", 3) != 0)
    throw FormatError(where + "not a Tasmanian binary file (it must start with 'TSG')");
  if (magic[3] != '5')
    throw FormatError(where + "Tasmanian binary format version '" + std::string(1, magic[3]) +
      "' is not supported (only 5)");
  const char type = in.Char("the grid type");
  if (type != 'p')
  {
    const std::string names = "gglobal ssequence wwavelet ffourier eempty";
    const std::size_t at = names.find(type);
    throw FormatError(where + "a Tasmanian " +
      (at == std::string::npos ? "unknown" : names.substr(at + 1, names.find(' ', at) - at - 1)) +
      " grid: only local polynomial grids can be read");
  }
  TasmanianGrid grid = ReadBody(in);
  if (in.Char("the end mark") != 'e' || !in.AtEnd())
    throw FormatError(where + "the file does not end with Tasmanian's end mark");
  return grid;
}

int Log2(std::int64_t n)
{
  int bits = 0;
  while (n >>= 1)
    ++bits;
  return bits;
}

/// Our hats (level, index, weight) whose sum is Tasmanian's 1D function number j of `rule`.
int OurHats(Rule rule, std::int64_t j, int levels[2], std::int64_t indices[2], double weights[2])
{
  weights[0] = 1.0;
  if (rule == Rule::LocalPZero)
  {
    levels[0] = Log2(j + 1) + 1;
    indices[0] = 2 * j + 3 - (std::int64_t(1) << levels[0]);
    return 1;
  }
  if (j >= 3)
  {
    levels[0] = Log2(j - 1) + 1;
    indices[0] = 2 * j - 1 - (std::int64_t(1) << levels[0]);
    return 1;
  }
  if (rule == Rule::LocalPBoundary)
  {
    levels[0] = j == 2 ? 1 : 0;
    indices[0] = j == 2 ? 1 : j;
    return 1;
  }
  // localp: 1 = (1 - x) + x; the half hats are (1 - x) or x minus half the level-1 hat.
  levels[0] = 0;
  indices[0] = j == 2 ? 1 : 0;
  levels[1] = j == 0 ? 0 : 1;
  indices[1] = 1;
  weights[1] = j == 0 ? 1.0 : -0.5;
  return 2;
}

std::string Describe(const Tuple& t)
{
  return "(" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) +
    ")";
}

/// The grid's surpluses on our hats, summed where several of Tasmanian's functions share one.
void ToOurHats(const TasmanianGrid& grid, const std::string& where,
  std::vector<HierarchicalPoint>& points, std::vector<double>& surpluses)
{
  points.reserve(grid.Points.size());
  surpluses.reserve(grid.Points.size());
  for (std::size_t k = 0; k < grid.Points.size(); ++k)
  {
    if (!std::isfinite(grid.Surpluses[k]))
      throw FormatError(where + "the surplus of point " + std::to_string(k) + ' ' +
        Describe(grid.Points[k]) + " is " + (std::isnan(grid.Surpluses[k]) ? "NaN" : "infinite"));
    int levels[3][2];
    std::int64_t indices[3][2];
    double weights[3][2];
    int terms[3];
    for (int d = 0; d < 3; ++d)
      terms[d] = OurHats(grid.GridRule, grid.Points[k][d], levels[d], indices[d], weights[d]);
    for (int a = 0; a < terms[0]; ++a)
      for (int b = 0; b < terms[1]; ++b)
        for (int c = 0; c < terms[2]; ++c)
        {
          points.push_back({ { levels[0][a], levels[1][b], levels[2][c] },
            { indices[0][a], indices[1][b], indices[2][c] } });
          surpluses.push_back(grid.Surpluses[k] * weights[0][a] * weights[1][b] * weights[2][c]);
        }
  }
  if (grid.GridRule != Rule::LocalP)
    return;
  // Merge equal hats, summing in file order (a stable sort keeps it).
  auto key = [&](std::size_t k) { return std::make_pair(points[k].Level, points[k].Index); };
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(
    order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<HierarchicalPoint> merged;
  std::vector<double> sums;
  for (std::size_t n = 0; n < order.size(); ++n)
  {
    if (n == 0 || key(order[n]) != key(order[n - 1]))
    {
      merged.push_back(points[order[n]]);
      sums.push_back(0.0);
    }
    sums.back() += surpluses[order[n]];
  }
  points.swap(merged);
  surpluses.swap(sums);
}
} // namespace

//------------------------------------------------------------------------------
bool LooksLikeTasmanian(const std::string& bytes)
{
  return bytes.compare(0, 3, "TSG") == 0 || bytes.compare(0, 12, "TASMANIAN SG") == 0;
}

//------------------------------------------------------------------------------
SparseGrid FromTasmanian(
  const std::string& bytes, const std::string& valueName, const std::string& where)
{
  const TasmanianGrid grid =
    bytes.compare(0, 3, "TSG") == 0 ? ReadBinary(bytes, where) : ReadAscii(bytes, where);
  std::vector<HierarchicalPoint> points;
  std::vector<double> surpluses;
  ToOurHats(grid, where, points, surpluses);
  const bool boundary = grid.GridRule != Rule::LocalPZero;
  return PointGrid(points, surpluses, grid.Domain, boundary, valueName, where);
}

//------------------------------------------------------------------------------
SparseGrid ReadTasmanian(const std::string& path, const std::string& valueName)
{
  return FromTasmanian(ReadWholeFile(path), valueName, "'" + path + "': ");
}

namespace
{
/// Tasmanian's number of our 1D hat (l, i) in the rule that has our hats.
std::int64_t TasmanianNumber(bool boundary, int l, std::int64_t i)
{
  if (!boundary)
    return (i - 3 + (std::int64_t(1) << l)) / 2;
  if (l <= 1)
    return l == 0 ? i : 2;
  return (i + 1 + (std::int64_t(1) << l)) / 2;
}

/// Moves `p` to a hat whose support holds its own, one level up along the last refined axis (the
/// tree Tasmanian walks needs nested supports); false for a root.
bool TreeParent(bool boundary, HierarchicalPoint& p)
{
  for (int d = 2; d >= 0; --d)
  {
    if (p.Level[d] == (boundary ? 0 : 1))
      continue;
    if (p.Level[d] == 1)
    {
      p.Level[d] = 0; // the level-1 hat lies under the boundary hat 1 - x
      p.Index[d] = 0;
      return true;
    }
    std::int64_t parent = (p.Index[d] - 1) / 2;
    parent += parent % 2 == 0 ? 1 : 0;
    p.Level[d] -= 1;
    p.Index[d] = parent;
    return true;
  }
  return false;
}

/// Everything a Tasmanian file of `grid` holds, in Tasmanian's point order.
struct TasmanianFile
{
  Rule GridRule;
  int TopLevel = 0;
  std::vector<Tuple> Points;
  std::vector<double> Surpluses, Values;
  std::vector<std::int64_t> Roots, ChildOffsets, Children;
};

TasmanianFile Prepare(const SparseGrid& grid)
{
  const Layout& layout = grid.GetLayout();
  const bool boundary = grid.HasBoundary();
  const std::int64_t count = layout.GetNumberOfPoints();
  TasmanianFile file;
  file.GridRule = boundary ? Rule::LocalPBoundary : Rule::LocalPZero;
  std::vector<Tuple> numbers(static_cast<std::size_t>(count));
  ForEachPoint(layout,
    [&](std::int64_t k, const HierarchicalPoint& p)
    {
      int level = 0;
      for (int d = 0; d < 3; ++d)
      {
        numbers[k][d] = TasmanianNumber(boundary, p.Level[d], p.Index[d]);
        level += boundary ? p.Level[d] : p.Level[d] - 1;
      }
      file.TopLevel = std::max(file.TopLevel, level);
    });
  std::vector<std::int64_t> order(static_cast<std::size_t>(count)), position(order.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
    [&](std::int64_t a, std::int64_t b) { return numbers[a] < numbers[b]; });
  for (std::int64_t n = 0; n < count; ++n)
    position[order[n]] = n;

  const SparseGrid nodal = grid.NodalGrid();
  std::vector<std::int64_t> parent(order.size(), -1), children(order.size() + 1, 0);
  ForEachPoint(layout,
    [&](std::int64_t k, const HierarchicalPoint& p)
    {
      HierarchicalPoint up = p;
      if (TreeParent(boundary, up))
      {
        const std::int64_t above = layout.Find(up);
        if (above < 0)
        {
          throw std::invalid_argument("Tasmanian's grids are trees, and point " +
            std::to_string(k) + ' ' + DescribePoint(p) + " lacks its parent " + DescribePoint(up));
        }
        parent[position[k]] = position[above];
        ++children[parent[position[k]] + 1];
      }
    });
  for (std::int64_t n = 0; n < count; ++n)
  {
    file.Points.push_back(numbers[order[n]]);
    file.Surpluses.push_back(grid.GetCoefficients()[order[n]]);
    file.Values.push_back(nodal.GetCoefficients()[order[n]]);
    if (parent[n] < 0)
      file.Roots.push_back(n);
  }
  std::partial_sum(children.begin(), children.end(), children.begin());
  file.ChildOffsets = children;
  file.Children.assign(std::max<std::int64_t>(children.back(), 1), 0);
  for (std::int64_t n = 0; n < count; ++n) // children in increasing order, as Tasmanian lists them
    if (parent[n] >= 0)
      file.Children[children[parent[n]]++] = n;
  return file;
}

void AppendLine(std::string& text, const std::vector<std::int64_t>& numbers)
{
  for (std::size_t k = 0; k < numbers.size(); ++k)
    text += (k ? " " : "") + std::to_string(numbers[k]);
  text += '\n';
}

std::string AsciiText(const TasmanianFile& file, const Bounds& domain)
{
  std::string text = "TASMANIAN SG 8.0\nWARNING: do not edit this manually\nlocalpolynomial\n";
  text += "3 1 1 " + std::to_string(file.TopLevel) + "\n" + RuleName(file.GridRule) + "\n";
  text += "1 3 " + std::to_string(file.Points.size());
  for (const Tuple& t : file.Points)
    text += ' ' + std::to_string(t[0]) + ' ' + std::to_string(t[1]) + ' ' + std::to_string(t[2]);
  text += "\n1";
  for (double s : file.Surpluses)
    text += ' ' + ExactReal(s);
  text += "\n0\n0\n" + std::to_string(file.Roots.size()) + ' ';
  AppendLine(text, file.Roots);
  AppendLine(text, file.ChildOffsets);
  AppendLine(text, file.Children);
  text += "1 " + std::to_string(file.Values.size()) + " 1";
  for (double v : file.Values)
    text += ' ' + ExactReal(v);
  text += "\ncustom\n";
  for (int d = 0; d < 3; ++d)
    text += ExactReal(domain[2 * d]) + ' ' + ExactReal(domain[2 * d + 1]) + '\n';
  return text + "nonconformal\nunlimited\nstatic\nTASMANIAN SG end\n";
}

template <typename T>
void Put(std::string& bytes, T value)
{
  bytes.append(reinterpret_cast<const char*>(&value), sizeof(value));
}

void PutInts(std::string& bytes, const std::vector<std::int64_t>& numbers)
{
  for (std::int64_t n : numbers)
    Put<std::int32_t>(bytes, static_cast<std::int32_t>(n));
}

std::string BinaryBytes(const TasmanianFile& file, const Bounds& domain)
{
  std::string bytes = "TSG5p";
  for (int n : { 3, 1, 1, file.TopLevel, static_cast<int>(file.GridRule) })
    Put<std::int32_t>(bytes, n);
  bytes += 'y';
  Put<std::int32_t>(bytes, 3);
  Put<std::int32_t>(bytes, static_cast<std::int32_t>(file.Points.size()));
  for (const Tuple& t : file.Points)
    for (int d = 0; d < 3; ++d)
      Put<std::int32_t>(bytes, static_cast<std::int32_t>(t[d]));
  bytes += "ny"; // no needed points; surpluses
  for (double s : file.Surpluses)
    Put(bytes, s);
  bytes += 'n'; // no parents
  Put<std::int32_t>(bytes, static_cast<std::int32_t>(file.Roots.size()));
  PutInts(bytes, file.Roots);
  PutInts(bytes, file.ChildOffsets);
  PutInts(bytes, file.Children);
  Put<std::int32_t>(bytes, 1);
  Put<std::int32_t>(bytes, static_cast<std::int32_t>(file.Values.size()));
  bytes += 'y';
  for (double v : file.Values)
    Put(bytes, v);
  bytes += 'y';
  for (int side = 0; side < 2; ++side)
    for (int d = 0; d < 3; ++d)
      Put(bytes, domain[2 * d + side]);
  return bytes + "nnse"; // no conformal map, no level limits, static, end
}
} // namespace

//------------------------------------------------------------------------------
std::string TasmanianBytes(const SparseGrid& grid, bool binary)
{
  if (grid.GetNumberOfPoints() > MaxInt)
  {
    throw std::invalid_argument("a grid of " + std::to_string(grid.GetNumberOfPoints()) +
      " points is too large for Tasmanian's 32-bit point numbers");
  }
  // Tuples, orders, tree, surpluses, values and their text: about 150 (binary) or 250 bytes a
  // point.
  RequireMemory((binary ? 150.0 : 250.0) * static_cast<double>(grid.GetNumberOfPoints()),
    "a Tasmanian file of " + std::to_string(grid.GetNumberOfPoints()) + " points");
  const TasmanianFile file = Prepare(grid);
  return binary ? BinaryBytes(file, grid.GetBounds()) : AsciiText(file, grid.GetBounds());
}

//------------------------------------------------------------------------------
void WriteTasmanian(const SparseGrid& grid, const std::string& path, bool binary)
{
  AtomicFile file(path);
  file.Write(TasmanianBytes(grid, binary));
  file.Commit();
}

} // namespace sparsegrid
