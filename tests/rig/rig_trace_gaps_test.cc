// TraceGaps: when a recording assembled from trace blocks is a complete record of the steps the
// plant flew (issue 24). The complete reference is the offline simulation (every frame, answer
// and pilot command by construction); each test removes what a slow driver could lose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "rig/recording.h"
#include "tests/rig/rig_fixture.h"

using namespace clearrig;

namespace {

rig::Recording Complete(uint64_t steps = 300, int divider = 1) {
  rig::RunConfig c = test::QtwPoint("15", steps);
  c.frame_divider = divider;
  c.manoeuvre.kind = rig::ManoeuvreKind::kSweep;  // a pilot command every step
  c.manoeuvre.start_s = 0.05;
  c.manoeuvre.duration_s = 0.2;
  c.manoeuvre.f0_hz = 0.5;
  c.manoeuvre.f1_hz = 5.0;
  return rig::SimulateOffline(c);
}

TEST(TraceGaps, the_offline_run_is_complete) {
  const rig::Recording r = Complete();
  ASSERT_EQ(r.sensors.size(), 300u);
  EXPECT_EQ(rig::TraceGaps(r, 300), "");
  EXPECT_EQ(rig::TraceGaps(Complete(301, 4), 301), "");  // frames at 0, 4, ..., 300: 76 frames
  EXPECT_EQ(Complete(301, 4).sensors.size(), 76u);
}

TEST(TraceGaps, a_missing_tail_of_sensor_frames_is_named_with_its_range) {
  rig::Recording r = Complete();
  r.sensors.resize(138);
  r.actuators.resize(138);
  EXPECT_EQ(rig::TraceGaps(r, 300), "sensor frames of steps 138..299 missing (138 of 300 present)");
}

TEST(TraceGaps, a_hole_in_the_middle_is_named_and_divided_runs_count_only_their_frames) {
  rig::Recording r = Complete(301, 4);
  // frames 10..19 are steps 40..76
  r.sensors.erase(r.sensors.begin() + 10, r.sensors.begin() + 20);
  r.actuators.erase(r.actuators.begin() + 10, r.actuators.begin() + 20);
  EXPECT_EQ(rig::TraceGaps(r, 301), "sensor frames of steps 40..76 missing (66 of 76 present)");
}

TEST(TraceGaps, frames_beyond_the_steps_flown_or_repeated_are_refused) {
  rig::Recording r = Complete();
  EXPECT_NE(rig::TraceGaps(r, 200).find("beyond the 200 steps"), std::string::npos);
  r.sensors.insert(r.sensors.begin() + 5, r.sensors[5]);
  EXPECT_NE(rig::TraceGaps(r, 300).find("out of order or repeated"), std::string::npos);
}

TEST(TraceGaps, missing_answers_are_named_and_only_a_diverged_run_may_lack_the_last) {
  rig::Recording r = Complete();
  r.actuators.erase(r.actuators.begin() + 50, r.actuators.begin() + 53);
  EXPECT_EQ(rig::TraceGaps(r, 300), "actuator frames answering steps 50..52 missing (297 of 300 answers present)");
  rig::Recording d = Complete();
  d.actuators.pop_back();
  EXPECT_EQ(rig::TraceGaps(d, 300), "actuator frames answering step 299 missing (299 of 300 answers present)");
  EXPECT_EQ(rig::TraceGaps(d, 300, /*final_answer=*/false), "");
}

TEST(TraceGaps, a_lost_pilot_command_is_named_with_the_frame_that_needs_it) {
  rig::Recording r = Complete();
  ASSERT_GT(r.pilots.size(), 100u);  // the sweep changes the command every step
  const uint64_t lost = r.pilots[100].step;
  r.pilots.erase(r.pilots.begin() + 100);
  EXPECT_EQ(rig::TraceGaps(r, 300), "pilot command of step " + std::to_string(lost) + " (named by the sensor frame of step " +
                                        std::to_string(lost) + ") missing");
}

TEST(TraceGaps, frames_an_injected_frame_drop_withholds_are_not_missing) {
  rig::RunConfig c = test::QtwPoint("15", 300);
  rig::FaultSpec f;
  f.kind = rig::FaultKind::kFrameDrop;
  f.start_step = 100;
  f.end_step = 150;
  c.faults.push_back(f);
  const rig::Recording r = rig::SimulateOffline(c);
  ASSERT_EQ(r.sensors.size(), 250u);
  EXPECT_EQ(rig::TraceGaps(r, 300), "");
}

// ClockOffset: frames written on the plant's clock, answers on a SCAS clock theta ahead (or
// behind); true write times T_k of frame k, answer latency L_k, next frame G_k later.
TEST(ClockOffset, lockstep_bounds_are_the_causal_interval_around_the_true_offset) {
  for (const int64_t theta : {int64_t{5000} * 1000000000, int64_t{0}, int64_t{-3} * 1000000000}) {
    rig::Recording r = Complete(200);
    int64_t t = 7000000000;  // plant clock at frame 0
    int64_t min_l = INT64_MAX, min_back = INT64_MAX;
    for (std::size_t k = 0; k < r.sensors.size(); ++k) {
      const int64_t l = 20000 + static_cast<int64_t>((k * 7919) % 40000);  // 20..60 us
      const int64_t g = 100000 + static_cast<int64_t>((k * 104729) % 50000);  // next frame 100..150 us on
      r.sensors[k].timestamp_ns = static_cast<uint64_t>(t);
      r.actuators[k].timestamp_ns = static_cast<uint64_t>(t + l + theta);
      min_l = std::min(min_l, l);
      if (k + 1 < r.sensors.size()) min_back = std::min(min_back, g - l);
      t += g;
    }
    const rig::ClockOffsetBounds b = rig::ClockOffset(r);
    ASSERT_TRUE(b.valid);
    ASSERT_TRUE(b.has_lower);
    EXPECT_EQ(b.hi_ns, theta + min_l);
    EXPECT_EQ(b.lo_ns, theta - min_back);
    EXPECT_LE(b.lo_ns, theta);
    EXPECT_GE(b.hi_ns, theta);
  }
}

TEST(ClockOffset, real_time_has_only_the_upper_bound_and_an_empty_trace_none) {
  rig::Recording r = Complete(50);
  r.config.mode = rig::StepMode::kRealtime;
  for (std::size_t k = 0; k < r.sensors.size(); ++k) {
    r.sensors[k].timestamp_ns = 1000000 * (k + 1);
    r.actuators[k].timestamp_ns = 1000000 * (k + 1) + 250000 + 1000 * k;
  }
  const rig::ClockOffsetBounds b = rig::ClockOffset(r);
  EXPECT_TRUE(b.valid);
  EXPECT_FALSE(b.has_lower);
  EXPECT_EQ(b.hi_ns, 250000);
  r.actuators.clear();
  EXPECT_FALSE(rig::ClockOffset(r).valid);
}

}  // namespace
