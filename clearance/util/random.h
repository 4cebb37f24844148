#pragma once
// The project's one pseudo-random mixer. Every random draw of ClearRig (the probabilistic
// methods' counter-based samples, the rig's sensor noise) is built on SplitMix64, so a draw is
// a pure function of its seed and counters: identical whatever the thread count, shard or
// transport.

#include <cstdint>

namespace clearance {

/// SplitMix64 output function (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014; Vigna's splitmix64.c): adds the golden gamma 0x9E3779B97F4A7C15,
/// then the variant-13 finalizer. A bijection of the 64-bit integers; SplitMix64(0) is
/// 0xE220A8397B1DCDAF, the first output of splitmix64 seeded with 0. Real-time safe.
constexpr std::uint64_t SplitMix64(std::uint64_t z) noexcept {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace clearance
