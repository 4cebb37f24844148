// Proves the rig's real-time step methods allocate nothing: global operator new is counted in
// this binary. The run is a full lockstep flight of PlantEmulator and ScasStepper (the order
// rig-plant and rig-scas use) with noise, delays, limits and one fault of every kind on, so every
// branch of the step code that a campaign can switch on is exercised while counting.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/plant_emulator.h"
#include "rig/scas_stepper.h"
#include "rig/test_point.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace clearrig::rig {
namespace {

RunConfig NoisyFaultyQtwRun(uint64_t steps) {
  auto model = clearance::models::MakeBuiltinModel("qtw");
  auto scas = clearance::models::MakeBuiltinScas("qtw", "baseline");
  const auto& pi = dynamic_cast<const clearance::models::PiRateScas&>(*scas);
  RunConfig c = PointConfig(*model, pi, model->OperatingPoint("15"), "15");
  c.plant_rate_hz = 1000.0;
  c.frame_divider = 2;
  c.num_steps = steps;
  c.noise_seed = 2026;
  c.manoeuvre.kind = ManoeuvreKind::kDoublet;
  c.manoeuvre.amplitude_rad = 0.05;
  c.manoeuvre.start_s = 0.1;
  c.manoeuvre.duration_s = 0.5;
  c.sensors.assign(static_cast<std::size_t>(c.model.num_outputs()), SensorModel{});
  for (auto& s : c.sensors) s = SensorModel{0.001, 0.0001, 0.0001, 2};
  c.actuators.assign(static_cast<std::size_t>(c.model.num_inputs()), ActuatorModel{-80.0, 80.0, 400.0});
  c.faults.push_back(FaultSpec{FaultKind::kSensorFreeze, c.q_output, 300, 400, 0.0});
  c.faults.push_back(FaultSpec{FaultKind::kSensorBiasStep, c.theta_output, 500, 0, 0.001});
  c.faults.push_back(FaultSpec{FaultKind::kActuatorLoss, 0, 600, 900, 0.5});
  c.faults.push_back(FaultSpec{FaultKind::kFrameDrop, 0, 1000, 1010, 0.0});
  c.faults.push_back(FaultSpec{FaultKind::kFrameDelay, 0, 1200, 1400, 3.0});
  c.faults.push_back(FaultSpec{FaultKind::kSensorDropout, c.theta_output, 1600, 1650, 0.0});
  c.faults.push_back(FaultSpec{FaultKind::kActuatorStuck, 1, 1800, 2000, 0.0});
  return c;
}

TEST(RigRealTime, plant_and_scas_steps_of_a_lockstep_flight_allocate_nothing) {
  const RunConfig c = NoisyFaultyQtwRun(3000);
  PlantEmulator plant;
  plant.Configure(c);  // setup: may allocate
  ScasStepper scas;
  scas.Configure(c);
  PilotSample pilot;
  SensorSample s;
  uint64_t frames = 0;
  double theta_peak = 0.0;
  const long before = g_allocations.load();
  while (!plant.done()) {
    bool changed = false;
    pilot = plant.Pilot(changed);
    plant.Measure(s);
    if (plant.PublishesFrame()) {
      const ActuatorSample a = scas.Step(s, pilot);
      plant.Command(a.u_cmd);
      ++frames;
    }
    theta_peak = std::max(theta_peak, std::abs(s.y[static_cast<std::size_t>(c.theta_output)]));
    ASSERT_TRUE(plant.Advance());
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0);
  // The flight was not trivial: frames went out (minus the dropped ones) and the doublet moved
  // the attitude.
  EXPECT_EQ(frames, 1500u - 5u);
  EXPECT_GT(theta_peak, 0.005);
}

TEST(RigRealTime, the_counter_sees_an_allocation) {
  // The test above can fail: the same counter sees an allocation made here.
  const long before = g_allocations.load();
  auto* v = new std::vector<double>(16);
  const long seen = g_allocations.load() - before;
  delete v;
  EXPECT_GE(seen, 2);  // the vector object and its buffer
}

}  // namespace
}  // namespace clearrig::rig
