// The conformance kit's rule check (rig/conformance.h) on recordings without transport: the
// reference SCAS's offline run breaks no rule; each deliberately broken answer is named by the
// rule it breaks, at the step where it breaks. The kit against real SCAS processes (rig-scas
// and a C SCAS on Cyclone DDS) is tests/interop/.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/conformance.h"
#include "rig/test_point.h"

namespace clearrig::rig {
namespace {

constexpr uint64_t kDropFrom = 400, kDropTo = 600;   // theta drops out (200 frames)
constexpr uint64_t kNanFrom = 800, kNanTo = 900;     // q reads NaN (100 frames)

// QTW at tilt 15, schedule A, 200 Hz lockstep, a large step against +-15 % effector limits
// (saturation long enough for anti-windup), a throttle stick at 12.5 %, a theta dropout and a
// non-finite q.
RunConfig Config() {
  auto model = clearance::models::MakeBuiltinModel("qtw");
  auto scas = clearance::models::MakeBuiltinScas("qtw", "A");
  const auto* pi = dynamic_cast<const clearance::models::PiRateScas*>(scas.get());
  RunConfig c = PointConfig(*model, *pi, model->OperatingPoint("15"), "15");
  c.plant_rate_hz = 200.0;
  c.num_steps = 1200;
  c.manoeuvre.amplitude_rad = 0.35;
  c.manoeuvre.start_s = 0.2;
  c.manoeuvre.throttle_pct = 12.5;
  const int m = c.model.num_inputs();
  c.law.out_min.assign(static_cast<size_t>(m), -100.0);
  c.law.out_max.assign(static_cast<size_t>(m), 100.0);
  for (int e : c.law.effector_inputs) {
    c.law.out_min[static_cast<size_t>(e)] = -15.0;
    c.law.out_max[static_cast<size_t>(e)] = 15.0;
  }
  c.faults = {FaultSpec{FaultKind::kSensorDropout, c.theta_output, kDropFrom, kDropTo, 0.0},
              FaultSpec{FaultKind::kSensorNonfinite, c.q_output, kNanFrom, kNanTo, 0.0}};
  return c;
}

const Recording& Reference() {
  static const Recording r = SimulateOffline(Config());
  return r;
}

TEST(ConformanceRules, the_reference_scas_breaks_no_rule_and_the_run_exercises_each) {
  const Recording& r = Reference();
  ASSERT_EQ(r.outcome, RunOutcome::kCompleted) << r.message;
  const LawCheck l = CheckLawRules(r, 0.0, 0.0);
  for (const auto& b : l.broken) ADD_FAILURE() << b.rule << " at " << b.step << ": " << b.what;
  EXPECT_EQ(l.frames, 1200);
  EXPECT_EQ(l.held_frames, static_cast<int>((kDropTo - kDropFrom) + (kNanTo - kNanFrom)));  // the two fault windows
  EXPECT_GT(l.windup_frames, 50);
  EXPECT_TRUE(std::isnan(r.sensors[kNanFrom].y[static_cast<size_t>(r.config.q_output)]));  // carried as measured
  int64_t step = 0;
  EXPECT_EQ(FirstDivergence(r, SimulateOffline(Config()), 0.0, 0.0, &step), "");
}

// The first finding of a tampered copy of the reference run.
RuleFinding FirstOf(const Recording& r, double tol = 0.0, double integrator_tol = 0.0) {
  const LawCheck l = CheckLawRules(r, tol, integrator_tol);
  return l.broken.empty() ? RuleFinding{"none", -1, ""} : l.broken.front();
}

TEST(ConformanceRules, an_integrator_reported_after_its_update_breaks_L6_where_it_first_moves) {
  Recording r = Reference();
  // The frame whose update first moves the integrator: from there on the shifted report differs.
  size_t first_move = 0;
  while (first_move + 1 < r.actuators.size() && r.actuators[first_move + 1].integrator == 0.0) ++first_move;
  for (size_t k = 0; k + 1 < r.actuators.size(); ++k) r.actuators[k].integrator = r.actuators[k + 1].integrator;
  const RuleFinding f = FirstOf(r);
  EXPECT_EQ(f.rule, "L6") << f.what;
  EXPECT_EQ(f.step, static_cast<int64_t>(first_move));
  // A command tolerance wide enough for a flight computer's own tables does not hide it: the
  // integrator has its own bound.
  EXPECT_EQ(FirstOf(r, 0.5).rule, "L6");
  EXPECT_EQ(FirstOf(r, 0.5, 1e-12).rule, "L6");
}

TEST(ConformanceRules, integrating_while_a_saturated_effector_is_pushed_further_breaks_L7) {
  Recording r = Reference();
  // The first frame after one where anti-windup held: integrate anyway.
  size_t k = 1;
  for (; k < r.actuators.size(); ++k) {
    if (r.actuators[k].integrator == r.actuators[k - 1].integrator && r.actuators[k - 1].e_theta != 0.0) break;
  }
  ASSERT_LT(k, r.actuators.size());
  r.actuators[k].integrator += r.actuators[k - 1].e_theta / r.config.plant_rate_hz;
  const RuleFinding f = FirstOf(r);
  EXPECT_EQ(f.rule, "L7") << f.what;
  EXPECT_EQ(f.step, static_cast<int64_t>(k));
}

TEST(ConformanceRules, a_command_computed_on_a_dropped_out_sensor_breaks_L8) {
  Recording r = Reference();
  const int e = r.config.law.effector_inputs[0];
  r.actuators[kDropFrom + 3].u_cmd[static_cast<size_t>(e)] += 1.0;
  const RuleFinding f = FirstOf(r);
  EXPECT_EQ(f.rule, "L8");
  EXPECT_EQ(f.step, static_cast<int64_t>(kDropFrom + 3));
}

TEST(ConformanceRules, the_configurations_throttle_instead_of_the_pilots_breaks_L4) {
  Recording r = Reference();
  ASSERT_GE(r.config.law.throttle_input, 0);
  for (auto& a : r.actuators) a.u_cmd[static_cast<size_t>(r.config.law.throttle_input)] = 0.0;
  const RuleFinding f = FirstOf(r);
  EXPECT_EQ(f.rule, "L4");
  EXPECT_EQ(f.step, 0);
}

TEST(ConformanceRules, a_flipped_rate_sign_breaks_L3_where_q_is_first_nonzero_and_the_tolerance_bounds_differences) {
  Recording r = Reference();
  size_t k = 0;
  while (k < r.sensors.size() && r.sensors[k].y[static_cast<size_t>(r.config.q_output)] == 0.0) ++k;
  ASSERT_LT(k, r.sensors.size());
  Recording small = r;
  const int e = r.config.law.effector_inputs[0];
  small.actuators[k].u_cmd[static_cast<size_t>(e)] += 1e-9;  // within a tolerance, not bit-identical
  EXPECT_EQ(FirstOf(small).rule, "L3");
  EXPECT_EQ(FirstOf(small, 1e-6).rule, "none");
  // The wrong sign: u_CAS - k_rate q where the law says + (the frame's q is nonzero).
  const double q = r.sensors[k].y[static_cast<size_t>(r.config.q_output)];
  r.actuators[k].u_cmd[static_cast<size_t>(e)] -= 2.0 * r.config.law.k_rate[0] * q;
  const RuleFinding f = FirstOf(r, 1e-12);
  EXPECT_EQ(f.rule, "L3");
  EXPECT_EQ(f.step, static_cast<int64_t>(k));
}

TEST(ConformanceRules, a_missing_answer_breaks_A1_and_the_closed_loop_divergence_names_its_step) {
  Recording r = Reference();
  r.actuators.erase(r.actuators.begin() + 10);
  EXPECT_EQ(FirstOf(r).rule, "A1");
  Recording d = Reference();
  d.sensors[100].x[0] += 1e-12;
  int64_t step = -1;
  EXPECT_NE(FirstDivergence(d, Reference(), 0.0, 0.0, &step), "");
  EXPECT_EQ(step, 100);
  EXPECT_EQ(FirstDivergence(d, Reference(), 1e-9, 0.0, &step), "");
}

TEST(ConformanceReport, a_case_the_rig_failed_is_undetermined_never_blamed_on_the_scas) {
  ConformanceReport rep;
  rep.scas = "fc-1";
  CaseResult pass{"status", "", {"M1"}, {}, "", 1.0};
  CaseResult rig{"realtime", "", {"T2"}, {RuleFinding{"RIG", -1, "undetermined, the rig failed twice: real-time loop stalled 387 ms"}}, "", 2.0};
  rep.cases = {pass, rig};
  EXPECT_FALSE(rep.passed());
  EXPECT_TRUE(rep.cases[1].undetermined());
  EXPECT_EQ(rep.first_broken(), nullptr);
  std::ostringstream text;
  PrintConformanceReport(rep, text);
  EXPECT_NE(text.str().find("UNDET realtime"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("UNDETERMINED: 1 of 2 cases passed; 1 case(s) without a verdict"), std::string::npos) << text.str();
  const std::string junit = ConformanceJUnit(rep);
  EXPECT_NE(junit.find("<error message=\"undetermined"), std::string::npos);
  EXPECT_EQ(junit.find("<failure"), std::string::npos);
  // A broken rule beside it: the SCAS does not conform, and the rule is named first.
  rep.cases.push_back(CaseResult{"dropout", "", {"L8"}, {RuleFinding{"L8", 400, "held"}}, "", 0.2});
  std::string where;
  ASSERT_NE(rep.first_broken(&where), nullptr);
  EXPECT_EQ(rep.first_broken()->rule, "L8");
  EXPECT_EQ(where, "dropout");
  std::ostringstream text2;
  PrintConformanceReport(rep, text2);
  EXPECT_NE(text2.str().find("DOES NOT CONFORM: 1 of 3 cases passed; 1 case(s) without a verdict"), std::string::npos) << text2.str();
  EXPECT_NE(text2.str().find("rules broken: L8; first: rule L8 at step 400 in case dropout"), std::string::npos) << text2.str();
}

}  // namespace
}  // namespace clearrig::rig
