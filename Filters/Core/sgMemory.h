/**
 * @file sgMemory.h
 * @brief Refuses allocations that cannot fit before they are attempted.
 */
#ifndef sgMemory_h
#define sgMemory_h

#include <cstdint>
#include <stdexcept>
#include <string>

namespace sparsegrid
{

/// Thrown when a request needs more memory than the machine has available.
class OutOfMemory : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Bytes this process may still allocate: MemAvailable from /proc/meminfo, or the value of the
/// environment variable SPARSEGRID_MEMORY_LIMIT (bytes) when that is set and smaller.
std::int64_t AvailableMemory();

/// "1.50 GB" style rendering of a byte count.
std::string FormatBytes(double bytes);

/// @throws OutOfMemory naming `what` and both byte counts when `bytes` exceeds AvailableMemory().
void RequireMemory(double bytes, const std::string& what);

} // namespace sparsegrid

#endif
