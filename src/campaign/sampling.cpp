#include "lpvfe/campaign/sampling.h"

#include <cmath>

namespace lpvfe::campaign {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t drawWord(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream, std::uint64_t k) {
  // Each argument goes through the mix before the next is folded in, so (seed, i, s, k) and a permutation
  // of them give unrelated words.
  std::uint64_t x = mix64(seed);
  x = mix64(x ^ case_index);
  x = mix64(x ^ (stream * 0xd1b54a32d192ed03ULL));
  return mix64(x ^ (k * 0x8cb92ba72f3d8dd7ULL));
}

double drawUniform01(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream, std::uint64_t k) {
  // The top 53 bits, offset by half a step: (j + 0.5) 2^-53 for j in [0, 2^53), strictly inside (0, 1).
  const std::uint64_t j = drawWord(seed, case_index, stream, k) >> 11;
  return (static_cast<double>(j) + 0.5) * 0x1.0p-53;
}

double drawStandardNormal(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream) {
  const double u1 = drawUniform01(seed, case_index, stream, 0);
  const double u2 = drawUniform01(seed, case_index, stream, 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

unsigned drawSeed(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream) {
  return static_cast<unsigned>(drawWord(seed, case_index, stream, 0) >> 32);
}

}  // namespace lpvfe::campaign
