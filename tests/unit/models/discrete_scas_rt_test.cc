// Proves DiscreteScas::Step does not allocate: global operator new is counted in this binary.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "clearance/models/discrete_scas.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/qtw_model.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace clearance::models {
namespace {

TEST(DiscreteScasRealTime, StepDoesNotAllocate) {
  DiscreteScas law = DiscreteScas::PiRate(QtwScasConfig("A"), QtwReferenceData().input_names, 100.0);
  auto mh = MakeBuiltinScas("mh1000", "K1");
  DiscreteScas law2 = DiscreteScas::StaticFeedback(dynamic_cast<const StaticFeedbackScas&>(*mh).config(), {"eta_e"}, 100.0);
  SensorInputs s;
  PilotInputs p;
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int k = 0; k < 10000; ++k) {
    s.value[0] = 0.001 * (k % 50);
    s.value[1] = -0.002 * (k % 7);
    p.value[0] = 0.05;
    p.schedule = (k % 91);
    p.flag = (k % 13) == 0;
    sum += law.Step(s, p).command[0] + law2.Step(s, p).command[0];
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace clearance::models
