// Single-thread evaluation throughput of one build of the core, for comparing instruction sets.
//
//   BenchEvaluate-<variant> LEVEL POINTS REPEAT
//
// Builds the level-LEVEL interpolant of the tests' smooth bump (unit cube, no boundary), evaluates
// it at POINTS uniformly random points REPEAT times on one thread and prints one JSON line: the
// variant, the extensions it was compiled for, the time of every evaluation and a checksum of the
// values (the variants must agree). CMake builds one executable per variant, each over its own
// compilation of the core's sources (Testing/Performance/CMakeLists.txt); bench_core.py runs them.
#include "ReferenceEvaluator.h"
#include "sgEvaluator.h"
#include "sgSparseGrid.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

using namespace sparsegrid;

namespace
{
// The extensions the compiler may use in this variant, named as in /proc/cpuinfo.
std::string CompiledExtensions()
{
  std::string names;
  auto add = [&](const char* name)
  { names += (names.empty() ? "\"" : ", \"") + std::string(name) + "\""; };
#ifdef __SSE4_2__
  add("sse4_2");
#endif
#ifdef __AVX__
  add("avx");
#endif
#ifdef __AVX2__
  add("avx2");
#endif
#ifdef __FMA__
  add("fma");
#endif
#ifdef __BMI2__
  add("bmi2");
#endif
#ifdef __AVX512F__
  add("avx512f");
#endif
#ifdef __AVX512BW__
  add("avx512bw");
#endif
#ifdef __AVX512VL__
  add("avx512vl");
#endif
#ifdef __AVX512DQ__
  add("avx512dq");
#endif
  return "[" + names + "]";
}

long Argument(const char* text, long min, long max)
{
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || value < min || value > max)
  {
    throw std::invalid_argument(std::string("bad argument '") + text + "'");
  }
  return value;
}
} // namespace

int main(int argc, char** argv)
{
  long level, count, repeat;
  try
  {
    if (argc != 4)
    {
      throw std::invalid_argument("three arguments expected");
    }
    level = Argument(argv[1], 1, 16);
    count = Argument(argv[2], 1, 1L << 30);
    repeat = Argument(argv[3], 1, 1000);
  }
  catch (const std::invalid_argument& error)
  {
    std::fprintf(stderr, "%s\nusage: %s LEVEL POINTS REPEAT\n", error.what(), argv[0]);
    return 2;
  }

  const SparseGrid grid = SparseGrid::FromFunction(static_cast<int>(level), reference::SmoothBump);
  const Evaluator evaluator(grid, 0.0, 1);
  const std::vector<double> xyz = reference::RandomPoints(count, 7);
  // Written once before timing, so no evaluation pays for first-touch page faults.
  std::vector<double> values(count, 0.0);
  std::string seconds;
  for (long r = 0; r < repeat; ++r)
  {
    const auto start = std::chrono::steady_clock::now();
    evaluator.Evaluate(xyz.data(), count, values.data());
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    char text[32];
    std::snprintf(text, sizeof(text), "%s%.9g", r ? ", " : "", elapsed.count());
    seconds += text;
  }
  double checksum = 0.0;
  for (const double v : values)
  {
    checksum += v;
  }
  std::printf("{\"variant\": \"%s\", \"extensions\": %s, \"level\": %ld, \"grid_points\": %lld, "
              "\"points\": %ld, \"seconds\": [%s], \"checksum\": %.17g}\n",
    SPARSEGRID_BENCH_VARIANT, CompiledExtensions().c_str(), level,
    static_cast<long long>(grid.GetNumberOfPoints()), count, seconds.c_str(), checksum);
  return 0;
}
