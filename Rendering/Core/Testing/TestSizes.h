// Image sizes for the pixel-order tests: squares, powers of two, 1 x N, primes, random.
#ifndef TestSizes_h
#define TestSizes_h

#include <random>
#include <utility>
#include <vector>

inline std::vector<std::pair<int, int>> TestSizes()
{
  std::vector<std::pair<int, int>> sizes = { { 1, 1 }, { 1, 2 }, { 2, 1 }, { 1, 97 }, { 97, 1 },
    { 2, 2 }, { 3, 3 }, { 64, 64 }, { 55, 55 }, { 100, 75 }, { 13, 31 }, { 128, 1 }, { 257, 3 },
    { 31, 64 }, { 16, 16 } };
  std::mt19937 engine(42);
  std::uniform_int_distribution<int> side(1, 140);
  for (int k = 0; k < 25; ++k)
    sizes.emplace_back(side(engine), side(engine));
  return sizes;
}

#endif
