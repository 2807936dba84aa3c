#include "sgFiles.h"

#include "sgMemory.h"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sparsegrid
{

//------------------------------------------------------------------------------
std::string SystemError(const std::string& what, const std::string& path)
{
  return what + " '" + path + "': " + std::strerror(errno);
}

namespace
{
/// Removes the temporaries `<target>.tmp.<pid>.*` of writers that died (SIGKILL) before they could
/// remove their own: a process id that no longer exists cannot be writing.
void RemoveDeadWritersTemporaries(const std::string& target)
{
  const std::filesystem::path path(target);
  const std::string prefix = path.filename().string() + ".tmp.";
  std::error_code error;
  const std::filesystem::path folder =
    path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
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
} // namespace

//------------------------------------------------------------------------------
AtomicFile::AtomicFile(const std::string& target)
  : Target(target)
  , Path(target + ".tmp." + std::to_string(getpid()) + ".XXXXXX")
{
  RemoveDeadWritersTemporaries(target);
  this->Descriptor = mkstemp(&this->Path[0]);
  if (this->Descriptor < 0)
  {
    throw std::runtime_error(SystemError("cannot create a temporary file beside", target));
  }
}

//------------------------------------------------------------------------------
AtomicFile::~AtomicFile()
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

//------------------------------------------------------------------------------
void AtomicFile::Write(const void* data, std::size_t bytes)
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

//------------------------------------------------------------------------------
void AtomicFile::Commit()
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
  if (std::rename(this->Path.c_str(), this->Target.c_str()) != 0)
  {
    throw std::runtime_error(SystemError("cannot rename the temporary file to", this->Target));
  }
  this->Path.clear();
}

//------------------------------------------------------------------------------
InputFile::InputFile(const std::string& path)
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

//------------------------------------------------------------------------------
InputFile::~InputFile()
{
  close(this->Descriptor);
}

//------------------------------------------------------------------------------
void InputFile::Read(void* data, std::size_t bytes)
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

//------------------------------------------------------------------------------
std::string ExactReal(double value)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.17e", value);
  return text;
}

//------------------------------------------------------------------------------
std::string FileStart(const std::string& path, std::size_t bytes)
{
  std::ifstream file(path, std::ios::binary);
  std::string start(bytes, '\0');
  file.read(&start[0], static_cast<std::streamsize>(bytes));
  start.resize(static_cast<std::size_t>(file.gcount()));
  return start;
}

//------------------------------------------------------------------------------
std::string ReadWholeFile(const std::string& path)
{
  InputFile file(path);
  RequireMemory(static_cast<double>(file.GetSize()), "reading '" + path + "'");
  std::string bytes(static_cast<std::size_t>(file.GetSize()), '\0');
  file.Read(&bytes[0], bytes.size());
  return bytes;
}

//------------------------------------------------------------------------------
TokenReader::TokenReader(const std::string& text, std::string where)
  : Text(text)
  , Location(std::move(where))
{
}

//------------------------------------------------------------------------------
bool TokenReader::AtEnd()
{
  while (this->Position < this->Text.size() &&
    std::isspace(static_cast<unsigned char>(this->Text[this->Position])))
  {
    ++this->Position;
  }
  return this->Position == this->Text.size();
}

//------------------------------------------------------------------------------
std::string TokenReader::Next(const std::string& what)
{
  return std::string(this->NextView(what));
}

//------------------------------------------------------------------------------
std::string_view TokenReader::NextView(const std::string& what)
{
  if (this->AtEnd())
  {
    throw FormatError(this->Location + "truncated: the file ended before " + what);
  }
  const std::size_t begin = this->Position;
  while (this->Position < this->Text.size() &&
    !std::isspace(static_cast<unsigned char>(this->Text[this->Position])))
  {
    ++this->Position;
  }
  return std::string_view(this->Text).substr(begin, this->Position - begin);
}

namespace
{
std::string Shown(std::string_view token)
{
  std::string shown;
  for (char c : token.substr(0, 40))
    shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  return "'" + shown + (token.size() > 40 ? "...'" : "'");
}
} // namespace

//------------------------------------------------------------------------------
std::int64_t TokenReader::NextInteger(const std::string& what, std::int64_t lo, std::int64_t hi)
{
  const std::string_view token = this->NextView(what);
  std::int64_t value = 0;
  const char* end = token.data() + token.size();
  const auto parsed = std::from_chars(token.data(), end, value);
  if (parsed.ptr != end || parsed.ec != std::errc())
  {
    throw FormatError(this->Location + what + " must be an integer, got " + Shown(token));
  }
  if (value < lo || value > hi)
  {
    throw FormatError(this->Location + what + " is " + std::to_string(value) + ", outside [" +
      std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

//------------------------------------------------------------------------------
double TokenReader::NextReal(const std::string& what)
{
  const std::string_view token = this->NextView(what);
  // from_chars: the C locale's syntax whatever the process locale (Qt may set one).
  double value = 0.0;
  const char* begin = token.data() + (token.size() > 1 && token[0] == '+' ? 1 : 0);
  const char* end = token.data() + token.size();
  const auto parsed = std::from_chars(begin, end, value);
  if (parsed.ptr != end || parsed.ec != std::errc())
  {
    throw FormatError(this->Location + what + " must be a number, got " + Shown(token));
  }
  return value;
}

} // namespace sparsegrid
