#include "sgFormat.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace sparsegrid;

namespace
{
std::string TempDir()
{
  char pattern[] = "/tmp/sgformatXXXXXX";
  return mkdtemp(pattern);
}

std::vector<char> ReadBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::vector<char>& bytes)
{
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// The checksum computed the way the format page states it, independently of HashWords.
void Reseal(std::vector<char>& bytes)
{
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t k = 0; k + 8 < bytes.size(); k += 8)
  {
    std::uint64_t w = 0;
    for (int b = 7; b >= 0; --b)
      w = (w << 8) | static_cast<unsigned char>(bytes[k + b]);
    h = (h ^ w) * 0x100000001b3ULL;
  }
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}

SparseGrid Sample(bool boundary)
{
  return SparseGrid::FromFunction(
    5,
    [](const double* xyz, std::int64_t count, double* values)
    {
      for (std::int64_t k = 0; k < count; ++k)
        values[k] = std::sin(xyz[3 * k]) + xyz[3 * k + 1] * xyz[3 * k + 2];
    },
    Bounds{ -1.5, 2.0, 0.0, 1e-3, 1e6, 1e6 + 1 }, boundary, "density (g/cm³)");
}

std::string ErrorOf(const std::string& path)
{
  try
  {
    ReadGrid(path);
  }
  catch (const FormatError& error)
  {
    return error.what();
  }
  return "no error";
}

/// A corruption of a good file's bytes and the message reading it must give.
struct Case
{
  const char* Expect;
  std::function<void(std::vector<char>&)> Corrupt;
};

/// Each case's corruption of `bytes`, written to `bad`, reads with its message.
void ExpectEachMessage(
  const std::vector<char>& bytes, const std::string& bad, const std::vector<Case>& cases)
{
  for (const Case& c : cases)
  {
    std::vector<char> copy = bytes;
    c.Corrupt(copy);
    WriteBytes(bad, copy);
    const std::string message = ErrorOf(bad);
    EXPECT_NE(message.find(c.Expect), std::string::npos)
      << "expected '" << c.Expect << "', got '" << message << "'";
  }
}

std::vector<std::string> Listing(const std::string& dir)
{
  std::vector<std::string> names;
  DIR* d = opendir(dir.c_str());
  while (dirent* entry = readdir(d))
    if (entry->d_name[0] != '.')
      names.push_back(entry->d_name);
  closedir(d);
  return names;
}
} // namespace

TEST(Format, RoundTripIsBitExact)
{
  const std::string dir = TempDir();
  for (int variant = 0; variant < 3; ++variant)
  {
    const bool boundary = variant == 1;
    SparseGrid grid = Sample(boundary);
    if (variant == 2)
    {
      grid.SetValueName(""); // no name bytes at all
    }
    const std::string path = dir + "/grid.sgrid";
    WriteGrid(grid, path);
    const SparseGrid back = ReadGrid(path);
    EXPECT_EQ(back.GetLevel(), grid.GetLevel());
    EXPECT_EQ(back.HasBoundary(), boundary);
    EXPECT_EQ(back.GetValueName(), grid.GetValueName());
    EXPECT_EQ(std::memcmp(back.GetBounds().data(), grid.GetBounds().data(), 48), 0);
    ASSERT_EQ(back.GetNumberOfPoints(), grid.GetNumberOfPoints());
    EXPECT_EQ(std::memcmp(back.GetCoefficients(), grid.GetCoefficients(),
                8 * static_cast<std::size_t>(grid.GetNumberOfPoints())),
      0);
    const std::size_t name = grid.GetValueName().size();
    EXPECT_EQ(ReadBytes(path).size(), 88 + (name + 7) / 8 * 8 + 8 * grid.GetNumberOfPoints());
  }
  EXPECT_EQ(Listing(dir), std::vector<std::string>{ "grid.sgrid" }) << "temporary files left";
}

