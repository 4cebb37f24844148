#pragma once
// The project's one pseudo-random mixer. Every random draw of ClearRig (the probabilistic
// methods' counter-based samples, the rig's sensor noise) is built on SplitMix64, so a draw is
// a pure function of its seed and counters: identical whatever the thread count, shard or
// transport. The counter-based uniforms and the standard normal CDF and quantile that turn them
// into draws (results::ParameterSpace::Draw, prob::) live here too.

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

/// 64 random bits for (seed, index, stream): three chained SplitMix64 rounds.
inline std::uint64_t CounterBits(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ index) + stream * 0xD1B54A32D192ED03ULL);
}

/// A uniform double in the open interval (0, 1) for (seed, index, stream); never 0 or 1.
inline double CounterUniform(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return (static_cast<double>(CounterBits(seed, index, stream) >> 11) + 0.5) * 0x1.0p-53;
}

/// Standard normal CDF Phi(x) = erfc(-x / sqrt 2) / 2.
double NormalCdf(double x);

/// Standard normal quantile Phi^-1(p) for p in (0, 1): Acklam's rational approximation
/// (relative error 1.2e-9) refined by one Halley step on erfc, giving near machine precision.
/// Returns -inf / +inf for p = 0 / 1 and NaN outside [0, 1].
double NormalQuantile(double p);

}  // namespace clearance
