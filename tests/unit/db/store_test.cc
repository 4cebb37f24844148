// Round trips of every record type through SqliteStore and the API documents (web::JsonReader), pagination, bad
// queries, and the resume queries.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "clearance/campaign/campaign_hash.h"
#include "clearance/results/memory_sink.h"
#include "db/queries.h"
#include "web/json_reader.h"
#include "db/sqlite_store.h"
#include "tests/unit/db/db_test_util.h"

namespace clearrig::db {
namespace {

using nlohmann::json;
using web::BadQuery;
using web::kMaxLimit;
using web::ParseVerdictFilter;
using web::VerdictFilter;
using Reader = web::JsonReader;  // the documents the API serves, from the typed read side
using clearance::BoxLabel;
using clearance::BoxRecord;
using clearance::CampaignStatus;
using clearance::HilRunRecord;
using clearance::HilVerdict;
using clearance::MethodKind;
using clearance::MuPointRecord;
using clearance::ProbabilityRecord;
using clearance::SampleRecord;
using clearance::StageStatus;
using testing::MakeCampaign;
using testing::MakeStage;
using testing::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SampleRecord Sample(std::int64_t i, double v, double m, double h) {
  SampleRecord s;
  s.index = i;
  s.params = {v, m, h};
  // stability margin decreases with V; damping always passes.
  const double stab = 25.0 - v;
  s.verdicts = {{stab > 0, stab}, {true, 0.5}};
  s.pass = stab > 0;
  s.min_margin = std::min(stab, 0.5);
  return s;
}

class StoreTest : public ::testing::Test {
 protected:
  TempDir dir_;
  std::string path_ = dir_.File("results.db");
};

TEST_F(StoreTest, campaign_and_stages_round_trip_through_reader) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  store.UpdateProgress(cid, 40, 100);
  store.FinishStage(sid, StageStatus::kCompleted, R"({"cleared_fraction":0.75})", 27);
  store.FinishCampaign(cid, CampaignStatus::kInterrupted);

  Reader reader(path_);
  auto c = reader.Campaign(cid);
  ASSERT_TRUE(c);
  EXPECT_EQ((*c)["name"], "demo");
  EXPECT_EQ((*c)["status"], "interrupted");
  EXPECT_EQ((*c)["seed"], 7);
  EXPECT_EQ((*c)["text"], "name: demo\nseed: 7\n");
  EXPECT_EQ((*c)["text_hash"], clearance::HashCampaignText("name: demo\nseed: 7\n"));
  EXPECT_EQ((*c)["progress"]["done"], 40);
  EXPECT_DOUBLE_EQ((*c)["progress"]["fraction"].get<double>(), 0.4);
  EXPECT_FALSE((*c)["finished_utc"].is_null());
  ASSERT_EQ((*c)["stages"].size(), 1u);
  const auto& st = (*c)["stages"][0];
  EXPECT_EQ(st["method"], "grid");
  EXPECT_EQ(st["status"], "completed");
  EXPECT_EQ(st["summary"]["cleared_fraction"], 0.75);
  EXPECT_EQ(st["settings"]["resolution"], 3);
  EXPECT_EQ(st["evaluation_count"], 27);
  EXPECT_EQ(st["parameters"][1]["name"], "m");
  EXPECT_EQ(st["parameters"][1]["nominal"], 4.0);
  EXPECT_EQ(st["parameters"][2]["hi"], 200.0);
  EXPECT_EQ(st["criteria"][1], "damping");
  EXPECT_FALSE(reader.Campaign(cid + 1).has_value());

