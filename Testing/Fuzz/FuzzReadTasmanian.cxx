// libFuzzer target: any bytes as a Tasmanian grid file (ASCII or binary). The reader must return a
// grid or throw a std::exception; anything else is a bug.
#include "sgTasmanian.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  // Embeddings the reader accepts are allocated: keep them within the fuzzer's memory.
  setenv("SPARSEGRID_MEMORY_LIMIT", "268435456", 1);
  try
  {
    const sparsegrid::SparseGrid result =
      sparsegrid::FromTasmanian(std::string(reinterpret_cast<const char*>(data), size), "v", "");
    (void)result.GetNumberOfPoints();
  }
  catch (const std::exception&)
  {
  }
  return 0;
}
