// `rig: {mode: inprocess}`: the same campaign flown software-in-the-loop (no DDS, no nodes)
// gives verdicts, margins and traces bit-identical to the DDS rig (rig-plant and rig-scas
// processes, the reference), through RigFlier and through `clearance run` into the database.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "clearance/campaign/campaign.h"
#include "clearance/criteria/manoeuvre.h"
#include "clearance/runner/hil.h"
#include "clearance/util/error.h"
#include "web/json_reader.h"
#include "rig/rig_flier.h"
#include "tests/rig/campaign_rig_fixture.h"

using namespace clearrig;

namespace {

// Pitch step, doublet and sweep with sensor noise, quantisation, a delay and a rate limit.
const char* kCampaign = R"(campaign: rig-inprocess-test
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 0}
  - {name: M_w_scale, range: [0.0, 3.0], nominal: 1.0}
criteria:
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 20, overshoot_pct: 95}
  - {name: doublet_return, type: doublet_response, return_band_pct: 10, return_time_s: 8, peak_pct: 200, dt_s: 0.005}
  - {name: sweep_fr, type: frequency_response, gain_error_db: 1.0, phase_error_deg: 10, peak_db: 6, dt_s: 0.005}
stages:
  - name: fly
    method: hil
    points: named
    named: [{tilt_deg: 0}, {tilt_deg: 45, M_w_scale: 2.0}]
    manoeuvres:
      - pitch_step
      - {doublet: {amplitude_deg: 3, half_period_s: 1.0, tail_s: 10}}
      - {sweep: {amplitude_deg: 2, f0_hz: 0.05, f1_hz: 1.0, duration_s: 20, tail_s: 10}}
rig:
  plant_rate_hz: 200
  start_s: 0.5
  noise_seed: 2026
  sensors:
    theta: {noise_std: 0.0005, quantum: 0.0001}
    q: {noise_std: 0.001, delay_steps: 1}
  actuators:
    d_flelv_CP: {min_pct: -100, max_pct: 100, rate_limit: 400}
)";

std::string InProcess(const std::string& text) { return text + "  mode: inprocess\n"; }

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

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

TEST(RigInProcessCampaign, the_flier_gives_verdicts_and_traces_bit_identical_to_the_dds_rig) {
  test::SuiteRig dds;
  dds.Start(kCampaign, "dds.yaml");
  const clearance::CampaignSpec in_spec = clearance::ParseCampaign(InProcess(kCampaign), "inprocess.yaml");
  ASSERT_EQ(in_spec.rig.mode, clearance::RigMode::kInProcess);
  rig::CampaignRig in(in_spec, in_spec.rig, rig::RigStartOptions{});
  EXPECT_EQ(in.domain(), -1);
  EXPECT_EQ(in.local(), nullptr);
  const clearance::HilPlan plan = StagePlan(*dds.spec), in_plan = StagePlan(in_spec);
  ASSERT_EQ(plan.runs.size(), 3u);
  bool some_fail = false, some_pass = false;
  for (const double tilt : {0.0, 45.0}) {
    Eigen::VectorXd u = dds.spec->space.Nominal();
    u(0) = tilt;
    if (tilt > 0) u(1) = 2.0;
    const clearance::HilRunRecord a = dds.rig->flier().Fly(u, plan);
    const clearance::HilRunRecord b = in.flier().Fly(u, in_plan);
    ASSERT_NE(a.verdict, clearance::HilVerdict::kRigFault) << a.fault;
    EXPECT_EQ(a.verdict, b.verdict) << "tilt " << tilt;
    EXPECT_TRUE(SameBits(a.margin, b.margin)) << a.margin << " vs " << b.margin;
    ASSERT_EQ(a.verdicts.size(), b.verdicts.size());
    for (std::size_t k = 0; k < a.verdicts.size(); ++k) {
      EXPECT_EQ(a.verdicts[k].pass, b.verdicts[k].pass) << k;
      EXPECT_TRUE(SameBits(a.verdicts[k].margin, b.verdicts[k].margin)) << k << ": " << a.verdicts[k].margin << " vs " << b.verdicts[k].margin;
      some_fail = some_fail || !a.verdicts[k].pass;
      some_pass = some_pass || a.verdicts[k].pass;
    }
    EXPECT_EQ(a.channel_names, b.channel_names);
    ASSERT_EQ(a.trace.size(), b.trace.size());
    ASSERT_GT(a.trace.size(), 100u);
    std::size_t differing = 0;
    for (std::size_t k = 0; k < a.trace.size(); ++k) {
      if (a.trace[k].step != b.trace[k].step || a.trace[k].values.size() != b.trace[k].values.size()) ++differing;
      else
        for (std::size_t j = 0; j < a.trace[k].values.size(); ++j) differing += SameBits(a.trace[k].values[j], b.trace[k].values[j]) ? 0 : 1;
    }
    EXPECT_EQ(differing, 0u) << "tilt " << tilt;
    EXPECT_NE(b.details_json.find("\"transport\":\"inprocess\""), std::string::npos) << b.details_json;
    EXPECT_EQ(a.details_json.find("\"transport\""), std::string::npos);
  }
  // Not a trivial comparison: the points give both passing and failing criteria.
  EXPECT_TRUE(some_fail);
  EXPECT_TRUE(some_pass);
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("clearrig-inproc-" + std::to_string(::getpid()) + "-" + name)).string();
}

