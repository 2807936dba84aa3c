// Replays files through a fuzz target without libFuzzer: every file of the directories given on
// the command line goes to LLVMFuzzerTestOneInput once. A crash fails the test; returning passes.
#include <cstdint>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv)
{
  int replayed = 0;
  for (int a = 1; a < argc; ++a)
  {
    DIR* dir = opendir(argv[a]);
    if (!dir)
    {
      std::fprintf(stderr, "cannot open %s\n", argv[a]);
      return 1;
    }
    while (dirent* entry = readdir(dir))
    {
      if (entry->d_name[0] == '.')
        continue;
      std::ifstream in(std::string(argv[a]) + "/" + entry->d_name, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++replayed;
    }
    closedir(dir);
  }
  std::printf("replayed %d inputs\n", replayed);
  return replayed > 0 ? 0 : 1;
}
