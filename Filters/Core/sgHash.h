/**
 * @file sgHash.h
 * @brief FNV-1a over 64-bit words: the .sgrid checksum and the renderer's change detection.
 *
 * Per word w: h ^= w, h *= 0x100000001b3, starting from 0xcbf29ce484222325. One word at a time
 * (not byte-wise FNV-1a): cheap, and enough to notice a changed file, frame or depth buffer.
 */
#ifndef sgHash_h
#define sgHash_h

#include <cstddef>
#include <cstdint>

namespace sparsegrid
{

constexpr std::uint64_t HashStart = 0xcbf29ce484222325ULL;

/// `hash` continued by one word.
constexpr std::uint64_t HashWord(std::uint64_t hash, std::uint64_t word)
{
  return (hash ^ word) * 0x100000001b3ULL;
}

/// `hash` continued by `count` words.
inline std::uint64_t HashWords(
  const std::uint64_t* words, std::size_t count, std::uint64_t hash = HashStart)
{
  for (std::size_t k = 0; k < count; ++k)
    hash = HashWord(hash, words[k]);
  return hash;
}

} // namespace sparsegrid

#endif
