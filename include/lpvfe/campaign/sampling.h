#pragma once
// Deterministic random draws of a campaign: every draw is a pure function of (campaign seed, case index,
// stream), so case i gets the same factors whichever worker runs it, in whatever order, on any number of
// threads or MPI ranks. No generator state is shared between cases.
//
// The distributions are computed here from raw 64-bit words (not with <random>'s distributions, whose
// algorithms the C++ standard leaves to the library), so a campaign's factors do not change with the
// standard library either.
#include <cstdint>

namespace lpvfe::campaign {

// splitmix64's finaliser: a bijective mix of 64 bits.
std::uint64_t mix64(std::uint64_t x);

// The k-th 64-bit word of stream `stream` of case `case_index` under `seed`.
std::uint64_t drawWord(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream, std::uint64_t k);

// A uniform double in (0, 1) (never 0 or 1, so log and inverse CDFs are finite).
double drawUniform01(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream, std::uint64_t k = 0);

// A standard normal (Box-Muller on words k = 0 and 1 of the stream).
double drawStandardNormal(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream);

// A 32-bit seed for a scenario's own generators (road, sensor noise), from the same function.
unsigned drawSeed(std::uint64_t seed, std::uint64_t case_index, std::uint64_t stream);

}  // namespace lpvfe::campaign
