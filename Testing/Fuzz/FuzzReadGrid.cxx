// libFuzzer target: any bytes as a .sgrid file. The reader must return a grid or throw a
// std::exception; anything else (a crash, a sanitizer report, a hang) is a bug.
#include "sgFormat.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string path = "/tmp/sgfuzz-read-" + std::to_string(getpid()) + ".sgrid";
  if (FILE* file = std::fopen(path.c_str(), "wb"))
  {
    std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  try
  {
    const sparsegrid::SparseGrid grid = sparsegrid::ReadGrid(path);
    (void)grid.GetNumberOfPoints();
  }
  catch (const std::exception&)
  {
  }
  return 0;
}
