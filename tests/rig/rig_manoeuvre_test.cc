// Doublets and frequency sweeps flown on real rig-plant / rig-scas processes (loopback profile,
// a leased DDS domain) and judged by the doublet_response / frequency_response criteria.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "clearance/campaign/campaign.h"
#include "clearance/criteria/frequency_estimate.h"
#include "clearance/lti/freq_response.h"
#include "clearance/runner/hil.h"
#include "clearance/util/error.h"
#include "web/json_reader.h"
#include "rig/recording.h"
#include "rig/rig_flier.h"
#include "tests/rig/campaign_rig_fixture.h"
#include "tests/dds/test_domain.h"

using namespace clearrig;

namespace {

const char* kCampaign = R"(campaign: rig-manoeuvre-test
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 0}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - name: pitch_step
    type: step_response
    amplitude_rad: 0.05
    duration_s: 20
    overshoot_pct: 95
  - name: doublet_return
    type: doublet_response
    return_band_pct: 10
    return_time_s: 8
    peak_pct: 200
    dt_s: 0.005
  - name: sweep_fr
    type: frequency_response
    gain_error_db: 1.0
    phase_error_deg: 10
    peak_db: 6
    dt_s: 0.005
stages:
  - name: fly
    method: hil
    points: named
    named: [{tilt_deg: 0}]
    manoeuvres:
      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 10}}
      - {sweep: {amplitude_deg: 2, f0_hz: 0.05, f1_hz: 1.0, duration_s: 20, tail_s: 10}}
rig:
  plant_rate_hz: 200
  start_s: 0.5
)";

/// The plan of the campaign's first (hil) stage.
clearance::HilPlan StagePlan(const clearance::CampaignSpec& spec) {
  const clearance::YamlView list = spec.stages.at(0).node.Get("manoeuvres");
  std::vector<clearance::ManoeuvreSpec> ms;
  std::vector<clearance::YamlView> nodes;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    ms.push_back(clearance::ParseManoeuvre(list.At(i)));
    nodes.push_back(list.At(i));
  }
  return clearance::MakeHilPlan(spec, ms, nodes);
}

class RigManoeuvreTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { suite_.Start(std::string(kCampaign) + "  sensors:\n    theta: {noise_std: 0.0005, quantum: 0.0001}\n    q: {noise_std: 0.001, delay_steps: 1}\n", "manoeuvre.yaml"); }
  static void TearDownTestSuite() { suite_.Reset(); }
  static test::SuiteRig suite_;
};
test::SuiteRig RigManoeuvreTest::suite_;