  auto stages = store.Stages(cid);
  ASSERT_EQ(stages.size(), 1u);
  EXPECT_EQ(stages[0].summary_json, R"({"cleared_fraction":0.75})");
  EXPECT_EQ(stages[0].parameter_lo, (std::vector<double>{10.0, 3.0, 0.0}));
}

TEST_F(StoreTest, list_campaigns_is_newest_first_and_paginated) {
  SqliteStore store(path_);
  for (int i = 0; i < 5; ++i) store.BeginCampaign(MakeCampaign("c" + std::to_string(i)));
  Reader reader(path_);
  auto page = reader.ListCampaigns(2, 1);
  EXPECT_EQ(page["total"], 5);
  EXPECT_EQ(page["limit"], 2);
  EXPECT_EQ(page["offset"], 1);
  ASSERT_EQ(page["items"].size(), 2u);
  EXPECT_EQ(page["items"][0]["id"], 4);
  EXPECT_EQ(page["items"][1]["id"], 3);
  EXPECT_EQ(page["items"][0]["status"], "running");
  EXPECT_TRUE(page["items"][0]["finished_utc"].is_null());
  EXPECT_EQ(reader.ListCampaigns(10, 5)["items"].size(), 0u);
  EXPECT_EQ(reader.ListCampaigns(kMaxLimit, 0)["items"].size(), 5u);
  EXPECT_THROW(reader.ListCampaigns(kMaxLimit + 1, 0), BadQuery);
  EXPECT_THROW(reader.ListCampaigns(-1, 0), BadQuery);
  EXPECT_THROW(reader.ListCampaigns(10, -3), BadQuery);
}

TEST_F(StoreTest, failing_samples_come_lowest_margin_first_with_names) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kProbabilistic));
  std::vector<SampleRecord> batch;
  for (int i = 0; i < 10; ++i) batch.push_back(Sample(i, 20.0 + i, 4.0, 100.0));  // V 20..29
  store.WriteSamples(sid, batch);

  Reader reader(path_);
  auto fail = reader.Samples(cid, sid, VerdictFilter::kFail, 2, 0);
  ASSERT_TRUE(fail);
  EXPECT_EQ((*fail)["total"], 5);  // V = 25..29 fail (margin 25 - V is not positive)
  ASSERT_EQ((*fail)["items"].size(), 2u);
  EXPECT_EQ((*fail)["items"][0]["index"], 9);
  EXPECT_EQ((*fail)["items"][0]["min_margin"], -4.0);
  EXPECT_EQ((*fail)["items"][0]["params"]["V"], 29.0);
  EXPECT_EQ((*fail)["items"][0]["verdicts"][0]["criterion"], "stability");
  EXPECT_EQ((*fail)["items"][0]["verdicts"][0]["pass"], false);
  EXPECT_EQ((*fail)["items"][0]["verdicts"][1]["margin"], 0.5);
  EXPECT_EQ((*fail)["items"][1]["index"], 8);
  auto rest = reader.Samples(cid, sid, VerdictFilter::kFail, 10, 2);
  ASSERT_EQ((*rest)["items"].size(), 3u);
  EXPECT_EQ((*rest)["items"][1]["index"], 6);
  EXPECT_EQ((*rest)["items"][2]["min_margin"], 0.0);
  EXPECT_EQ((*reader.Samples(cid, sid, VerdictFilter::kPass, 100, 0))["total"], 5);
  EXPECT_EQ((*reader.Samples(cid, sid, VerdictFilter::kAll, 100, 0))["items"].size(), 10u);
  EXPECT_FALSE(reader.Samples(cid + 1, sid, VerdictFilter::kFail, 10, 0).has_value());
  EXPECT_FALSE(reader.Samples(cid, sid + 1, VerdictFilter::kFail, 10, 0).has_value());
  EXPECT_THROW(reader.Samples(cid, sid, VerdictFilter::kFail, kMaxLimit + 1, 0), BadQuery);
  EXPECT_THROW(ParseVerdictFilter("failed"), BadQuery);

  auto worst = store.WorstSamples(sid, 3);
  ASSERT_EQ(worst.size(), 3u);
  EXPECT_EQ(worst[0].index, 9);
  EXPECT_EQ(worst[0].params, (std::vector<double>{29.0, 4.0, 100.0}));
  EXPECT_FALSE(worst[0].verdicts[0].pass);
  EXPECT_DOUBLE_EQ(worst[2].min_margin, -2.0);
}

