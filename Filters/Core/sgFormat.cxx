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

namespace
{
/// The words between the name and the surpluses of a version-2 file: the subspace count, the
/// records and the padded hat numbers.
std::vector<std::uint64_t> AdaptiveWords(const Layout& layout)
{
  const std::vector<SubspaceRecord> records = layout.GetRecords();
  const std::vector<HatNumbers> hats = layout.GetIncompleteHats();
  std::vector<std::uint64_t> words(1 + 3 * records.size() + (12 * hats.size() + 7) / 8, 0);
  words[0] = records.size();
  for (std::size_t r = 0; r < records.size(); ++r)
  {
    const std::uint32_t levels[4] = { static_cast<std::uint32_t>(records[r].Level[0]),
      static_cast<std::uint32_t>(records[r].Level[1]),
      static_cast<std::uint32_t>(records[r].Level[2]), 0 };
    std::memcpy(&words[1 + 3 * r], levels, sizeof(levels));
    words[3 + 3 * r] = static_cast<std::uint64_t>(records[r].Count);
  }
  if (!hats.empty())
  {
    std::memcpy(&words[1 + 3 * records.size()], hats.data(), 12 * hats.size());
  }
  return words;
}
} // namespace

//------------------------------------------------------------------------------
void WriteGrid(const SparseGrid& grid, const std::string& path)
{
  static_assert(sizeof(double) == 8, "float64 coefficients");
  static_assert(sizeof(HatNumbers) == 12, "three uint32 hat numbers");
  const std::string& name = grid.GetValueName();
  if (name.size() > MaxValueNameLength)
  {
    throw std::invalid_argument(
      "value name is longer than " + std::to_string(MaxValueNameLength) + " bytes");
  }
  const Layout& layout = grid.GetLayout();
  std::vector<unsigned char> head(HeaderBytes + PaddedNameBytes(name.size()), 0);
  std::memcpy(head.data(), Magic, sizeof(Magic));
  PutField<std::uint32_t>(
    head.data(), 8, layout.IsRegular() ? FormatVersion : AdaptiveFormatVersion);
  PutField<std::uint32_t>(head.data(), 12, grid.HasBoundary() ? 1u : 0u);
  PutField<std::uint32_t>(head.data(), 16, static_cast<std::uint32_t>(layout.GetFinestLevel()));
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
  if (!layout.IsRegular())
  {
    const std::vector<std::uint64_t> index = AdaptiveWords(layout);
    hash = HashWords(index.data(), index.size(), hash);
    file.Write(index.data(), 8 * index.size());
  }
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
constexpr std::uint64_t MaxSubspaces = (MaxLevel + 1) * (MaxLevel + 1) * (MaxLevel + 1);

/// What a version-2 file says before its hat numbers: the subspace records, and how many hat
/// numbers follow them.
struct AdaptiveIndex
{
  std::vector<SubspaceRecord> Records;
  std::uint64_t Hats = 0;
};

/// Reads the subspace count and records of a version-2 file into `words` (checksummed) and
/// checks them against the header and the file's length.
AdaptiveIndex ReadRecords(InputFile& file, const std::string& where, std::uint64_t before,
  const GridHeader& header, std::vector<std::uint64_t>& words)
{
  std::uint64_t subspaces = 0;
  file.Read(&subspaces, 8);
  words.push_back(subspaces);
  if (subspaces < 1 || subspaces > MaxSubspaces || file.GetSize() < before + 8 + 24 * subspaces + 8)
  {
    throw FormatError(where + "subspace count " + std::to_string(subspaces) + " is outside [1, " +
      std::to_string(MaxSubspaces) + "] or beyond the file's end");
  }
  const std::size_t first = words.size();
  words.resize(first + 3 * subspaces);
  file.Read(words.data() + first, 24 * subspaces);
  AdaptiveIndex index;
  std::uint64_t total = 0;
  int finest = 0;
  for (std::uint64_t r = 0; r < subspaces; ++r)
  {
    std::uint32_t levels[4];
    std::memcpy(levels, &words[first + 3 * r], sizeof(levels));
    const std::uint64_t count = words[first + 3 * r + 2];
    if (levels[0] > MaxLevel || levels[1] > MaxLevel || levels[2] > MaxLevel || levels[3] != 0)
    {
      throw FormatError(
        where + "subspace " + std::to_string(r) + " has a level above " + std::to_string(MaxLevel));
    }
    SubspaceRecord record{ { int(levels[0]), int(levels[1]), int(levels[2]) },
      static_cast<std::int64_t>(count) };
    const std::int64_t full = SubspaceSize(record.Level); // -1: beyond any count
    if (count < 1 || (full > 0 && count > static_cast<std::uint64_t>(full)) ||
      count > static_cast<std::uint64_t>(header.NumberOfPoints))
    {
      throw FormatError(where + "subspace " + std::to_string(r) + " holds " +
        std::to_string(count) + " hats, outside [1, " + std::to_string(full) + "]");
    }
    total += count;
    index.Hats += count != static_cast<std::uint64_t>(full) ? count : 0;
    finest = std::max({ finest, record.Level[0], record.Level[1], record.Level[2] });
    index.Records.push_back(record);
  }
  if (total != static_cast<std::uint64_t>(header.NumberOfPoints))
  {
    throw FormatError(where + "its subspaces hold " + std::to_string(total) +
      " hats but the header says " + std::to_string(header.NumberOfPoints) + " coefficients");
  }
  if (finest != header.Level)
  {
    throw FormatError(where + "the header's finest level " + std::to_string(header.Level) +
      " is not its subspaces' " + std::to_string(finest));
  }
  return index;
}

/// Reads and checks the header and value name of an open file (and, for version 2, its subspace
/// records); fills `words` with their bytes.
GridHeader ReadHeader(
  InputFile& file, const std::string& path, std::vector<std::uint64_t>& words, AdaptiveIndex& index)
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
  if (version != FormatVersion && version != AdaptiveFormatVersion)
  {
    throw FormatError(where + "unsupported format version " + std::to_string(version) +
      " (this build reads versions " + std::to_string(FormatVersion) + " and " +
      std::to_string(AdaptiveFormatVersion) + ")");
  }
  const bool regular = version == FormatVersion;
  const auto flags = Field<std::uint32_t>(head, 12);
  if ((flags & ~1u) != 0)
  {
    throw FormatError(where + "unknown flags " + std::to_string(flags));
  }
  const bool boundary = (flags & 1u) != 0;
  const auto level = Field<std::uint32_t>(head, 16);
  const std::uint32_t lowest = regular ? MinLevel : 0;
  if (level < lowest || level > static_cast<std::uint32_t>(MaxLevel))
  {
    throw FormatError(where + (regular ? "level " : "finest level ") + std::to_string(level) +
      " is out of range [" + std::to_string(lowest) + ", " + std::to_string(MaxLevel) + "]");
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
  if (regular)
  {
    const auto expected =
      static_cast<std::uint64_t>(Layout::CountPoints(static_cast<int>(level), boundary));
    if (count != expected)
    {
      throw FormatError(where + "coefficient count mismatch: the header says " +
        std::to_string(count) + " but a level " + std::to_string(level) +
        (boundary ? " boundary" : "") + " grid has " + std::to_string(expected));
    }
  }
  const std::size_t paddedName = PaddedNameBytes(nameLength);
  if (file.GetSize() < HeaderBytes + paddedName + 8 || count > file.GetSize() / 8)
  {
    throw FormatError(where + "truncated: the file has " + std::to_string(file.GetSize()) +
      " bytes, too few for its header, name and " + std::to_string(count) + " coefficients");
  }

  // The name is read straight into the checksummed words; an empty name reads nothing.
  words.resize(HeaderBytes / 8 + paddedName / 8);
  std::memcpy(words.data(), head, HeaderBytes);
  const auto* name = reinterpret_cast<const char*>(words.data() + HeaderBytes / 8);
  file.Read(words.data() + HeaderBytes / 8, paddedName);
  GridHeader header{ static_cast<int>(level), regular, boundary, bounds,
    std::string(name, nameLength), static_cast<std::int64_t>(count) };

  std::uint64_t fileBytes = HeaderBytes + paddedName + 8 * count + 8;
  if (!regular)
  {
    index = ReadRecords(file, where, HeaderBytes + paddedName, header, words);
    fileBytes += 8 + 24 * index.Records.size() + (12 * index.Hats + 7) / 8 * 8;
  }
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
  return header;
}

/// The hat numbers of a version-2 file, read into `words` (checksummed) and returned.
std::vector<HatNumbers> ReadHats(InputFile& file, const std::string& where,
  const AdaptiveIndex& index, std::vector<std::uint64_t>& words)
{
  RequireMemory(36.0 * static_cast<double>(index.Hats), where + "the index of its hats");
  const std::size_t first = words.size();
  words.resize(first + (12 * index.Hats + 7) / 8);
  file.Read(words.data() + first, 8 * (words.size() - first));
  std::vector<HatNumbers> hats(index.Hats);
  std::memcpy(hats.data(), words.data() + first, 12 * index.Hats);
  return hats;
}
} // namespace