TEST_F(RigManoeuvreTest, doublet_and_sweep_verdicts_equal_the_criteria_on_the_offline_simulation) {
  const clearance::HilPlan plan = StagePlan(*suite_.spec);
  ASSERT_EQ(plan.runs.size(), 2u);
  ASSERT_EQ(plan.criteria.size(), 2u);  // doublet_return, sweep_fr (no pitch_step in this stage)
  const Eigen::VectorXd u = suite_.spec->space.Nominal();
  const clearance::HilRunRecord run = suite_.rig->flier().Fly(u, plan);
  ASSERT_NE(run.verdict, clearance::HilVerdict::kRigFault) << run.fault;
  ASSERT_EQ(run.verdicts.size(), 2u);
  // Reference: the same sampled-data configuration flown without transport, judged by the core.
  const clearance::StateSpace model = clearance::ModelCommandResponse(*suite_.spec, u);
  for (std::size_t r = 0; r < plan.runs.size(); ++r) {
    const clearance::ManoeuvreSpec& m = plan.runs[r].manoeuvre;
    const rig::RunConfig c = suite_.rig->flier().ConfigFor(u, m);
    EXPECT_EQ(c.num_steps, static_cast<uint64_t>(std::llround((0.5 + m.record_s()) * 200)) + 1);
    const rig::Recording off = rig::SimulateOffline(c);
    const clearance::ResponseTrace t = rig::RigFlier::JudgedTrace(off, 0.5);
    // The rig's pilot flies the core's manoeuvre profile (a doublet edge may fall one sample
    // apart: step k * dt - start_s against k' * dt rounds differently).
    int mismatched = 0;
    for (std::size_t k = 0; k < t.time_s.size(); ++k)
      mismatched += std::abs(t.command[k] - clearance::ManoeuvreCommand(m, t.time_s[k])) > 1e-12 ? 1 : 0;
    EXPECT_LE(mismatched, m.kind == clearance::ManoeuvreKind::kDoublet ? 2 : 0) << clearance::ToString(m.kind);
    const auto ref = clearance::JudgeFlownRun(plan, r, t, model, nullptr);
    ASSERT_EQ(ref.size(), 1u);
    const std::size_t ci = plan.runs[r].criteria[0];
    EXPECT_EQ(run.verdicts[ci].pass, ref[0].pass) << plan.criteria[ci]->name();
    EXPECT_NEAR(run.verdicts[ci].margin, ref[0].margin, 1e-9) << plan.criteria[ci]->name();
  }
  // details: each run names its manoeuvre and carries its verdicts and metrics; the stored trace
  // holds both runs one after the other.
  const nlohmann::json d = nlohmann::json::parse(run.details_json);
  ASSERT_EQ(d.at("runs").size(), 2u);
  EXPECT_EQ(d["runs"][0]["manoeuvre"]["kind"], "doublet");
  EXPECT_EQ(d["runs"][1]["manoeuvre"]["kind"], "sweep");
  EXPECT_TRUE(d["runs"][1]["metrics"]["sweep_fr"]["points"].is_array());
  ASSERT_EQ(d.at("trace_from_s").size(), 2u);
  const double second = d["trace_from_s"][1].get<double>();
  EXPECT_NEAR(second, 0.5 + 12.0 + 0.005, 1e-9);
  ASSERT_FALSE(run.trace.empty());
  EXPECT_LE(run.trace.size(), 800u);
  EXPECT_GT(run.trace.back().time_s, second + 30.0);
}

/// The plan of one sweep, judged by the campaign's frequency_response criteria.
clearance::HilPlan SweepPlan(const clearance::CampaignSpec& spec) {
  const clearance::YamlView list = spec.stages.at(0).node.Get("manoeuvres");
  return clearance::MakeHilPlan(spec, {clearance::ParseManoeuvre(list.At(1))}, {list.At(1)});
}

TEST_F(RigManoeuvreTest, the_sweep_estimate_agrees_with_the_analytic_closed_loop_at_a_well_damped_point) {
  // GIVEN tilt 0, the best-damped QTW point of the baseline law (|T| peaks at 3.8 dB near 0.15 Hz)
  const Eigen::VectorXd u = suite_.spec->space.Nominal();
  const clearance::HilPlan plan = SweepPlan(*suite_.spec);
  // WHEN the sweep is flown on the rig (200 Hz, noisy quantised theta, 1-step q delay)
  const clearance::HilRunRecord run = suite_.rig->flier().Fly(u, plan);
  ASSERT_NE(run.verdict, clearance::HilVerdict::kRigFault) << run.fault;
  // THEN the ETFE from the rig trace matches the linear model's analytic T(jw) within 0.3 dB and
  // 3 deg at every analysis frequency (0.145 .. 0.905 Hz): the sampled-data loop adds about
  // w dt / 2 of ZOH lag (0.8 deg at 0.9 Hz) plus the q delay; the estimator itself is exact to
  // 0.02 dB / 0.2 deg (tests/unit/criteria).
  const nlohmann::json d = nlohmann::json::parse(run.details_json);
  const nlohmann::json& points = d.at("runs").at(0).at("metrics").at("sweep_fr").at("points");
  ASSERT_EQ(points.size(), 6u);
  const clearance::StateSpace model = clearance::ModelCommandResponse(*suite_.spec, u);
  for (const auto& p : points) {
    const double f = p.at("frequency_hz").get<double>();
    const std::complex<double> t = clearance::FreqResponse(model, std::complex<double>(0.0, 2 * M_PI * f))(0, 0);
    EXPECT_NEAR(p.at("gain_db").get<double>(), 20 * std::log10(std::abs(t)), 0.3) << f;
    EXPECT_NEAR(p.at("phase_deg").get<double>(), std::arg(t) * 180 / M_PI, 3.0) << f;
  }
  EXPECT_EQ(run.verdict, clearance::HilVerdict::kPass);
  EXPECT_TRUE(run.verdicts.at(0).pass) << run.verdicts[0].margin;
}