TEST(Format, EveryCorruptionHasItsOwnMessage)
{
  const std::string dir = TempDir();
  const std::string good = dir + "/good.sgrid";
  const std::string bad = dir + "/bad.sgrid";
  WriteGrid(Sample(false), good);
  const std::vector<char> bytes = ReadBytes(good);
  const std::size_t coefficients = 80 + 16; // header + the 16-byte name

  auto putU32 = [](std::vector<char>& b, std::size_t at, std::uint32_t v)
  { std::memcpy(&b[at], &v, 4); };
  auto putF64 = [](std::vector<char>& b, std::size_t at, double v) { std::memcpy(&b[at], &v, 8); };
  const std::vector<Case> cases = {
    { "wrong magic", [](std::vector<char>& b) { b[0] = 'X'; } },
    { "version 7", [&](std::vector<char>& b) { putU32(b, 8, 7); } },
    { "unknown flags", [&](std::vector<char>& b) { putU32(b, 12, 6); } },
    { "level 0 is out of range", [&](std::vector<char>& b) { putU32(b, 16, 0); } },
    { "level 31 is out of range", [&](std::vector<char>& b) { putU32(b, 16, 31); } },
    { "count mismatch", [&](std::vector<char>& b) { putU32(b, 16, 6); } },
    { "count mismatch", [&](std::vector<char>& b) { b[72] ^= 1; } },
    { "value name length", [&](std::vector<char>& b) { putU32(b, 20, 1u << 30); } },
    { "invalid bounds",
      [&](std::vector<char>& b)
      {
        putF64(b, 32, 0.0);
        putF64(b, 24, 0.0);
      } },
    { "invalid bounds", [&](std::vector<char>& b) { putF64(b, 40, 5.0); } },
    { "invalid bounds", [&](std::vector<char>& b) { putF64(b, 56, std::nan("")); } },
    { "truncated: expected", [](std::vector<char>& b) { b.resize(b.size() - 9); } },
    { "truncated: 40 bytes", [](std::vector<char>& b) { b.resize(40); } },
    { "truncated: 0 bytes", [](std::vector<char>& b) { b.clear(); } },
    { "unexpected bytes after the checksum", [](std::vector<char>& b) { b.push_back(0); } },
    { "checksum mismatch", [&](std::vector<char>& b) { b[coefficients + 8 * 5 + 3] ^= 0x10; } },
    { "checksum mismatch", [](std::vector<char>& b) { b[b.size() - 1] ^= 1; } },
    { "coefficient 3 is NaN",
      [&](std::vector<char>& b)
      {
        putF64(b, coefficients + 24, std::nan(""));
        Reseal(b);
      } },
    { "coefficient 0 is infinite",
      [&](std::vector<char>& b)
      {
        putF64(b, coefficients, -INFINITY);
        Reseal(b);
      } },
  };
  ExpectEachMessage(bytes, bad, cases);
  EXPECT_EQ(ErrorOf(dir), "'" + dir + "' is not a regular file");
  EXPECT_THROW(ReadGrid(dir + "/missing.sgrid"), std::runtime_error);
}

TEST(Format, FailedWriteLeavesTargetAndNoTemporaryFile)
{
  const std::string dir = TempDir();
  const std::string path = dir + "/grid.sgrid";
  WriteGrid(Sample(true), path);
  const std::vector<char> before = ReadBytes(path);
  SparseGrid named = Sample(false);
  named.SetValueName(std::string(MaxValueNameLength + 1, 'x'));
  EXPECT_THROW(WriteGrid(named, path), std::invalid_argument);
  EXPECT_THROW(WriteGrid(Sample(false), dir + "/no/such/dir/grid.sgrid"), std::runtime_error);
  if (geteuid() != 0)
  {
    chmod(dir.c_str(), 0555);
    EXPECT_THROW(WriteGrid(Sample(false), path), std::runtime_error);
    chmod(dir.c_str(), 0755);
  }
  EXPECT_EQ(ReadBytes(path), before);
  EXPECT_EQ(Listing(dir), std::vector<std::string>{ "grid.sgrid" });
}

namespace
{
/// An adaptive grid: the coarse subspaces of a level-5 grid whole, every other finer hat.
SparseGrid AdaptiveSample(bool boundary)
{
  const SparseGrid regular = Sample(boundary);
  std::vector<HierarchicalPoint> points;
  std::vector<double> surpluses;
  ForEachPoint(regular.GetLayout(),
    [&](std::int64_t k, const HierarchicalPoint& p)
    {
      const int sum = std::max(p.Level[0], 1) + std::max(p.Level[1], 1) + std::max(p.Level[2], 1);
      if (sum <= 5 || k % 2 == 0)
      {
        points.push_back(p);
        surpluses.push_back(regular.GetCoefficients()[k]);
      }
    });
  return SparseGrid::FromPoints(
    points, surpluses, regular.GetBounds(), boundary, regular.GetValueName());
}
} // namespace