//------------------------------------------------------------------------------
GridHeader ReadGridHeader(const std::string& path)
{
  InputFile file(path);
  std::vector<std::uint64_t> words;
  AdaptiveIndex index;
  return ReadHeader(file, path, words, index);
}

//------------------------------------------------------------------------------
SparseGrid ReadGrid(const std::string& path, const CoefficientAllocator& allocate)
{
  InputFile file(path);
  const std::string where = "'" + path + "': ";
  std::vector<std::uint64_t> words;
  AdaptiveIndex index;
  const GridHeader header = ReadHeader(file, path, words, index);
  const std::vector<HatNumbers> hats =
    header.Regular ? std::vector<HatNumbers>() : ReadHats(file, where, index, words);
  std::uint64_t hash = HashWords(words.data(), words.size());
  const std::int64_t count = header.NumberOfPoints;

  RequireMemory(
    8.0 * static_cast<double>(count), where + "its " + std::to_string(count) + " coefficients");
  std::shared_ptr<double> buffer = allocate
    ? allocate(count)
    : std::shared_ptr<double>(new double[count], std::default_delete<double[]>());
  double* alpha = buffer.get();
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
  std::shared_ptr<const Layout> layout;
  try
  {
    layout = header.Regular
      ? std::make_shared<const Layout>(header.Level, header.Boundary)
      : std::make_shared<const Layout>(Layout::FromRecords(index.Records, hats, header.Boundary));
  }
  catch (const std::invalid_argument& error)
  {
    throw FormatError(where + error.what());
  }
  for (std::int64_t k = 0; k < count; ++k)
  {
    if (!std::isfinite(alpha[k]))
    {
      throw FormatError(where + "coefficient " + std::to_string(k) + " is " +
        (std::isnan(alpha[k]) ? "NaN" : "infinite"));
    }
  }
  return SparseGrid(layout, header.WorldBounds, header.ValueName, std::move(buffer));
}

} // namespace sparsegrid