TEST_F(RigManoeuvreTest, weakened_elevators_fail_the_sweep_criterion_that_the_model_passes) {
  // GIVEN the same point with both elevators at 40 % effectiveness on the rig (the linear model
  // does not know): the loop gain drops, the closed loop slows down.
  const clearance::CampaignSpec weak = clearance::ParseCampaign(
      std::string(kCampaign) + "  faults:\n    - {kind: actuator_loss, channel: d_flelv_CP, value: 0.4}\n"
                               "    - {kind: actuator_loss, channel: d_pwelv_CP, value: 0.4}\n",
      "weak.yaml");
  rig::RigClientOptions co;
  co.dds.domain = suite_.rig->domain();
  rig::RigClient client(co);
  ASSERT_TRUE(client.WaitForNodes(std::chrono::seconds(10)));
  rig::DdsRunPort port(client, std::chrono::seconds(10));
  rig::RigFlier flier(weak, weak.rig, port);
  const clearance::HilPlan plan = StagePlan(weak);
  const Eigen::VectorXd u = weak.space.Nominal();
  // WHEN flown
  const clearance::HilRunRecord run = flier.Fly(u, plan);
  ASSERT_NE(run.verdict, clearance::HilVerdict::kRigFault) << run.fault;
  // THEN the frequency response leaves the model's by more than 1 dB / 10 deg and the verdict
  // is fail, while the linear model passes both criteria: the model-rig disagreement is reported.
  EXPECT_EQ(run.verdict, clearance::HilVerdict::kFail) << run.details_json;
  const std::size_t sweep = plan.runs[1].criteria[0];
  EXPECT_FALSE(run.verdicts[sweep].pass) << run.details_json;
  EXPECT_LT(run.verdicts[sweep].margin, 0.0);
  const clearance::Evaluation model = clearance::EvaluatePlanOnModel(plan, weak, u, nullptr);
  EXPECT_TRUE(model.pass) << model.min_margin;
  EXPECT_TRUE(model.verdicts[sweep].pass);
}

TEST(RigManoeuvrePlan, a_resonant_point_fails_the_peak_bound_on_the_model) {
  // tilt 20: |T| peaks at 10.7 dB near 0.11 Hz; the 6 dB bound fails on the model (and would on
  // the rig, which agrees with the model there to a fraction of a dB).
  const clearance::CampaignSpec spec = clearance::ParseCampaign(kCampaign, "p.yaml");
  const clearance::HilPlan plan = SweepPlan(spec);
  Eigen::VectorXd u = spec.space.Nominal();
  u(0) = 20.0;
  std::string runs;
  const clearance::Evaluation e = clearance::EvaluatePlanOnModel(plan, spec, u, &runs);
  ASSERT_EQ(e.verdicts.size(), 1u);
  EXPECT_FALSE(e.verdicts[0].pass) << runs;
  const nlohmann::json j = nlohmann::json::parse(runs);
  EXPECT_GT(j.at(0).at("verdicts").at("sweep_fr").at("metrics").at("peak_db").get<double>(), 6.0) << runs;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("clearrig-man-" + std::to_string(::getpid()) + "-" + name)).string();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Runs `clearance run` on `yaml` text; returns the exit code and stderr.
