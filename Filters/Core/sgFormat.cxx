#include "sgFormat.h"

#include "sgMemory.h"

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sparsegrid
{

namespace
{
constexpr char Magic[8] = { 'S', 'G', 'V', 'I', 'S', 'G', 'R', 'D' };
constexpr std::size_t HeaderBytes = 80;
constexpr std::uint64_t FnvPrime = 0x100000001b3ULL;
constexpr std::int64_t ChunkWords = 1 << 16;

std::size_t PaddedNameBytes(std::size_t length)
{
  return (length + 7) / 8 * 8;
}

std::string SystemError(const std::string& what, const std::string& path)
{
  return what + " '" + path + "': " + std::strerror(errno);
}

/// Removes the temporaries `<target>.tmp.<pid>.*` of writers that died (SIGKILL) before they could
/// remove their own: a process id that no longer exists cannot be writing.
void RemoveDeadWritersTemporaries(const std::string& target)
{
  const std::filesystem::path path(target);
  const std::string prefix = path.filename().string() + ".tmp.";
  std::error_code error;
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  for (const auto& entry : std::filesystem::directory_iterator(folder, error))
  {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0)
      continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (pid > 0 && end && *end == '.' && kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
      std::filesystem::remove(entry.path(), error);
  }
}

/// Closes a descriptor and, unless released, removes the temporary file it belongs to.
class TemporaryFile
{
public:
  explicit TemporaryFile(const std::string& target)
    : Path(target + ".tmp." + std::to_string(getpid()) + ".XXXXXX")
  {
    RemoveDeadWritersTemporaries(target);
    this->Descriptor = mkstemp(&this->Path[0]);
    if (this->Descriptor < 0)
    {
      throw std::runtime_error(SystemError("cannot create a temporary file beside", target));
    }
  }
  ~TemporaryFile()
  {
    if (this->Descriptor >= 0)
    {
      close(this->Descriptor);
    }
    if (!this->Path.empty())
    {
      unlink(this->Path.c_str());
    }
  }
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  void Write(const void* data, std::size_t bytes)
  {
    const char* cursor = static_cast<const char*>(data);
    while (bytes > 0)
    {
      const ssize_t written = write(this->Descriptor, cursor, bytes);
      if (written < 0 && errno == EINTR)
      {
        continue;
      }
      if (written <= 0)
      {
        throw std::runtime_error(SystemError("cannot write", this->Path));
      }
      cursor += written;
      bytes -= static_cast<std::size_t>(written);
    }
  }

  /// Flushes, closes and renames over `target`; afterwards the destructor leaves it alone.
  void Commit(const std::string& target)
  {
    if (fchmod(this->Descriptor, 0644) != 0 || fsync(this->Descriptor) != 0)
    {
      throw std::runtime_error(SystemError("cannot flush", this->Path));
    }
    const int descriptor = this->Descriptor;
    this->Descriptor = -1;
    if (close(descriptor) != 0)
    {
      throw std::runtime_error(SystemError("cannot close", this->Path));
    }
    if (std::rename(this->Path.c_str(), target.c_str()) != 0)
    {
      throw std::runtime_error(SystemError("cannot rename the temporary file to", target));
    }
    this->Path.clear();
  }

private:
  std::string Path;
  int Descriptor = -1;
};

class InputFile
{
public:
  explicit InputFile(const std::string& path)
    : Path(path)
  {
    this->Descriptor = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (this->Descriptor < 0)
    {
      throw std::runtime_error(SystemError("cannot open", path));
    }
    struct stat info;
    if (fstat(this->Descriptor, &info) != 0)
    {
      const std::string message = SystemError("cannot stat", path);
      close(this->Descriptor);
      throw std::runtime_error(message);
    }
    if (!S_ISREG(info.st_mode))
    {
      close(this->Descriptor);
      throw FormatError("'" + path + "' is not a regular file");
    }
    this->Size = static_cast<std::uint64_t>(info.st_size);
  }
  ~InputFile() { close(this->Descriptor); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  std::uint64_t GetSize() const { return this->Size; }

  void Read(void* data, std::size_t bytes)
  {
    char* cursor = static_cast<char*>(data);
    while (bytes > 0)
    {
      const ssize_t got = read(this->Descriptor, cursor, bytes);
      if (got < 0 && errno == EINTR)
      {
        continue;
      }
      if (got < 0)
      {
        throw std::runtime_error(SystemError("cannot read", this->Path));
      }
      if (got == 0)
      {
        throw FormatError("'" + this->Path + "' is truncated: it ended while being read");
      }
      cursor += got;
      bytes -= static_cast<std::size_t>(got);
    }
  }

private:
  std::string Path;
  int Descriptor = -1;
  std::uint64_t Size = 0;
};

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
std::uint64_t ChecksumWords(const std::uint64_t* words, std::size_t count, std::uint64_t hash)
{
  for (std::size_t k = 0; k < count; ++k)
  {
    hash ^= words[k];
    hash *= FnvPrime;
  }
  return hash;
}

//------------------------------------------------------------------------------
void WriteGrid(const SparseGrid& grid, const std::string& path)
{
  static_assert(sizeof(double) == 8, "float64 coefficients");
  const std::string& name = grid.GetValueName();
  if (name.size() > MaxValueNameLength)
  {
    throw std::invalid_argument("value name is longer than " + std::to_string(MaxValueNameLength) +
      " bytes");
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
  std::uint64_t hash = ChecksumWords(words.data(), words.size());

  TemporaryFile file(path);
  file.Write(head.data(), head.size());
  const double* alpha = grid.GetCoefficients();
  for (std::int64_t begin = 0; begin < count; begin += ChunkWords)
  {
    const std::int64_t n = std::min(ChunkWords, count - begin);
    words.resize(static_cast<std::size_t>(n));
    std::memcpy(words.data(), alpha + begin, 8 * n);
    hash = ChecksumWords(words.data(), words.size(), hash);
    file.Write(alpha + begin, 8 * static_cast<std::size_t>(n));
  }
  file.Write(&hash, sizeof(hash));
  file.Commit(path);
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
      " bytes is shorter than the " + std::to_string(HeaderBytes + 8) + "-byte header and checksum");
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
  const auto expected = static_cast<std::uint64_t>(Layout::CountPoints(static_cast<int>(level), boundary));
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
  std::uint64_t hash = ChecksumWords(words.data(), words.size());
  const std::int64_t count = header.NumberOfPoints;

  RequireMemory(8.0 * static_cast<double>(count), where + "its " + std::to_string(count) + " coefficients");
  SparseGrid grid = allocate
    ? SparseGrid(header.Level, header.WorldBounds, header.Boundary, header.ValueName, allocate(count))
    : SparseGrid(header.Level, header.WorldBounds, header.Boundary, header.ValueName);
  double* alpha = grid.GetCoefficients();
  for (std::int64_t begin = 0; begin < count; begin += ChunkWords)
  {
    const std::int64_t n = std::min(ChunkWords, count - begin);
    file.Read(alpha + begin, 8 * static_cast<std::size_t>(n));
    words.resize(static_cast<std::size_t>(n));
    std::memcpy(words.data(), alpha + begin, 8 * n);
    hash = ChecksumWords(words.data(), words.size(), hash);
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