TEST(Format, AdaptiveGridsRoundTripAsVersionTwo)
{
  const std::string dir = TempDir();
  for (const bool boundary : { false, true })
  {
    const SparseGrid grid = AdaptiveSample(boundary);
    ASSERT_FALSE(grid.IsRegular());
    const std::string path = dir + "/adaptive.sgrid";
    WriteGrid(grid, path);
    const std::vector<char> bytes = ReadBytes(path);
    std::uint32_t version, finest;
    std::memcpy(&version, &bytes[8], 4);
    std::memcpy(&finest, &bytes[16], 4);
    EXPECT_EQ(version, 2u);
    EXPECT_EQ(finest, 5u);
    const auto records = grid.GetLayout().GetRecords();
    const auto hats = grid.GetLayout().GetIncompleteHats();
    EXPECT_GT(hats.size(), 0u);
    EXPECT_EQ(bytes.size(),
      88 + 16 + 8 + 24 * records.size() + (12 * hats.size() + 7) / 8 * 8 +
        8 * grid.GetNumberOfPoints());
    const GridHeader header = ReadGridHeader(path);
    EXPECT_FALSE(header.Regular);
    EXPECT_EQ(header.Level, 5);
    const SparseGrid back = ReadGrid(path);
    ASSERT_FALSE(back.IsRegular());
    EXPECT_EQ(back.HasBoundary(), boundary);
    EXPECT_EQ(back.GetValueName(), grid.GetValueName());
    ASSERT_EQ(back.GetNumberOfPoints(), grid.GetNumberOfPoints());
    EXPECT_EQ(back.GetLayout().GetIncompleteHats(), hats);
    for (std::int64_t k = 0; k < grid.GetNumberOfPoints(); ++k)
    {
      ASSERT_EQ(back.GetLayout().Point(k).Index, grid.GetLayout().Point(k).Index);
      ASSERT_EQ(back.GetCoefficients()[k], grid.GetCoefficients()[k]);
    }
  }
}

TEST(Format, AdaptiveCorruptionsAreNamed)
{
  const std::string dir = TempDir();
  const std::string good = dir + "/good.sgrid";
  const std::string bad = dir + "/bad.sgrid";
  const SparseGrid grid = AdaptiveSample(false);
  WriteGrid(grid, good);
  const std::vector<char> bytes = ReadBytes(good);
  const std::size_t records = 80 + 16 + 8; // header, 16-byte name, subspace count
  const std::size_t hats = records + 24 * grid.GetLayout().GetSubspaces().size();
  auto put32 = [](std::vector<char>& b, std::size_t at, std::uint32_t v)
  { std::memcpy(&b[at], &v, 4); };
  auto put64 = [](std::vector<char>& b, std::size_t at, std::uint64_t v)
  { std::memcpy(&b[at], &v, 8); };
  const std::vector<Case> cases = {
    { "subspace count 0 is outside", [&](std::vector<char>& b) { put64(b, records - 8, 0); } },
    { "subspace count 99999999 is outside",
      [&](std::vector<char>& b) { put64(b, records - 8, 99999999); } },
    { "subspace 1 has a level above 30",
      [&](std::vector<char>& b) { put32(b, records + 24, 31); } },
    { "subspace 0 holds 0 hats", [&](std::vector<char>& b) { put64(b, records + 16, 0); } },
    { "subspace 0 holds 2 hats, outside [1, 1]",
      [&](std::vector<char>& b) { put64(b, records + 16, 2); } },
    { "hats but the header says", [&](std::vector<char>& b) { b[72] ^= 1; } },
    { "finest level 4 is not its subspaces' 5", [&](std::vector<char>& b) { put32(b, 16, 4); } },
    { "finest level 31 is out of range", [&](std::vector<char>& b) { put32(b, 16, 31); } },
    { "subspace 2 (level 1 1 2) is out of storage order or repeated",
      [&](std::vector<char>& b)
      {
        put32(b, records + 48, 1); // subspace 2 becomes a copy of subspace 1
        put32(b, records + 52, 1);
        put32(b, records + 56, 2);
        Reseal(b);
      } },
    { "its hats are out of order or repeated",
      [&](std::vector<char>& b)
      {
        std::swap_ranges(b.begin() + hats, b.begin() + hats + 12, b.begin() + hats + 12);
        Reseal(b);
      } },
    { "is not below",
      [&](std::vector<char>& b)
      {
        put32(b, hats, 1u << 30);
        Reseal(b);
      } },
    { "checksum mismatch", [&](std::vector<char>& b) { b[hats + 5] ^= 0x10; } },
    { "truncated: expected", [](std::vector<char>& b) { b.resize(b.size() - 16); } },
  };
  ExpectEachMessage(bytes, bad, cases);
}