TEST_F(StoreTest, resume_sees_stored_indices_and_never_duplicates) {
  SqliteStore store(path_);
  const auto campaign = MakeCampaign();
  const auto cid = store.BeginCampaign(campaign);
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  store.WriteSamples(sid, {Sample(0, 10, 4, 100), Sample(2, 12, 4, 100)});
  store.FinishCampaign(cid, CampaignStatus::kInterrupted);

  // GIVEN an interrupted campaign WHEN it is found by hash and its stage begun again
  auto found = store.FindCampaign(campaign.text_hash);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->id, cid);
  EXPECT_EQ(found->status, CampaignStatus::kInterrupted);
  EXPECT_FALSE(store.FindCampaign("0000000000000000").has_value());
  store.ReopenCampaign(cid);
  EXPECT_EQ(store.FindCampaign(campaign.text_hash)->status, CampaignStatus::kRunning);
  EXPECT_EQ(store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid)), sid);
  // THEN the stored indices are reported and re-writing them changes nothing
  EXPECT_EQ(store.StoredSampleIndices(sid), (std::vector<std::int64_t>{0, 2}));
  store.WriteSamples(sid, {Sample(1, 11, 4, 100), Sample(2, 12, 4, 100)});
  EXPECT_EQ(store.StoredSampleIndices(sid), (std::vector<std::int64_t>{0, 1, 2}));
  // a stage stored with other parameters is not silently reused
  auto other = MakeStage(cid, 0, MethodKind::kGrid);
  other.parameter_names = {"a", "b", "c"};
  EXPECT_THROW(store.BeginStage(other), std::invalid_argument);
}

// clearance merge: the chunk rows of another file's stage copied as stored, their samples read
// back decoded as written; an index already stored (overlapping shards) or a chunk of another
// shape is refused and nothing of that copy is stored.
TEST_F(StoreTest, sample_chunks_import_from_another_database) {
  const std::string shard = dir_.File("shard.db");
  std::int64_t shard_stage = 0;
  {
    SqliteStore s(shard);
    const auto cid = s.BeginCampaign(MakeCampaign());
    shard_stage = s.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
    s.WriteSamples(shard_stage, {Sample(4, 30, 4, 100), Sample(5, 20, 4, 100)});
    s.WriteSamples(shard_stage, {Sample(6, 26, 4, 100)});
  }
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  store.WriteSamples(sid, {Sample(0, 10, 4, 100)});
  clearrig::db::Connection from(shard, /*read_only=*/true);
  EXPECT_EQ(store.ImportSampleChunks(sid, from, shard_stage), 3);
  EXPECT_EQ(store.StoredSampleIndices(sid), (std::vector<std::int64_t>{0, 4, 5, 6}));
  const auto worst = store.WorstSamples(sid, 10);  // V 30 and 26 fail, lowest margin first
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_EQ(worst[0].index, 4);
  EXPECT_EQ(worst[0].params, (std::vector<double>{30, 4, 100}));
  EXPECT_EQ(worst[1].index, 6);
  EXPECT_DOUBLE_EQ(worst[1].min_margin, -1.0);
  // the same chunks again: index 4 is stored already
  EXPECT_THROW(store.ImportSampleChunks(sid, from, shard_stage), std::invalid_argument);
  EXPECT_EQ(store.StoredSampleIndices(sid).size(), 4u);
  // a stage of another shape (one criterion) does not take them
  auto narrow = MakeStage(cid, 1, MethodKind::kGrid);
  narrow.criterion_names = {"only"};
  const auto nid = store.BeginStage(narrow);
  EXPECT_THROW(store.ImportSampleChunks(nid, from, shard_stage), std::invalid_argument);
  EXPECT_TRUE(store.StoredSampleIndices(nid).empty());
}

TEST_F(StoreTest, writes_check_sizes_and_ids) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  SampleRecord bad = Sample(0, 1, 2, 3);
  bad.params.pop_back();
  EXPECT_THROW(store.WriteSamples(sid, {Sample(1, 1, 2, 3), bad}), std::invalid_argument);
  EXPECT_TRUE(store.StoredSampleIndices(sid).empty());  // the whole batch was refused
  EXPECT_THROW(store.WriteSamples(sid + 7, {Sample(0, 1, 2, 3)}), std::invalid_argument);
  EXPECT_THROW(store.BeginStage(MakeStage(cid + 7, 0, MethodKind::kGrid)), std::invalid_argument);
  EXPECT_THROW(store.FinishStage(sid, StageStatus::kCompleted, "not json", 0),
               std::invalid_argument);
}

