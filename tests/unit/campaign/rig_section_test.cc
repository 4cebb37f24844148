// The campaign's rig section is parsed with the rest of the campaign: typed values, defaults,
// and located errors (file:line, field) for every bad key or value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "clearance/campaign/campaign.h"
#include "clearance/util/error.h"

namespace clearance {
namespace {

const char* kCampaign = R"(campaign: rig-section-test
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 8, overshoot_pct: 95}
stages:
  - {name: fly, method: hil, points: named, named: [{tilt_deg: 15}]}
)";

std::string WithRig(const std::string& rig) { return std::string(kCampaign) + "rig:\n" + rig; }

TEST(RigSection, an_absent_section_gives_the_documented_defaults) {
  const CampaignSpec spec = ParseCampaign(kCampaign, "none.yaml");
  EXPECT_EQ(spec.rig.mode, RigMode::kLocal);
  EXPECT_EQ(spec.rig.domain, -1);
  EXPECT_EQ(spec.rig.step, RigStepMode::kLockstep);
  EXPECT_EQ(spec.rig.plant_rate_hz, 1000.0);
  EXPECT_EQ(spec.rig.frame_divider, 1);
  EXPECT_EQ(spec.rig.start_s, 0.5);
  EXPECT_EQ(spec.rig.noise_seed, 1u);
  EXPECT_EQ(spec.rig.trace_samples, 400);
  EXPECT_TRUE(spec.rig.faults.empty());
  EXPECT_FALSE(spec.rig.node.has_value());
}

TEST(RigSection, every_key_is_parsed_into_the_typed_section) {
  const CampaignSpec spec = ParseCampaign(WithRig(R"(  mode: attach
  domain: 7
  step: realtime
  plant_rate_hz: 400
  frame_divider: 2
  start_s: 0.25
  duration_s: 3
  noise_seed: 2026
  sensors: {theta: {noise_std: 0.001, bias: 0.002, quantum: 0.0001, delay_steps: 3}}
  actuators: {d_flelv_CP: {min_pct: -50, max_pct: 60, rate_limit: 300}}
  faults:
    - {kind: actuator_loss, channel: d_flelv_CP, start_s: 1, end_s: 2, value: 0.5}
    - {kind: frame_delay, value: 4}
  trace_samples: 100
  node_timeout_s: 20
  progress_timeout_s: 3
  realtime_priority: true
)"), "all.yaml");
  const RigSection& r = spec.rig;
  EXPECT_TRUE(r.attach());
  EXPECT_EQ(r.domain, 7);
  EXPECT_EQ(r.step, RigStepMode::kRealtime);
  EXPECT_EQ(r.plant_rate_hz, 400.0);
  EXPECT_EQ(r.frame_divider, 2);
  EXPECT_EQ(r.start_s, 0.25);
  EXPECT_EQ(r.duration_s, 3.0);
  EXPECT_EQ(r.noise_seed, 2026u);
  ASSERT_EQ(r.sensors.count("theta"), 1u);
  EXPECT_EQ(r.sensors.at("theta").noise_std, 0.001);
  EXPECT_EQ(r.sensors.at("theta").bias, 0.002);
  EXPECT_EQ(r.sensors.at("theta").quantum, 0.0001);
  EXPECT_EQ(r.sensors.at("theta").delay_steps, 3);
  ASSERT_EQ(r.actuators.count("d_flelv_CP"), 1u);
  EXPECT_EQ(r.actuators.at("d_flelv_CP").min_pct, -50.0);
  EXPECT_EQ(r.actuators.at("d_flelv_CP").max_pct, 60.0);
  EXPECT_EQ(r.actuators.at("d_flelv_CP").rate_limit, 300.0);
  ASSERT_EQ(r.faults.size(), 2u);
  EXPECT_EQ(r.faults[0].kind, RigFaultKind::kActuatorLoss);
  EXPECT_EQ(r.faults[0].channel, "d_flelv_CP");
  EXPECT_EQ(r.faults[0].start_s, 1.0);
  EXPECT_EQ(r.faults[0].end_s, 2.0);
  EXPECT_EQ(r.faults[0].value, 0.5);
  ASSERT_TRUE(r.faults[0].channel_node.has_value());
  EXPECT_GT(r.faults[0].channel_node->line(), 10);
  EXPECT_EQ(r.faults[1].kind, RigFaultKind::kFrameDelay);
  EXPECT_STREQ(RigFaultKindName(r.faults[1].kind), "frame_delay");
  EXPECT_EQ(r.trace_samples, 100);
  EXPECT_EQ(r.node_timeout_s, 20.0);
  EXPECT_EQ(r.progress_timeout_s, 3.0);
  EXPECT_TRUE(r.realtime_priority);
}

TEST(RigSection, bad_rig_sections_name_the_field_and_line) {
  struct Case { std::string rig, expect, field = "rig"; };  // field: the error's field starts with it
  const std::vector<Case> cases = {
      {"  plant_rate: 100\n", "unknown key 'plant_rate'"},
      {"  mode: remote\n", "mode"},
      {"  plant_rate_hz: 5\n", "plant_rate_hz"},
      {"  faults: [{kind: sensor_frezee, channel: theta}]\n", "sensor_frezee"},
      {"  faults: [{kind: actuator_loss, channel: d_flelv_CP, value: 1.5}]\n", "[0, 1]"},
      {"  faults: [{kind: sensor_bias_step, channel: theta}]\n", "value"},
      {"  faults: [{kind: frame_delay, value: 2.5}]\n", "whole number"},
      {"  faults: [{kind: sensor_freeze, channel: theta, start_s: 2, end_s: 1}]\n", "end_s"},
      {"  sensors: {theta: {noise_std: -1}}\n", "noise_std"},
      {"  sensors: {theta: {delay_steps: 65}}\n", "delay_steps"},
      {"  faults: [{kind: frame_drop}, {kind: frame_drop}, {kind: frame_drop}, {kind: frame_drop}, {kind: frame_drop},"
       " {kind: frame_drop}, {kind: frame_drop}, {kind: frame_drop}, {kind: frame_drop}]\n", "at most 8 faults"},
      // rig stations (docs/hil.md "Several rig stations")
      {"  stations:\n    - {name: a, domain: 41}\n    - {name: b, domain: 41}\n", "another station's", "rig.stations[1].domain"},
      {"  stations:\n    - {name: a, mode: attach}\n    - {name: b, mode: attach}\n", "DDS domain 0 is another station's", "rig.stations[1]"},
      {"  stations:\n    - {name: a}\n    - {name: a}\n", "named twice", "rig.stations[1].name"},
      {"  stations:\n    - {name: a, domian: 4}\n", "unknown key 'domian'", "rig.stations[0]"},
      {"  stations:\n    - {name: 'a b'}\n", "letters, digits", "rig.stations[0].name"},
      {"  stations:\n    - {domain: 4}\n", "name", "rig.stations[0]"},
      {"  stations: []\n", "non-empty list", "rig.stations"},
      {"  domain: 40\n  stations:\n    - {name: a}\n", "its own domain", "rig.domain"},
      {"  stations:\n    - {name: a, mode: inprocess, profile: p.xml}\n", "no DDS", "rig.stations[0].profile"},
      {"  stations_down_timeout_s: 0\n", "0 < stations_down_timeout_s", "rig.stations_down_timeout_s"},
  };
  const int rig_line = static_cast<int>(std::count(kCampaign, kCampaign + std::strlen(kCampaign), '\n')) + 1;
  for (const auto& c : cases) {
    try {
      (void)ParseCampaign(WithRig(c.rig), "bad.yaml");
      ADD_FAILURE() << "accepted: " << c.rig;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
      EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
      EXPECT_GT(e.line(), rig_line) << msg;  // inside the rig section
      EXPECT_EQ(e.field().rfind(c.field, 0), 0u) << msg;
    }
  }
}

TEST(RigSection, mode_inprocess_is_a_lockstep_rig_and_refuses_real_time_at_the_step_key) {
  const CampaignSpec spec = ParseCampaign(WithRig("  mode: inprocess\n"), "sil.yaml");
  EXPECT_EQ(spec.rig.mode, RigMode::kInProcess);
  EXPECT_FALSE(spec.rig.attach());
  EXPECT_EQ(spec.rig.step, RigStepMode::kLockstep);
  try {
    (void)ParseCampaign(WithRig("  mode: inprocess\n  step: realtime\n"), "sil.yaml");
    ADD_FAILURE() << "accepted a real-time in-process rig";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "rig.step") << e.what();
    EXPECT_NE(std::string(e.what()).find("lockstep only"), std::string::npos) << e.what();
  }
}

