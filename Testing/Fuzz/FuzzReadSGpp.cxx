// libFuzzer target: any bytes as an SG++ grid file and surplus file (split at the first zero byte).
// The reader must return a grid or throw a std::exception; anything else is a bug.
#include "sgSGpp.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  // Embeddings the reader accepts are allocated: keep them within the fuzzer's memory.
  setenv("SPARSEGRID_MEMORY_LIMIT", "268435456", 1);
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t split = bytes.find('\0');
  const std::string grid = bytes.substr(0, split);
  const std::string surpluses = split == std::string::npos ? "" : bytes.substr(split + 1);
  try
  {
    const sparsegrid::SparseGrid result =
      sparsegrid::FromSGpp(grid, sparsegrid::ParseSGppSurpluses(surpluses, ""), "v", "");
    (void)result.GetNumberOfPoints();
  }
  catch (const std::exception&)
  {
  }
  return 0;
}