TEST_F(StoreTest, grid_map_slices_snap_to_grid_values_and_give_cell_bounds) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  // 3 x 3 x 2 grid: V in {10,20,30}, m in {3,4,5}, h in {0,200}
  std::vector<SampleRecord> batch;
  std::int64_t i = 0;
  for (double h : {0.0, 200.0})
    for (double m : {3.0, 4.0, 5.0})
      for (double v : {10.0, 20.0, 30.0}) batch.push_back(Sample(i++, v, m, h));
  store.WriteSamples(sid, batch);

  Reader reader(path_);
  // nominal h = 100 is equidistant; the nearest stored value found first (0) is used
  auto map = reader.MapSlice(cid, sid, "V", "m", {{"h", 190.0}}, 100, 0);
  ASSERT_TRUE(map);
  EXPECT_EQ((*map)["kind"], "cells");
  EXPECT_EQ((*map)["at"]["h"], 200.0);
  EXPECT_EQ((*map)["total"], 9);
  EXPECT_EQ((*map)["counts"]["cleared"], 6);  // V = 10, 20 pass; V = 30 fails
  const auto& first = (*map)["items"][0];
  EXPECT_EQ(first["index"], 9);
  EXPECT_EQ(first["x"], json::array({5.0, 15.0}));  // mirrored half-cell at the edge
  EXPECT_EQ(first["y"], json::array({2.5, 3.5}));
  EXPECT_EQ(first["label"], "cleared");
  const auto& last = (*map)["items"][8];
  EXPECT_EQ(last["x"], json::array({25.0, 35.0}));
  EXPECT_EQ(last["label"], "not_cleared");
  EXPECT_EQ(last["margin"], -5.0);

  auto page = reader.MapSlice(cid, sid, "V", "m", {}, 4, 8);
  EXPECT_EQ((*page)["items"].size(), 1u);
  EXPECT_EQ((*page)["total"], 9);

  EXPECT_THROW(reader.MapSlice(cid, sid, "V", "alpha", {}, 10, 0), BadQuery);
  EXPECT_THROW(reader.MapSlice(cid, sid, "V", "V", {}, 10, 0), BadQuery);
  EXPECT_THROW(reader.MapSlice(cid, sid, "V", "m", {{"V", 1.0}}, 10, 0), BadQuery);
  EXPECT_THROW(reader.MapSlice(cid, sid, "V", "m", {{"zz", 1.0}}, 10, 0), BadQuery);
  EXPECT_THROW(reader.MapSlice(cid, sid, "V", "m", {{"h", kNaN}}, 10, 0), BadQuery);
  EXPECT_THROW(reader.MapSlice(cid, sid, "V", "m", {}, kMaxLimit + 1, 0), BadQuery);
  EXPECT_FALSE(reader.MapSlice(cid + 1, sid, "V", "m", {}, 10, 0).has_value());
}

TEST_F(StoreTest, box_map_slice_keeps_boxes_containing_the_slice_value) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kPolynomial));
  auto box = [](std::int64_t i, double h_lo, double h_hi, BoxLabel label) {
    BoxRecord b;
    b.index = i;
    b.lo = {10.0 + static_cast<double>(i), 3.0, h_lo};
    b.hi = {11.0 + static_cast<double>(i), 5.0, h_hi};
    b.label = label;
    b.margin = i == 2 ? kNaN : 0.1 * static_cast<double>(i);
    b.fit_error = 0.01;
    b.depth = static_cast<int>(i);
    return b;
  };
  store.WriteBoxes(sid, {box(0, 0, 100, BoxLabel::kCleared), box(1, 100, 200, BoxLabel::kNotCleared),
                         box(2, 50, 150, BoxLabel::kUndetermined), box(3, 150, 200, BoxLabel::kCleared)});
  store.WriteBoxes(sid, {box(0, 0, 100, BoxLabel::kNotCleared)});  // duplicate index ignored

  Reader reader(path_);
  auto map = reader.MapSlice(cid, sid, "V", "m", {}, 100, 0);  // h nominal = 100
  ASSERT_TRUE(map);
  EXPECT_EQ((*map)["kind"], "boxes");
  EXPECT_EQ((*map)["total"], 3);
  EXPECT_EQ((*map)["counts"]["cleared"], 1);
  EXPECT_EQ((*map)["counts"]["undetermined"], 1);
  const auto& items = (*map)["items"];
  EXPECT_EQ(items[0]["label"], "cleared");
  EXPECT_EQ(items[0]["x"], json::array({10.0, 11.0}));
  EXPECT_EQ(items[0]["y"], json::array({3.0, 5.0}));
  EXPECT_EQ(items[2]["index"], 2);
  EXPECT_TRUE(items[2]["margin"].is_null());
  EXPECT_EQ(items[2]["depth"], 2);
  EXPECT_EQ(items[1]["fit_error"], 0.01);
  auto high = reader.MapSlice(cid, sid, "V", "m", {{"h", 175.0}}, 100, 0);
  EXPECT_EQ((*high)["total"], 2);
  EXPECT_EQ((*high)["items"][1]["index"], 3);
  // the "m" x "h" slice at V = 12.5 holds only box 2
  auto other = reader.MapSlice(cid, sid, "m", "h", {{"V", 12.5}}, 100, 0);
  ASSERT_EQ((*other)["items"].size(), 1u);
  EXPECT_EQ((*other)["items"][0]["y"], json::array({50.0, 150.0}));
}

