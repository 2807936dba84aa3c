#include "sgFormat.h"
#include "sgSparseGrid.h"

#include <gtest/gtest.h>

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

  struct Case
  {
    const char* Expect;
    std::function<void(std::vector<char>&)> Corrupt;
  };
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
  for (const Case& c : cases)
  {
    std::vector<char> copy = bytes;
    c.Corrupt(copy);
    WriteBytes(bad, copy);
    const std::string message = ErrorOf(bad);
    EXPECT_NE(message.find(c.Expect), std::string::npos)
      << "expected '" << c.Expect << "', got '" << message << "'";
  }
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
