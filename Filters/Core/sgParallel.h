/**
 * @file sgParallel.h
 * @brief Static partition of an index range over threads; the partition never changes a result.
 */
#ifndef sgParallel_h
#define sgParallel_h

#include <algorithm>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace sparsegrid
{

/// The most threads a request may name.
constexpr int MaxThreads = 1024;

/// Thread count used for a request of `threads` (0 means one per hardware thread).
/// @throws std::invalid_argument outside 0..MaxThreads.
inline int ResolveThreads(int threads)
{
  if (threads < 0 || threads > MaxThreads)
  {
    throw std::invalid_argument("the thread count must be within 0 (one per core).." +
      std::to_string(MaxThreads) + ", got " + std::to_string(threads));
  }
  if (threads > 0)
  {
    return threads;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls work(begin, end) on `threads` contiguous chunks of [0, count); ranges shorter than `grain`
/// per thread use fewer threads. The first exception thrown by a chunk is rethrown here.
template <typename Work>
void ParallelFor(std::int64_t count, int threads, std::int64_t grain, Work&& work)
{
  if (count <= 0)
  {
    return;
  }
  const std::int64_t byGrain = std::max<std::int64_t>(1, count / std::max<std::int64_t>(1, grain));
  const int used = static_cast<int>(std::min<std::int64_t>(ResolveThreads(threads), byGrain));
  if (used == 1)
  {
    work(std::int64_t(0), count);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(used);
  for (int t = 0; t < used; ++t)
  {
    const std::int64_t begin = count * t / used;
    const std::int64_t end = count * (t + 1) / used;
    pool.emplace_back(
      [&, t, begin, end]
      {
        try
        {
          work(begin, end);
        }
        catch (...)
        {
          errors[t] = std::current_exception();
        }
      });
  }
  for (auto& thread : pool)
  {
    thread.join();
  }
  for (auto& error : errors)
  {
    if (error)
    {
      std::rethrow_exception(error);
    }
  }
}

} // namespace sparsegrid

#endif
