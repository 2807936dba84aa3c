// The SG++ and Tasmanian file formats and the embedding of point lists, without the libraries:
// the Python tests compare with SG++ and Tasmanian themselves.
#include "sgEmbedding.h"
#include "sgEvaluator.h"
#include "sgMemory.h"
#include "sgSGpp.h"
#include "sgTasmanian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>

using namespace sparsegrid;

namespace
{
SparseGrid Sample(int level, bool boundary)
{
  return SparseGrid::FromFunction(
    level,
    [](const double* xyz, std::int64_t count, double* values)
    {
      for (std::int64_t k = 0; k < count; ++k)
        values[k] = std::exp(xyz[3 * k]) * std::cos(3 * xyz[3 * k + 1]) + xyz[3 * k + 2];
    },
    Bounds{ -1.5, 2.0, 0.25, 0.75, 3.0, 7.0 }, boundary);
}

/// The message of the FormatError `read` throws, or "no error".
template <typename Read>
std::string ErrorOf(Read&& read)
{
  try
  {
    read();
  }
  catch (const FormatError& error)
  {
    return error.what();
  }
  return "no error";
}

void ExpectSameGrid(const SparseGrid& a, const SparseGrid& b)
{
  ASSERT_EQ(a.GetLevel(), b.GetLevel());
  ASSERT_EQ(a.HasBoundary(), b.HasBoundary());
  EXPECT_EQ(a.GetBounds(), b.GetBounds());
  for (std::int64_t k = 0; k < a.GetNumberOfPoints(); ++k)
    ASSERT_EQ(a.GetCoefficients()[k], b.GetCoefficients()[k]) << "coefficient " << k;
}

HierarchicalPoint Point(std::array<int, 3> level, std::array<std::int64_t, 3> index)
{
  return { level, index };
}

/// The regular embedding of a list of hats, as the VTK readers make it.
SparseGrid Embed(const std::vector<HierarchicalPoint>& points, const std::vector<double>& surpluses,
  const Bounds& bounds, bool boundary, const std::string& name, const std::string& where)
{
  return EmbedGrid(PointGrid(points, surpluses, bounds, boundary, name, where), where);
}
} // namespace

TEST(Embedding, PointsOfARegularGridGiveThatGrid)
{
  for (bool boundary : { false, true })
  {
    const SparseGrid grid = Sample(4, boundary);
    std::vector<HierarchicalPoint> points;
    std::vector<double> surpluses;
    ForEachPoint(grid.GetLayout(),
      [&](std::int64_t k, const HierarchicalPoint& p)
      {
        EXPECT_EQ(grid.GetLayout().Find(p), k);
        points.push_back(p);
        surpluses.push_back(grid.GetCoefficients()[k]);
      });
    // Reversed, so that storage order is not what makes the result right.
    std::reverse(points.begin(), points.end());
    std::reverse(surpluses.begin(), surpluses.end());
    ExpectSameGrid(Embed(points, surpluses, grid.GetBounds(), boundary, "v", ""), grid);
  }
}

TEST(Embedding, SmallestLevelHoldsTheDeepestPoint)
{
  // One point refined to level 9 along x: selection sum 9 + 1 + 1, so level 9.
  const std::vector<HierarchicalPoint> points = { Point({ 1, 1, 1 }, { 1, 1, 1 }),
    Point({ 9, 1, 1 }, { 511, 1, 1 }) };
  const SparseGrid grid = Embed(points, { 2.0, -3.0 }, UnitBounds, false, "v", "");
  EXPECT_EQ(grid.GetLevel(), 9);
  const double x[] = { 511.0 / 512.0, 0.5, 0.5 };
  double value = 0.0;
  Evaluator(grid).Evaluate(x, 1, &value);
  EXPECT_DOUBLE_EQ(value, 2.0 * (1.0 / 512.0) * 2 - 3.0);
  // Boundary hats count as level 1 in the selection.
  EXPECT_EQ(EmbeddingLevel(Point({ 0, 0, 5 }, { 1, 0, 3 })), 5);
}