TEST_F(StoreTest, probabilities_round_trip_with_degradation_curves) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kProbabilistic));
  std::vector<ProbabilityRecord> est;
  for (double rho : {1.5, 0.0, 1.0}) {
    ProbabilityRecord p;
    p.criterion = "stability";
    p.candidate = "K_table4";
    p.rho = rho;
    p.n = 1000;
    p.passes = static_cast<std::int64_t>(1000 - 100 * rho);
    p.p_hat = static_cast<double>(p.passes) / 1000.0;
    p.ci_lo = p.p_hat - 0.02;
    p.ci_hi = std::min(1.0, p.p_hat + 0.02);
    p.confidence = 0.95;
    p.chernoff_eps = 0.043;
    est.push_back(p);
  }
  ProbabilityRecord other = est[0];
  other.candidate = "K_rgs";
  other.chernoff_eps = kNaN;
  est.push_back(other);
  store.WriteProbabilities(sid, est);
  est[2].passes = 901;  // same key replaces
  store.WriteProbabilities(sid, {est[2]});

  Reader reader(path_);
  auto p = reader.Probabilities(cid, sid);
  ASSERT_TRUE(p);
  ASSERT_EQ((*p)["items"].size(), 4u);
  ASSERT_EQ((*p)["curves"].size(), 2u);
  const auto& table4 = (*p)["curves"][1];
  EXPECT_EQ(table4["candidate"], "K_table4");
  ASSERT_EQ(table4["points"].size(), 3u);
  EXPECT_EQ(table4["points"][0]["rho"], 0.0);
  EXPECT_EQ(table4["points"][1]["passes"], 901);
  EXPECT_EQ(table4["points"][2]["p_hat"], 0.85);
  EXPECT_TRUE((*p)["items"][0]["chernoff_eps"].is_null());
  EXPECT_EQ((*p)["items"][1]["confidence"], 0.95);
  EXPECT_FALSE(reader.Probabilities(cid, sid + 1).has_value());
}

TEST_F(StoreTest, mu_curves_round_trip_per_design_point_with_peaks) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kMu));
  std::vector<MuPointRecord> pts;
  for (const char* dp : {"tilt_90", "tilt_0"})
    for (double w : {10.0, 0.1, 1.0}) {
      pts.push_back({dp, "j_rp", w, 1.0 / (1.0 + std::abs(std::log10(w))), 0.9 / (1.0 + w)});
      pts.push_back({dp, "inv_ws", w, 2.0 * w, kNaN});
    }
  store.WriteMu(sid, pts);
  Reader reader(path_);
  auto mu = reader.Mu(cid, sid);
  ASSERT_TRUE(mu);
  ASSERT_EQ((*mu)["design_points"].size(), 2u);
  const auto& dp = (*mu)["design_points"][0];
  EXPECT_EQ(dp["name"], "tilt_90");  // storage order, not alphabetical
  EXPECT_EQ(dp["curves"]["j_rp"]["frequency_rad_s"], json::array({0.1, 1.0, 10.0}));
  EXPECT_EQ(dp["peaks"]["j_rp"]["upper"], 1.0);
  EXPECT_EQ(dp["peaks"]["j_rp"]["frequency_rad_s"], 1.0);
  EXPECT_DOUBLE_EQ(dp["peaks"]["j_rp"]["lower"].get<double>(), 0.45);
  EXPECT_TRUE(dp["curves"]["inv_ws"]["lower"][0].is_null());
  EXPECT_EQ(dp["peaks"]["inv_ws"]["frequency_rad_s"], 10.0);
}

