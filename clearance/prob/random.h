#pragma once
// Counter-based random numbers: every draw is a pure function of (seed, sample index,
// coordinate), so a sample set is identical whatever the number of threads or the order
// in which samples are evaluated.

#include <cstdint>

#include "clearance/util/random.h"

namespace clearance::prob {

/// SplitMix64 (clearance/util/random.h): a bijective 64-bit mixing function.
inline std::uint64_t Mix64(std::uint64_t z) { return SplitMix64(z); }

/// 64 random bits for (seed, index, stream): three chained SplitMix64 rounds.
inline std::uint64_t CounterBits(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return Mix64(Mix64(Mix64(seed) ^ index) + stream * 0xD1B54A32D192ED03ULL);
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

}  // namespace clearance::prob
