#include "sgFormat.h"

#include "sgHash.h"
#include "sgMemory.h"

#include <cmath>
#include <cstring>
#include <vector>

namespace sparsegrid
{

namespace
{
constexpr char Magic[8] = { 'S', 'G', 'V', 'I', 'S', 'G', 'R', 'D' };
constexpr std::size_t HeaderBytes = 80;
constexpr std::int64_t ChunkWords = 1 << 16;

std::size_t PaddedNameBytes(std::size_t length)
{
  return (length + 7) / 8 * 8;
}

template <typename T>
T Field(const unsigned char* header, std::size_t offset)
{
  T value;
  std::memcpy(&value, header + offset, sizeof(T));
  return value;
}

template <typename T>
void PutField(unsigned char* header, std::size_t offset, T value)
{
  std::memcpy(header + offset, &value, sizeof(T));
}
} // namespace

//------------------------------------------------------------------------------
void WriteGrid(const SparseGrid& grid, const std::string& path)
{
  static_assert(sizeof(double) == 8, "float64 coefficients");
  RequireRegular(grid, "the .sgrid format");
  const std::string& name = grid.GetValueName();
  if (name.size() > MaxValueNameLength)
  {
    throw std::invalid_argument(
      "value name is longer than " + std::to_string(MaxValueNameLength) + " bytes");
  }
  std::vector<unsigned char> head(HeaderBytes + PaddedNameBytes(name.size()), 0);
  std::memcpy(head.data(), Magic, sizeof(Magic));
  PutField<std::uint32_t>(head.data(), 8, FormatVersion);
  PutField<std::uint32_t>(head.data(), 12, grid.HasBoundary() ? 1u : 0u);
  PutField<std::uint32_t>(head.data(), 16, static_cast<std::uint32_t>(grid.GetLevel()));
  PutField<std::uint32_t>(head.data(), 20, static_cast<std::uint32_t>(name.size()));
  for (int k = 0; k < 6; ++k)
  {
    PutField<double>(head.data(), 24 + 8 * k, grid.GetBounds()[k]);
  }
  const std::int64_t count = grid.GetNumberOfPoints();
  PutField<std::uint64_t>(head.data(), 72, static_cast<std::uint64_t>(count));
  std::memcpy(head.data() + HeaderBytes, name.data(), name.size());

  std::vector<std::uint64_t> words(head.size() / 8);
  std::memcpy(words.data(), head.data(), head.size());
  std::uint64_t hash = HashWords(words.data(), words.size());

  AtomicFile file(path);
  file.Write(head.data(), head.size());
  const double* alpha = grid.GetCoefficients();
  for (std::int64_t begin = 0; begin < count; begin += ChunkWords)
  {
    const std::int64_t n = std::min(ChunkWords, count - begin);
    words.resize(static_cast<std::size_t>(n));
    std::memcpy(words.data(), alpha + begin, 8 * n);
    hash = HashWords(words.data(), words.size(), hash);
    file.Write(alpha + begin, 8 * static_cast<std::size_t>(n));
  }
  file.Write(&hash, sizeof(hash));
  file.Commit();
}

namespace
{
/// Reads and checks the header and value name of an open file; fills `words` with their bytes.
GridHeader ReadHeader(InputFile& file, const std::string& path, std::vector<std::uint64_t>& words)
{
  const std::string where = "'" + path + "': ";
  if (file.GetSize() < HeaderBytes + 8)
  {
    throw FormatError(where + "truncated: " + std::to_string(file.GetSize()) +
      " bytes is shorter than the " + std::to_string(HeaderBytes + 8) +
      "-byte header and checksum");
  }
  unsigned char head[HeaderBytes];
  file.Read(head, HeaderBytes);
  if (std::memcmp(head, Magic, sizeof(Magic)) != 0)
  {
    throw FormatError(where + "not a sparse grid file (wrong magic, expected SGVISGRD)");
  }
  const auto version = Field<std::uint32_t>(head, 8);
  if (version != FormatVersion)
  {
    throw FormatError(where + "unsupported format version " + std::to_string(version) +
      " (this build reads version " + std::to_string(FormatVersion) + ")");
  }
  const auto flags = Field<std::uint32_t>(head, 12);
  if ((flags & ~1u) != 0)
  {
    throw FormatError(where + "unknown flags " + std::to_string(flags));
  }
  const bool boundary = (flags & 1u) != 0;
  const auto level = Field<std::uint32_t>(head, 16);
  if (level < static_cast<std::uint32_t>(MinLevel) || level > static_cast<std::uint32_t>(MaxLevel))
  {
    throw FormatError(where + "level " + std::to_string(level) + " is out of range [" +
      std::to_string(MinLevel) + ", " + std::to_string(MaxLevel) + "]");
  }
  const auto nameLength = Field<std::uint32_t>(head, 20);
  if (nameLength > MaxValueNameLength)
  {
    throw FormatError(where + "value name length " + std::to_string(nameLength) +
      " exceeds the limit of " + std::to_string(MaxValueNameLength));
  }
  Bounds bounds;
  for (int k = 0; k < 6; ++k)
  {
    bounds[k] = Field<double>(head, 24 + 8 * k);
  }
  try
  {
    CheckBounds(bounds);
  }
  catch (const std::invalid_argument& error)
  {
    throw FormatError(where + "invalid bounds: " + error.what());
  }
  const auto count = Field<std::uint64_t>(head, 72);
  const auto expected =
    static_cast<std::uint64_t>(Layout::CountPoints(static_cast<int>(level), boundary));
  if (count != expected)
  {
    throw FormatError(where + "coefficient count mismatch: the header says " +
      std::to_string(count) + " but a level " + std::to_string(level) +
      (boundary ? " boundary" : "") + " grid has " + std::to_string(expected));
  }
  const std::size_t paddedName = PaddedNameBytes(nameLength);
  const std::uint64_t fileBytes = HeaderBytes + paddedName + 8 * count + 8;
  if (file.GetSize() < fileBytes)
  {
    throw FormatError(where + "truncated: expected " + std::to_string(fileBytes) +
      " bytes, the file has " + std::to_string(file.GetSize()));
  }
  if (file.GetSize() > fileBytes)
  {
    throw FormatError(where + "has " + std::to_string(file.GetSize() - fileBytes) +
      " unexpected bytes after the checksum");
  }

  // The name is read straight into the checksummed words; an empty name reads nothing.
  words.resize(HeaderBytes / 8 + paddedName / 8);
  std::memcpy(words.data(), head, HeaderBytes);
  const auto* name = reinterpret_cast<const char*>(words.data() + HeaderBytes / 8);
  file.Read(words.data() + HeaderBytes / 8, paddedName);
  return { static_cast<int>(level), boundary, bounds, std::string(name, nameLength),
    static_cast<std::int64_t>(count) };
}
} // namespace

//------------------------------------------------------------------------------
GridHeader ReadGridHeader(const std::string& path)
{
  InputFile file(path);
  std::vector<std::uint64_t> words;
  return ReadHeader(file, path, words);
}

//------------------------------------------------------------------------------
SparseGrid ReadGrid(const std::string& path, const CoefficientAllocator& allocate)
{
  InputFile file(path);
  const std::string where = "'" + path + "': ";
  std::vector<std::uint64_t> words;
  const GridHeader header = ReadHeader(file, path, words);
  std::uint64_t hash = HashWords(words.data(), words.size());
  const std::int64_t count = header.NumberOfPoints;

  RequireMemory(
    8.0 * static_cast<double>(count), where + "its " + std::to_string(count) + " coefficients");
  SparseGrid grid = allocate
    ? SparseGrid(
        header.Level, header.WorldBounds, header.Boundary, header.ValueName, allocate(count))
    : SparseGrid(header.Level, header.WorldBounds, header.Boundary, header.ValueName);
  double* alpha = grid.GetCoefficients();
  for (std::int64_t begin = 0; begin < count; begin += ChunkWords)
  {
    const std::int64_t n = std::min(ChunkWords, count - begin);
    file.Read(alpha + begin, 8 * static_cast<std::size_t>(n));
    words.resize(static_cast<std::size_t>(n));
    std::memcpy(words.data(), alpha + begin, 8 * n);
    hash = HashWords(words.data(), words.size(), hash);
  }
  std::uint64_t stored = 0;
  file.Read(&stored, sizeof(stored));
  if (stored != hash)
  {
    throw FormatError(where + "checksum mismatch: the file is corrupt");
  }
  for (std::int64_t k = 0; k < count; ++k)
  {
    if (!std::isfinite(alpha[k]))
    {
      throw FormatError(where + "coefficient " + std::to_string(k) + " is " +
        (std::isnan(alpha[k]) ? "NaN" : "infinite"));
    }
  }
  return grid;
}

} // namespace sparsegrid