TEST_F(StoreTest, hil_run_round_trips_with_trace_and_retry_replaces) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kHil));
  HilRunRecord run;
  run.point_index = 3;
  run.point_label = "worst:grid#17";
  run.params = {22.0, 4.5, 50.0};
  run.verdict = HilVerdict::kRigFault;
  run.margin = kNaN;
  run.fault = "rig-scas silent for 120 ms";
  const auto first = store.WriteHilRun(sid, run);
  run.verdict = HilVerdict::kFail;
  run.margin = -0.25;
  run.verdicts = {{false, -0.25}, {true, 0.1}};
  run.model_pass = true;
  run.model_margin = 0.05;
  run.fault.clear();
  run.details_json = R"({"manoeuvre":"pitch_step"})";
  run.channel_names = {"theta_rad", "q_rad_s"};
  for (int k = 0; k < 4; ++k) run.trace.push_back({k * 10, 0.01 * k, {0.1 * k, -0.2 * k}});
  run.station = "bench-b";
  const auto second = store.WriteHilRun(sid, run);
  EXPECT_NE(first, second);
  const auto stored = store.StoredHilRuns(sid);  // what a resumed stage counts
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0].id, second);
  EXPECT_EQ(stored[0].point_index, 3);
  EXPECT_EQ(stored[0].point_label, "worst:grid#17");
  EXPECT_EQ(stored[0].verdict, HilVerdict::kFail);
  EXPECT_EQ(stored[0].margin, -0.25);
  EXPECT_TRUE(stored[0].model_pass);
  EXPECT_EQ(stored[0].model_margin, 0.05);
  EXPECT_EQ(stored[0].fault, "");
  EXPECT_EQ(stored[0].station, "bench-b");

  Reader reader(path_);
  EXPECT_FALSE(reader.HilRun(first).has_value());
  auto r = reader.HilRun(second);
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)["campaign_id"], cid);
  EXPECT_EQ((*r)["verdict"], "fail");
  EXPECT_EQ((*r)["margin"], -0.25);
  EXPECT_EQ((*r)["params"]["m"], 4.5);
  EXPECT_EQ((*r)["model"]["pass"], true);
  EXPECT_EQ((*r)["agreement"], false);
  EXPECT_EQ((*r)["verdicts"][1]["criterion"], "damping");
  EXPECT_EQ((*r)["details"]["manoeuvre"], "pitch_step");
  EXPECT_EQ((*r)["trace"]["step"], json::array({0, 10, 20, 30}));
  EXPECT_DOUBLE_EQ((*r)["trace"]["time_s"][3].get<double>(), 0.03);
  EXPECT_DOUBLE_EQ((*r)["trace"]["values"]["q_rad_s"][2].get<double>(), -0.4);
  auto list = reader.HilRuns(cid, sid, 10, 0);
  ASSERT_TRUE(list);
  EXPECT_EQ((*list)["total"], 1);
  EXPECT_EQ((*list)["items"][0]["point_label"], "worst:grid#17");
  EXPECT_FALSE(reader.HilRuns(cid, sid + 1, 10, 0).has_value());
}

TEST_F(StoreTest, reader_sees_a_consistent_snapshot_while_the_store_writes) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kProbabilistic));
  Reader reader(path_);
  for (int b = 0; b < 20; ++b) {
    std::vector<SampleRecord> batch;
    for (int i = 0; i < 50; ++i) batch.push_back(Sample(b * 50 + i, 20.0 + i % 10, 4, 100));
    store.WriteSamples(sid, batch);
    auto all = reader.Samples(cid, sid, VerdictFilter::kAll, 0, 0);
    EXPECT_EQ((*all)["total"], 50 * (b + 1));
  }
}

