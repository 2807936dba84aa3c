#include "sgMemory.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

namespace sparsegrid
{

//------------------------------------------------------------------------------
std::int64_t AvailableMemory()
{
  std::int64_t available = -1;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::int64_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
  {
    if (key == "MemAvailable:")
    {
      available = kib * 1024;
      break;
    }
  }
  if (available < 0)
  {
    available = static_cast<std::int64_t>(sysconf(_SC_AVPHYS_PAGES)) * sysconf(_SC_PAGESIZE);
  }
  if (const char* limit = std::getenv("SPARSEGRID_MEMORY_LIMIT"))
  {
    char* end = nullptr;
    const long long value = std::strtoll(limit, &end, 10);
    if (end != limit && *end == '\0' && value >= 0 && value < available)
    {
      available = value;
    }
  }
  return available;
}

//------------------------------------------------------------------------------
std::string FormatBytes(double bytes)
{
  const char* units[] = { "B", "KB", "MB", "GB", "TB", "PB", "EB" };
  int u = 0;
  while (bytes >= 1000.0 && u < 6)
  {
    bytes /= 1000.0;
    ++u;
  }
  char text[64];
  std::snprintf(text, sizeof(text), u == 0 ? "%.0f %s" : "%.2f %s", bytes, units[u]);
  return text;
}

//------------------------------------------------------------------------------
void RequireMemory(double bytes, const std::string& what)
{
  const std::int64_t available = AvailableMemory();
  if (bytes > static_cast<double>(available))
  {
    std::ostringstream message;
    message << what << " needs " << FormatBytes(bytes) << " (" << std::llround(bytes)
            << " bytes) but only " << FormatBytes(static_cast<double>(available))
            << " are available";
    throw OutOfMemory(message.str());
  }
}

//------------------------------------------------------------------------------
void AdviseHugePages(const void* data, std::size_t bytes)
{
#ifdef __linux__
  constexpr std::uintptr_t HugePage = std::uintptr_t(2) << 20;
  if (!data || bytes < 2 * HugePage)
    return;
  const std::uintptr_t begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + HugePage - 1) & ~(HugePage - 1);
  const std::uintptr_t last = (begin + bytes) & ~(HugePage - 1);
  if (last <= first)
    return;
  void* start = reinterpret_cast<void*>(first);
  // Results are ignored on purpose: a refused hint leaves the memory as it was.
  madvise(start, last - first, MADV_HUGEPAGE);
#ifndef MADV_COLLAPSE
  constexpr int MADV_COLLAPSE = 25; // Linux 6.1's value; glibc 2.36's headers lack the name
#endif
  madvise(start, last - first, MADV_COLLAPSE);
#else
  (void)data;
  (void)bytes;
#endif
}

} // namespace sparsegrid
