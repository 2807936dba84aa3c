/**
 * @file sgMemory.h
 * @brief Refuses allocations that cannot fit before they are attempted, and asks for huge pages
 * where the evaluators read large arrays at random.
 */
#ifndef sgMemory_h
#define sgMemory_h

#include <cstddef>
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

/// Asks Linux to back the whole 2 MiB pages inside [data, data + bytes) with transparent huge
/// pages, now (MADV_COLLAPSE, Linux 6.1) and for pages faulted later (MADV_HUGEPAGE). The values
/// stay as they are. Evaluation reads coefficients and tree nodes all over arrays of tens of MB,
/// where most reads on 4 KiB pages miss the TLB; a level-14 grid's direct frame measured 1.3x
/// faster. A hint only: it does nothing under 4 MiB, elsewhere than Linux, or where the kernel
/// refuses (older kernels, THP set to "never").
void AdviseHugePages(const void* data, std::size_t bytes);

} // namespace sparsegrid

#endif
