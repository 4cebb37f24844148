// The rig behind hil stages: a campaign's rig section flown through real rig-plant / rig-scas
// processes (CampaignRig, loopback profile, a per-process DDS domain).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "clearance/campaign/campaign.h"
#include "clearance/criteria/criterion.h"
#include "clearance/util/error.h"
#include "rig/recording.h"
#include "rig/rig_flier.h"
#include "tests/rig/campaign_rig_fixture.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;

namespace {

const char* kCampaign = R"(campaign: rig-flier-test
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - name: stable
    type: d_region
    region: [{half_plane: {sigma: 0.0}}]
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 35
    dt_s: 0.01
    overshoot_pct: 95
    settling_time_s: 30
  - name: small_step
    type: step_response
    amplitude_rad: 0.01
    duration_s: 8
    dt_s: 0.01
    overshoot_pct: 95
stages:
  - {name: fly, method: hil, points: named, named: [{tilt_deg: 15}]}
)";

std::string WithRig(const std::string& rig) { return std::string(kCampaign) + "rig:\n" + rig; }

// The section itself is parsed with the campaign (tests/unit/campaign/rig_section_test.cc).

TEST(RigSettings, a_channel_that_is_not_on_the_plant_is_refused_before_any_node_starts) {
  const clearance::CampaignSpec spec = clearance::ParseCampaign(
      WithRig("  faults: [{kind: sensor_freeze, channel: alpha}]\n"), "bad.yaml");
  try {
    rig::CampaignRig r(spec, spec.rig, test::TestRigNodes());
    ADD_FAILURE() << "accepted a fault on a missing channel";
  } catch (const clearance::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'alpha' is not a plant output"), std::string::npos) << e.what();
  }
}

class RigFlierTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { suite_.Start(WithRig("  plant_rate_hz: 200\n  start_s: 0.5\n"), "flier.yaml"); }
  static void TearDownTestSuite() { suite_.Reset(); }
  static test::SuiteRig suite_;
};
test::SuiteRig RigFlierTest::suite_;

TEST_F(RigFlierTest, verdicts_equal_the_criteria_on_the_offline_sampled_data_simulation) {
  const Eigen::VectorXd u = suite_.spec->space.Nominal();
  const clearance::HilRunRecord run = suite_.rig->flier().Fly(u);
  ASSERT_NE(run.verdict, clearance::HilVerdict::kRigFault) << run.fault;
  // Two step amplitudes -> two runs; the judged criteria are the campaign's time-domain ones.
  ASSERT_EQ(run.verdicts.size(), 2u);
  const auto pitch = suite_.spec->criteria[static_cast<std::size_t>(suite_.spec->CriterionIndex("pitch_step"))];
  const auto small = suite_.spec->criteria[static_cast<std::size_t>(suite_.spec->CriterionIndex("small_step"))];
  // Reference: the same sampled-data system flown without transport (rig::SimulateOffline),
  // judged on the true attitude computed here from the state (theta is state 3 of the QTW).
  for (const auto& [crit, amp, dur, idx] : {std::tuple{pitch, 0.05, 35.0, 0}, std::tuple{small, 0.01, 8.0, 1}}) {
    const rig::RunConfig c = suite_.rig->flier().ConfigFor(u, amp, dur);
    EXPECT_EQ(c.num_steps, static_cast<uint64_t>(std::llround((0.5 + dur) * 200)) + 1);
    const rig::Recording off = rig::SimulateOffline(c);
    clearance::ResponseTrace t;
    const int th = c.model.StateIndex("theta");
    for (const auto& s : off.sensors) {
      if (s.step < 100) continue;  // 0.5 s at 200 Hz
      t.time_s.push_back(static_cast<double>(s.step - 100) / 200.0);
      t.command.push_back(amp);
      t.response.push_back(s.x[static_cast<std::size_t>(th)]);
    }
    const clearance::CriterionVerdict ref = crit->EvaluateTrace(t);
    EXPECT_EQ(run.verdicts[static_cast<std::size_t>(idx)].pass, ref.pass);
    EXPECT_NEAR(run.verdicts[static_cast<std::size_t>(idx)].margin, ref.margin, 1e-9);
  }
  EXPECT_EQ(run.verdict, run.verdicts[0].pass && run.verdicts[1].pass ? clearance::HilVerdict::kPass : clearance::HilVerdict::kFail);
  // The stored trace holds both runs one after the other, each downsampled to at most
  // trace_samples rows; it starts at step 0 and the commanded attitude steps at 0.5 s in the
  // first run (35.5 s + one step long), at 0.5 s after the second run starts.
  ASSERT_FALSE(run.trace.empty());
  EXPECT_LE(run.trace.size(), 800u);
  EXPECT_EQ(run.trace.front().step, 0);
  ASSERT_EQ(run.channel_names.at(0), "theta_cmd_rad");
  const double second = 35.5 + 1.0 / 200.0;
  for (const auto& s : run.trace) {
    const double t = s.time_s < second ? s.time_s : s.time_s - second;
    EXPECT_DOUBLE_EQ(s.values[0], t >= 0.5 - 1e-9 ? (s.time_s < second ? 0.05 : 0.01) : 0.0) << s.time_s;
  }
  EXPECT_NE(run.details_json.find("\"trace_from_s\":[0,35.505]"), std::string::npos) << run.details_json;
  EXPECT_NE(run.details_json.find("\"mode\":\"lockstep\""), std::string::npos) << run.details_json;
}

TEST(RigFlierFaults, a_stuck_elevator_from_the_campaign_fails_the_pitch_step_that_passes_without_it) {
  const clearance::CampaignSpec clean = clearance::ParseCampaign(WithRig("  plant_rate_hz: 200\n"), "clean.yaml");
  const clearance::CampaignSpec stuck = clearance::ParseCampaign(
      WithRig("  plant_rate_hz: 200\n  faults:\n    - {kind: actuator_stuck, channel: d_flelv_CP, start_s: 0}\n"
              "    - {kind: actuator_stuck, channel: d_pwelv_CP, start_s: 0}\n"),
      "stuck.yaml");
  rig::CampaignRig a(clean, clean.rig, test::TestRigNodes());
  const clearance::HilRunRecord ok = a.flier().Fly(clean.space.Nominal());
  ASSERT_EQ(ok.verdict, clearance::HilVerdict::kPass) << ok.fault << " margins " << ok.verdicts.at(0).margin << " " << ok.verdicts.at(1).margin;
  // The same rig nodes fly the faulted campaign (the faults travel in the run configuration).
  rig::RigClientOptions co;
  co.dds.domain = a.domain();
  rig::RigClient client(co);
  ASSERT_TRUE(client.WaitForNodes(std::chrono::seconds(10)));
  rig::DdsRunPort port(client, std::chrono::seconds(10));
  rig::RigFlier f(stuck, stuck.rig, port);
  const rig::RunConfig c = f.ConfigFor(stuck.space.Nominal(), 0.05, 35.0);
  ASSERT_EQ(c.faults.size(), 2u);
  EXPECT_EQ(c.faults[0].kind, rig::FaultKind::kActuatorStuck);
  const clearance::HilRunRecord bad = f.Fly(stuck.space.Nominal());
  ASSERT_NE(bad.verdict, clearance::HilVerdict::kRigFault) << bad.fault;
  EXPECT_EQ(bad.verdict, clearance::HilVerdict::kFail);
  EXPECT_LT(bad.margin, 0.0);
  EXPECT_NE(bad.details_json.find("actuator_stuck"), std::string::npos);
}

}  // namespace