TEST(Embedding, RefusesInvalidRepeatedAndNonFinitePoints)
{
  EXPECT_NE(
    ErrorOf(
      [] {
        Embed({ Point({ 2, 1, 1 }, { 2, 1, 1 }) }, { 1.0 }, UnitBounds, false, "v", "f: ");
      })
      .find("f: point 0 (level 2 1 1, index 2 1 1): along x index 2 is not a hat of level 2"),
    std::string::npos);
  EXPECT_NE(ErrorOf(
              [] {
                Embed({ Point({ 1, 0, 1 }, { 1, 1, 1 }) }, { 1.0 }, UnitBounds, false, "v", "");
              })
              .find("level 0 is the boundary, which this grid has not"),
    std::string::npos);
  EXPECT_NE(ErrorOf(
              [] {
                Embed({ Point({ 0, 1, 1 }, { 2, 1, 1 }) }, { 1.0 }, UnitBounds, true, "v", "");
              })
              .find("index 2 is not a hat of level 0"),
    std::string::npos);
  EXPECT_NE(ErrorOf(
              []
              {
                Embed({ Point({ 1, 2, 1 }, { 1, 3, 1 }), Point({ 1, 1, 1 }, { 1, 1, 1 }),
                        Point({ 1, 2, 1 }, { 1, 3, 1 }) },
                  { 1.0, 2.0, 3.0 }, UnitBounds, false, "v", "");
              })
              .find("point 2 (level 1 2 1, index 1 3 1) repeats point 0"),
    std::string::npos);
  EXPECT_NE(ErrorOf(
              [] {
                Embed({ Point({ 1, 1, 1 }, { 1, 1, 1 }) }, { NAN }, UnitBounds, false, "v", "");
              })
              .find("the surplus of point 0 (level 1 1 1, index 1 1 1) is NaN"),
    std::string::npos);
}

TEST(Embedding, RefusesAnEmbeddingThatDoesNotFitBeforeAllocating)
{
  // Level 26 along x: the level-26 regular grid needs terabytes.
  try
  {
    Embed({ Point({ 26, 1, 1 }, { 1, 1, 1 }) }, { 1.0 }, UnitBounds, false, "v", "big: ");
    FAIL() << "no error";
  }
  catch (const OutOfMemory& error)
  {
    const std::string message = error.what();
    EXPECT_NE(
      message.find("big: the regular grid that holds its 1 points (level 26"), std::string::npos)
      << message;
    EXPECT_NE(message.find(" GB ("), std::string::npos) << message;
  }
  EXPECT_THROW(
    Embed({ Point({ 30, 30, 1 }, { 1, 1, 1 }) }, { 1.0 }, UnitBounds, false, "v", ""), OutOfMemory);
}

TEST(SGpp, TextRoundTripIsExact)
{
  for (bool boundary : { false, true })
  {
    const SparseGrid grid = Sample(5, boundary);
    const std::vector<double> surpluses = ParseSGppSurpluses(SGppSurplusText(grid), "");
    ExpectSameGrid(FromSGpp(SGppGridText(grid), surpluses, "v", ""), grid);
  }
}

TEST(SGpp, ReadsOlderStorageVersionsAndPlainSurplusLists)
{
  // Version 4 (bounding box without a stretching flag, no leaf), version 7 (leaf and distribution).
  const std::string v4 = "linear\n4 3 1\n0 2 0 0 0 1 0 0 0 1 0 0\n3\n1 1 1 1 1 1\n";
  const std::string v7 = "linear\n7 3 1\n0\n0 2 0 0 0 1 0 0 0 1 0 0\n3\n1 1 1 1 1 1\n1\nNormal\n";
  for (const std::string& text : { v4, v7 })
  {
    const SparseGrid grid = FromSGpp(text, ParseSGppSurpluses("  4.5\n", ""), "v", "");
    EXPECT_EQ(grid.GetLevel(), 1);
    EXPECT_EQ(grid.GetBounds()[1], 2.0);
    EXPECT_EQ(grid.GetCoefficients()[0], 4.5);
  }
}

TEST(SGpp, NamesWhatIsWrong)
{
  const std::string good = SGppGridText(Sample(2, false));
  auto error =
    [&](const std::string& text, const std::vector<double>& s = std::vector<double>(7, 1.0))
  { return ErrorOf([&] { FromSGpp(text, s, "v", "g: "); }); };
  auto replaced = [&](const std::string& from, const std::string& to)
  {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  EXPECT_EQ(error(good), "no error");
  EXPECT_NE(
    error(replaced("linear", "modlinear")).find("SG++ grid type 'modlinear' is not supported"),
    std::string::npos);
  EXPECT_NE(
    error(replaced("9 3 7", "9 2 7")).find("dimension 2: only 3-dimensional"), std::string::npos);
  EXPECT_NE(
    error(replaced("9 3 7", "12 3 7")).find("storage version 12 is newer"), std::string::npos);
  EXPECT_NE(error(replaced("9 3 7\n0", "9 3 7\n1")).find("analytic stretching"), std::string::npos);
  EXPECT_NE(error(replaced("9 3 7", "9 3 8")).find("truncated"), std::string::npos);
  EXPECT_NE(error(good.substr(0, good.size() - 3)).find("truncated"), std::string::npos);
  EXPECT_NE(error(good + "x").find("unexpected text after the last point"), std::string::npos);
  EXPECT_NE(error(replaced("2 1 1 1 1 1", "2 5 1 1 1 1")).find("index 5 is not a hat of level 2"),
    std::string::npos);
  EXPECT_NE(
    error(replaced("2 1 1 1 1 1", "1 1 1 1 1 1")).find("repeats point 0"), std::string::npos);
  EXPECT_NE(error(replaced("-1.50000000000000000e+00 2.", "-1.50000000000000000e+00 -2."))
              .find("invalid bounding box"),
    std::string::npos);
  EXPECT_NE(error(good, std::vector<double>(6, 1.0)).find("7 points but there are 6 surpluses"),
    std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseSGppSurpluses("[1.0, 2.0", "s: "); }).find("s: truncated"),
    std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseSGppSurpluses("[1.0, abc]", "s: "); })
              .find("a surplus must be a number, got 'abc' (surplus 1)"),
    std::string::npos);
  EXPECT_NE(
    ErrorOf([] { ParseSGppSurpluses("", "s: "); }).find("holds no surpluses"), std::string::npos);
}