TEST(RigSection, stations_are_parsed_with_the_section_defaults_and_paths_from_the_campaign_file) {
  // GIVEN three stations: two local (one with a fixed domain), one attached with a profile and
  // a security directory relative to the campaign file
  const CampaignSpec spec = ParseCampaign(WithRig("  mode: local\n  stations_down_timeout_s: 20\n  stations:\n"
                                                  "    - {name: bench-a}\n"
                                                  "    - {name: bench-b, domain: 42}\n"
                                                  "    - {name: fc.1, mode: attach, profile: lab/p.xml, security: /pki}\n"),
                                          "/lab/campaigns/c.yaml");
  const RigSection& r = spec.rig;
  ASSERT_EQ(r.stations.size(), 3u);
  EXPECT_EQ(r.stations_down_timeout_s, 20.0);
  EXPECT_EQ(r.stations[0].name, "bench-a");
  EXPECT_EQ(r.stations[0].domain, -1);  // leased when the rig starts
  EXPECT_EQ(r.stations[1].domain, 42);
  EXPECT_EQ(r.stations[2].domain, 0);   // attach: DDS's default domain
  EXPECT_EQ(r.stations[2].profile, "/lab/campaigns/lab/p.xml");
  EXPECT_EQ(r.stations[2].security, "/pki");
  // THEN each station flies with the section's settings, its own mode and domain
  const RigSection a = r.ForStation(0), c = r.ForStation(2);
  EXPECT_EQ(a.mode, RigMode::kLocal);
  EXPECT_EQ(c.mode, RigMode::kAttach);
  EXPECT_EQ(c.domain, 0);
  EXPECT_TRUE(c.stations.empty());
  EXPECT_EQ(c.plant_rate_hz, r.plant_rate_hz);
  // and without stations there are none (one rig, the section)
  EXPECT_TRUE(ParseCampaign(WithRig("  mode: local\n"), "c.yaml").rig.stations.empty());
}

}  // namespace
}  // namespace clearance