TEST_F(StoreTest, large_batches_split_into_chunks_and_rank_across_them) {
  SqliteStore store(path_);
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kProbabilistic));
  // 10 000 samples in reverse index order, margins -(i mod 1000) / 100, one NaN margin,
  // and duplicates inside the batch.
  std::vector<SampleRecord> batch;
  for (std::int64_t i = 9999; i >= 0; --i) {
    SampleRecord s = Sample(i, 30.0, 4.0, 100.0);
    s.min_margin = -static_cast<double>(i % 1000) / 100.0;
    if (i == 4321) s.min_margin = kNaN;
    batch.push_back(s);
  }
  batch.push_back(batch.front());
  store.WriteSamples(sid, batch);
  const auto idx = store.StoredSampleIndices(sid);
  ASSERT_EQ(idx.size(), 10000u);
  EXPECT_EQ(idx.front(), 0);
  EXPECT_EQ(idx.back(), 9999);
  auto worst = store.WorstSamples(sid, 12);
  ASSERT_EQ(worst.size(), 12u);
  EXPECT_EQ(worst[0].index, 4321);  // unknown margin ranks worst
  // then margin -9.99 at i = 999, 1999, ..., 9999 (ties by index)
  EXPECT_EQ(worst[1].index, 999);
  EXPECT_EQ(worst[10].index, 9999);
  EXPECT_DOUBLE_EQ(worst[11].min_margin, -9.98);
  EXPECT_EQ(worst[11].index, 998);
  EXPECT_EQ(worst[5].params, (std::vector<double>{30.0, 4.0, 100.0}));
  Reader reader(path_);
  auto page = reader.Samples(cid, sid, VerdictFilter::kAll, 3, 9997);
  ASSERT_EQ((*page)["items"].size(), 3u);
  EXPECT_EQ((*page)["items"][2]["min_margin"], 0.0);
  EXPECT_EQ((*page)["items"][2]["index"], 9000);
  EXPECT_EQ((*reader.Campaign(cid))["stages"][0]["counts"]["samples"], 10000);
}

TEST(StoreMemoryTest, in_memory_database_works_for_functional_tests) {
  SqliteStore store(":memory:");
  const auto cid = store.BeginCampaign(MakeCampaign());
  const auto sid = store.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  store.WriteSamples(sid, {Sample(5, 30, 4, 100)});
  EXPECT_EQ(store.WorstSamples(sid, 10).size(), 1u);
  EXPECT_EQ(store.IntegrityCheck(), "ok");
}

TEST(MemorySinkTest, mirrors_store_semantics) {
  clearance::MemorySink sink;
  const auto cid = sink.BeginCampaign(MakeCampaign());
  const auto sid = sink.BeginStage(MakeStage(cid, 0, MethodKind::kGrid));
  EXPECT_EQ(sink.BeginStage(MakeStage(cid, 0, MethodKind::kGrid)), sid);
  sink.WriteSamples(sid, {Sample(2, 30, 4, 100), Sample(0, 26, 4, 100), Sample(1, 10, 4, 100)});
  sink.WriteSamples(sid, {Sample(2, 10, 4, 100)});  // ignored: already stored
  EXPECT_EQ(sink.StoredSampleIndices(sid), (std::vector<std::int64_t>{0, 1, 2}));
  auto worst = sink.WorstSamples(sid, 5);
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_EQ(worst[0].index, 2);
  EXPECT_THROW(sink.WriteSamples(sid + 1, {}), std::invalid_argument);
  EXPECT_EQ(sink.FindCampaign(MakeCampaign().text_hash)->id, cid);
}

TEST(RecordsTest, enum_spellings_round_trip_and_hash_is_fnv1a) {
  EXPECT_EQ(clearance::ParseMethodKind("polynomial"), MethodKind::kPolynomial);
  EXPECT_EQ(clearance::ParseBoxLabel("not_cleared"), BoxLabel::kNotCleared);
  EXPECT_EQ(clearance::ParseHilVerdict("rig_fault"), HilVerdict::kRigFault);
  EXPECT_FALSE(clearance::ParseCampaignStatus("done").has_value());
  // FNV-1a 64 test vectors: "" -> cbf29ce484222325, "a" -> af63dc4c8601ec8c
  EXPECT_EQ(clearance::HashCampaignText(""), "cbf29ce484222325");
  EXPECT_EQ(clearance::HashCampaignText("a"), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace clearrig::db
