/**
 * @file sgFiles.h
 * @brief Files as every reader and writer of the project handles them: atomic writes, checked
 * reads.
 */
#ifndef sgFiles_h
#define sgFiles_h

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace sparsegrid
{

/// Thrown for a file that is not valid in its format; the message names the file and the defect.
class FormatError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// "<what> '<path>': <strerror(errno)>".
std::string SystemError(const std::string& what, const std::string& path);

/// A file written beside `target` and renamed over it by Commit(), so a failed or killed writer
/// leaves the previous file intact; without Commit() the destructor removes it.
class AtomicFile
{
public:
  /// @throws std::runtime_error naming the target when the temporary file cannot be created.
  explicit AtomicFile(const std::string& target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const void* data, std::size_t bytes);
  void Write(const std::string& text) { this->Write(text.data(), text.size()); }

  /// Flushes to disk, closes and renames over the target.
  void Commit();

private:
  std::string Target;
  std::string Path;
  int Descriptor = -1;
};

/// A regular file opened for reading; errors name the path.
class InputFile
{
public:
  /// @throws std::runtime_error when it cannot be opened, FormatError when it is not a regular
  /// file.
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  std::uint64_t GetSize() const { return this->Size; }

  /// Reads exactly `bytes`. @throws FormatError when the file ends first.
  void Read(void* data, std::size_t bytes);

private:
  std::string Path;
  int Descriptor = -1;
  std::uint64_t Size = 0;
};

/// Whitespace-separated tokens of a text file, with errors that name the file and the field.
class TokenReader
{
public:
  /// `where` starts every message (for example "'grid.sgpp': ").
  TokenReader(const std::string& text, std::string where);

  /// @throws FormatError "... ended before <what>" at the end of the text.
  std::string Next(const std::string& what);
  /// A decimal integer in [lo, hi]. @throws FormatError naming `what` otherwise.
  std::int64_t NextInteger(const std::string& what, std::int64_t lo, std::int64_t hi);
  /// A real number in C syntax (NaN and infinity included: the caller decides).
  double NextReal(const std::string& what);
  bool AtEnd();
  /// Bytes not read yet (an upper bound on what the rest can hold).
  std::size_t Remaining() const { return this->Text.size() - this->Position; }
  const std::string& Where() const { return this->Location; }

private:
  std::string_view NextView(const std::string& what);

  const std::string& Text;
  std::string Location;
  std::size_t Position = 0;
};

/// `value` as %.17e writes it (as Tasmanian does): read back, the same double.
std::string ExactReal(double value);

/// Up to `bytes` first bytes of a file; empty when it cannot be read (for CanReadFile checks).
std::string FileStart(const std::string& path, std::size_t bytes);

/// The whole file, after checking that it fits in memory.
/// @throws as InputFile, and OutOfMemory (sgMemory.h) for a file larger than the memory available.
std::string ReadWholeFile(const std::string& path);

} // namespace sparsegrid

#endif