std::pair<int, std::string> RunCampaign(const std::string& yaml, const std::string& name, const std::string& db,
                                        const std::string& extra = "") {
  const std::string file = TempPath(name);
  std::ofstream(file) << yaml;
  const std::string cmd = std::string(CLEARANCE_EXE) + " run " + file + " --db " + db + " --quiet " + extra + " 2>" + file + ".err";
  const int status = std::system(cmd.c_str());
  std::string err = Slurp(file + ".err");
  std::filesystem::remove(file);
  std::filesystem::remove(file + ".err");
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

TEST(RigManoeuvreCli, bad_manoeuvre_entries_exit_2_naming_file_line_and_field) {
  const std::string base(kCampaign);
  const std::string entry = "      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 10}}";
  struct Case { std::string replacement, expect; };
  const std::vector<Case> cases = {
      {"      - {doublet: {amplitude_deg: 3, half_priod_s: 1.0, tail_s: 10}}", "half_priod_s"},
      {"      - {doublet: {amplitude_deg: 3, half_period_s: -1, tail_s: 10}}", "half_period_s"},
      {"      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 5}}", "tail_s"},  // return_time_s 8 > 5
      {"      - {dublet: {amplitude_deg: 3, half_period_s: 1.0}}", "did you mean 'doublet'"},
      {"      - {sweep: {amplitude_deg: 2, f0_hz: 0.5, f1_hz: 0.2, duration_s: 20}}", "f1_hz"},
      {"      - pitch_step\n", "no criterion judges"},
  };
  const std::string db = TempPath("bad.db");
  for (const auto& c : cases) {
    std::string yaml = base;
    yaml.replace(yaml.find(entry), entry.size(), c.replacement);
    std::string text = yaml;
    if (c.expect == "no criterion judges") {  // drop the step_response criterion: nothing judges pitch_step
      const auto a = text.find("  - name: pitch_step"), b = text.find("  - name: doublet_return");
      text.erase(a, b - a);
    }
    std::filesystem::remove(db);
    const auto [code, err] = RunCampaign(text, "bad.yaml", db);
    EXPECT_EQ(code, 2) << c.replacement << "\n" << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << err;
    const auto at = text.find(c.replacement);
    const int want_line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) + 1;
    EXPECT_NE(err.find("bad.yaml:" + std::to_string(want_line) + ":"), std::string::npos) << "want line " << want_line << ": " << err;
    EXPECT_FALSE(std::filesystem::exists(db)) << "the database was touched";
  }
}

TEST(RigManoeuvreCli, a_campaign_stores_each_manoeuvre_with_verdicts_model_verdicts_and_trace) {
  const std::string db = TempPath("ok.db");
  std::filesystem::remove(db);
  std::string yaml(kCampaign);
  yaml.replace(yaml.find("    manoeuvres:\n"), std::string("    manoeuvres:\n").size(), "    manoeuvres:\n      - pitch_step\n");
  const auto [code, err] = RunCampaign(yaml, "ok.yaml", db);
  ASSERT_EQ(code, 0) << err;
  web::JsonReader reader(db);
  const auto runs = reader.HilRuns(1, 1, 10, 0);
  ASSERT_TRUE(runs.has_value());
  ASSERT_EQ((*runs)["items"].size(), 1u);
  const auto run = reader.HilRun((*runs)["items"][0]["id"].get<std::int64_t>());
  ASSERT_TRUE(run.has_value());
  // The API's run: one verdict per criterion of the stage (pitch_step, doublet_return, sweep_fr),
  // details listing each run's manoeuvre with the rig's and the model's verdicts, the trace of
  // all three runs one after the other.
  ASSERT_EQ((*run)["verdicts"].size(), 3u) << run->dump();
  EXPECT_EQ((*run)["verdicts"][0]["criterion"], "pitch_step");
  EXPECT_EQ((*run)["verdicts"][1]["criterion"], "doublet_return");
  EXPECT_EQ((*run)["verdicts"][2]["criterion"], "sweep_fr");
  const auto& details = (*run)["details"];
  ASSERT_EQ(details["runs"].size(), 3u) << details.dump();
  EXPECT_EQ(details["runs"][0]["manoeuvre"]["kind"], "pitch_step");
  EXPECT_TRUE(details["runs"][0]["metrics"]["pitch_step"]["overshoot_pct"].is_number()) << details.dump();
  EXPECT_EQ(details["runs"][1]["manoeuvre"]["kind"], "doublet");
  EXPECT_EQ(details["runs"][2]["manoeuvre"]["kind"], "sweep");
  ASSERT_EQ(details["model_runs"].size(), 3u);
  EXPECT_TRUE(details["model_runs"][2]["verdicts"]["sweep_fr"]["pass"].is_boolean());
  EXPECT_EQ((*run)["agreement"], true);
  const auto& trace = (*run)["trace"];
  EXPECT_GT(trace["time_s"].size(), 400u);
  EXPECT_LE(trace["time_s"].size(), 1200u);
  EXPECT_GT(trace["time_s"].back().get<double>(), 20.0 + 12.0 + 30.0);
  std::filesystem::remove(db);
}

}  // namespace