TEST(SGpp, EveryTruncationIsAnError)
{
  const SparseGrid grid = Sample(2, true);
  const std::string text = SGppGridText(grid);
  const std::vector<double> surpluses(static_cast<std::size_t>(grid.GetNumberOfPoints()), 1.0);
  // The text ends with the boundary level and a newline: without the newline it is complete.
  for (std::size_t length = 0; length + 1 < text.size(); ++length)
    EXPECT_NE(ErrorOf([&] { FromSGpp(text.substr(0, length), surpluses, "v", ""); }), "no error")
      << "length " << length;
}

TEST(Tasmanian, RoundTripIsExactInBothFormats)
{
  for (bool boundary : { false, true })
    for (bool binary : { false, true })
    {
      const SparseGrid grid = Sample(5, boundary);
      const std::string bytes = TasmanianBytes(grid, binary);
      EXPECT_TRUE(LooksLikeTasmanian(bytes));
      ExpectSameGrid(FromTasmanian(bytes, "v", ""), grid);
    }
}

TEST(Tasmanian, EveryTruncationIsAnError)
{
  for (bool binary : { false, true })
  {
    const std::string bytes = TasmanianBytes(Sample(2, true), binary);
    // ASCII ends with "end\n": dropping only the newline leaves a complete file.
    const std::size_t complete = binary ? bytes.size() : bytes.size() - 1;
    for (std::size_t length = 0; length < complete; ++length)
      EXPECT_NE(ErrorOf([&] { FromTasmanian(bytes.substr(0, length), "v", ""); }), "no error")
        << (binary ? "binary" : "ASCII") << " length " << length;
  }
}

TEST(Tasmanian, NamesWhatIsUnsupported)
{
  const std::string good = TasmanianBytes(Sample(2, false), false);
  auto error = [&](const std::string& from, const std::string& to)
  {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return ErrorOf([&] { FromTasmanian(text, "v", "t: "); });
  };
  EXPECT_NE(
    error("localpolynomial", "global").find("a Tasmanian 'global' grid"), std::string::npos);
  EXPECT_NE(error("3 1 1 ", "2 1 1 ").find("2 dimensions"), std::string::npos);
  EXPECT_NE(
    error("3 1 1 ", "3 2 1 ").find("2 outputs: only grids with one output"), std::string::npos);
  EXPECT_NE(error("3 1 1 ", "3 1 2 ").find("order 2 are not supported"), std::string::npos);
  EXPECT_NE(error("3 1 1 ", "3 1 0 ").find("order 0 (piecewise constant)"), std::string::npos);
  EXPECT_NE(error("localp-zero", "semi-localp").find("rule 'semi-localp' is not supported"),
    std::string::npos);
  EXPECT_NE(error("nonconformal", "asinconformal").find("asin conformal map"), std::string::npos);
  EXPECT_NE(error("static", "constructing").find("dynamic construction"), std::string::npos);
  EXPECT_NE(
    error("1 3 7 0 0 0", "1 3 7 0 0 1").find("repeat or are not in Tasmanian's sorted order"),
    std::string::npos);
  EXPECT_NE(
    error("custom\n-1.50000000000000000e+00", "custom\nnan").find("invalid domain transform"),
    std::string::npos);
  EXPECT_NE(
    error("TASMANIAN SG end", "TASMANIAN SG fin").find("does not end with 'TASMANIAN SG end'"),
    std::string::npos);
  // A surplus that is not finite names the point.
  const std::size_t at = good.find('\n', good.find("\n1 3 7") + 1) + 3;
  std::string text = good;
  text.replace(at, text.find(' ', at) - at, "inf");
  EXPECT_NE(ErrorOf([&] { FromTasmanian(text, "v", ""); })
              .find("the surplus of point 0 (0, 0, 0) is infinite"),
    std::string::npos);
}
