// The one PRNG (clearance/util/random.h): SplitMix64 against its published reference outputs,
// and the two users of it giving the values they gave before it was shared.
#include <cstdint>
#include <cstring>

#include <gtest/gtest.h>

#include "clearance/prob/random.h"
#include "clearance/util/random.h"
#include "rig/plant_emulator.h"

namespace clearrig::rig {
namespace {

std::uint64_t Bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(SplitMix64, gives_the_reference_sequence_of_splitmix64_seeded_with_zero) {
  // Reference: the first three outputs of Vigna's splitmix64.c with state 0 (the state
  // advances by the golden gamma before each output).
  constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ULL;
  EXPECT_EQ(clearance::SplitMix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(clearance::SplitMix64(kGamma), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(clearance::SplitMix64(2 * kGamma), 0x06C45D188009454FULL);
  static_assert(clearance::SplitMix64(0) == 0xE220A8397B1DCDAFULL, "constexpr");
}

TEST(SplitMix64, prob_counter_draws_are_unchanged_by_the_shared_mixer) {
  // Golden values printed by clearance/prob/random.h as of 293d66e (its own copy of the mixer).
  EXPECT_EQ(clearance::prob::CounterBits(1, 2, 3), 0x841DFE7B8EC8D37DULL);
  EXPECT_EQ(Bits(clearance::prob::CounterUniform(2026, 7, 1)), Bits(0x1.259322aba300ap-1));
  EXPECT_EQ(clearance::prob::Mix64(12345), clearance::SplitMix64(12345));
}

TEST(PlantNoise, sensor_noise_variates_are_bit_identical_to_the_plant_emulators_own_copy) {
  // Golden values printed by rig/plant_emulator.cc as of 293d66e (its own SplitMix copy), same
  // toolchain and libm: a stored noisy run stays bit-identical with the shared mixer.
  EXPECT_EQ(Bits(NormalVariate(1, 0, 0)), 0xBFD0095261A1DDDBULL);
  EXPECT_EQ(Bits(NormalVariate(7, 5, 1)), 0xBFE7423D82FD2519ULL);
  EXPECT_EQ(Bits(NormalVariate(2026, 8100, 3)), 0x3FE877FE0C7DA80CULL);
  EXPECT_EQ(Bits(NormalVariate(0, 123456789, 15)), 0xBFE625543C2C3422ULL);
}

}  // namespace
}  // namespace clearrig::rig