int RunCampaign(const std::string& yaml, const std::string& name, const std::string& db, std::string* err) {
  const std::string file = TempPath(name);
  std::ofstream(file) << yaml;
  const std::string cmd = std::string(CLEARANCE_EXE) + " run " + file + " --db " + db + " --quiet 2>" + file + ".err";
  const int status = std::system(cmd.c_str());
  std::ifstream in(file + ".err");
  *err = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(file);
  std::filesystem::remove(file + ".err");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The stored hil runs of the campaign's first stage, without what a transport may change
/// (wall times, node statistics, run ids, the transport's name).
std::vector<nlohmann::json> StoredRuns(const std::string& db) {
  clearrig::web::JsonReader reader(db);
  const auto runs = reader.HilRuns(1, 1, 10, 0);
  std::vector<nlohmann::json> out;
  if (!runs) return out;
  for (const auto& item : (*runs)["items"]) {
    nlohmann::json r = *reader.HilRun(item["id"].get<std::int64_t>());
    nlohmann::json kept = {{"point_label", r["point_label"]}, {"params", r["params"]}, {"verdict", r["verdict"]},
                           {"margin", r["margin"]}, {"verdicts", r["verdicts"]}, {"model", r["model"]},
                           {"agreement", r["agreement"]}, {"fault", r["fault"]}, {"trace", r["trace"]}};
    for (const auto& run : r["details"]["runs"]) kept["runs"].push_back({{"verdicts", run["verdicts"]}, {"metrics", run["metrics"]}, {"steps", run["steps"]}});
    kept["model_runs"] = r["details"]["model_runs"];
    out.push_back(kept);
  }
  return out;
}

TEST(RigInProcessCampaign, clearance_run_stores_the_same_verdicts_and_traces_as_the_dds_rig) {
  const std::string db_dds = TempPath("dds.db"), db_in = TempPath("in.db");
  std::filesystem::remove(db_dds);
  std::filesystem::remove(db_in);
  std::string err;
  ASSERT_EQ(RunCampaign(kCampaign, "dds.yaml", db_dds, &err), 0) << err;
  ASSERT_EQ(RunCampaign(InProcess(kCampaign), "in.yaml", db_in, &err), 0) << err;
  const auto a = StoredRuns(db_dds), b = StoredRuns(db_in);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k]["verdict"], b[k]["verdict"]) << k;
    EXPECT_EQ(a[k]["margin"], b[k]["margin"]) << k;
    EXPECT_EQ(a[k]["verdicts"], b[k]["verdicts"]) << k;
    EXPECT_EQ(a[k]["trace"], b[k]["trace"]) << k;
    EXPECT_EQ(a[k], b[k]) << k;  // and everything else stored that does not name the transport
  }
  EXPECT_NE(a[0]["verdict"], a[1]["verdict"]);  // one point passes, one fails
  std::filesystem::remove(db_dds);
  std::filesystem::remove(db_in);
}

TEST(RigInProcessCampaign, real_time_in_process_is_a_located_error) {
  try {
    (void)clearance::ParseCampaign(InProcess(std::string(kCampaign) + "  step: realtime\n"), "rt.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const clearance::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rt.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lockstep only"), std::string::npos) << e.what();
  }
}

}  // namespace
