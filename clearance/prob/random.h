#pragma once
// Counter-based random numbers: every draw is a pure function of (seed, sample index,
// coordinate), so a sample set is identical whatever the number of threads or the order
// in which samples are evaluated. Defined in clearance/util/random.h (the parameter space's
// Draw in results/ needs them); prob:: keeps its names.

#include <cstdint>

#include "clearance/util/random.h"

namespace clearance::prob {

/// SplitMix64 (clearance/util/random.h): a bijective 64-bit mixing function.
inline std::uint64_t Mix64(std::uint64_t z) { return SplitMix64(z); }

using clearance::CounterBits;
using clearance::CounterUniform;
using clearance::NormalCdf;
using clearance::NormalQuantile;

}  // namespace clearance::prob
