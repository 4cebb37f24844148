// The map endpoint streams its JSON text from the stored rows instead of building a document.
// These tests store stages with awkward numbers (thirds, subnormals, huge and tiny values,
// negative zero, NaN margins), build the expected document independently from the records that
// were written, and compare the served response with it field by field, numbers exactly.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/sqlite_store.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/server.h"

namespace clearrig::web {
namespace {

using clearance::BoxLabel;
using clearance::BoxRecord;
using clearance::SampleRecord;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Compares two parsed documents; every difference is reported with its JSON path. Floats must
/// be bit-identical (including the sign of zero) and stay floats; integers stay integers.
void ExpectSameJson(const json& want, const json& got, const std::string& path = "$") {
  if (want.is_number_float()) {
    ASSERT_TRUE(got.is_number_float()) << path << ": want float " << want.dump() << ", got "
                                       << got.dump();
    const double w = want.get<double>(), g = got.get<double>();
    EXPECT_TRUE(w == g && std::signbit(w) == std::signbit(g))
        << path << ": want " << want.dump() << ", got " << got.dump();
    return;
  }
  if (want.is_number_integer()) {
    ASSERT_TRUE(got.is_number_integer()) << path << ": want integer, got " << got.dump();
    EXPECT_EQ(want.get<std::int64_t>(), got.get<std::int64_t>()) << path;
    return;
  }
  ASSERT_EQ(want.type(), got.type()) << path << ": want " << want.dump() << ", got "
                                     << got.dump();
  if (want.is_object()) {
    for (const auto& [key, value] : want.items()) {
      ASSERT_TRUE(got.contains(key)) << path << ": missing key '" << key << "'";
      ExpectSameJson(value, got[key], path + "." + key);
    }
    for (const auto& [key, value] : got.items())
      EXPECT_TRUE(want.contains(key)) << path << ": unexpected key '" << key << "'";
  } else if (want.is_array()) {
    ASSERT_EQ(want.size(), got.size()) << path;
    for (std::size_t i = 0; i < want.size(); ++i)
      ExpectSameJson(want[i], got[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(want, got) << path;
  }
}

/// A double with all 53 bits of mantissa used, in [lo, hi).
double Awkward(std::mt19937_64& gen, double lo, double hi) {
  const double u = static_cast<double>(gen() >> 11) * 0x1p-53;
  return lo + (hi - lo) * u;
}

/// A finite value as a JSON number, anything else as null (the API's convention).
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

class WebMapTextTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    const std::string path = dir_->File("map.db");
    {
      db::SqliteStore store(path);
      clearance::CampaignRecord c;
      c.name = "maps";
      c.text = "name: maps\n";
      c.text_hash = clearance::HashCampaignText(c.text);
      campaign_ = store.BeginCampaign(c);

      // Polynomial stage over a, b, c: 600 boxes with full-precision bounds, some excluding
      // the nominal c = 0, margins and fit errors that need every digit (or are NaN). Negative
      // zero only in the bounds (blobs): SQLite REAL columns do not keep the sign of zero.
      clearance::StageRecord p = testing::DemoStage(campaign_, 0, "poly",
                                                    clearance::MethodKind::kPolynomial,
                                                    {"a", "b", "c"});
      p.parameter_nominal[0] = 1.0 / 3.0;  // the axes' own nominals play no part
      poly_ = store.BeginStage(p);
      std::mt19937_64 gen(20240611);
      const double special[] = {2.5, 5e-324, 1e-300, 1e-5, 1e-4, 1.0 / 3.0, 1e15, 1e16,
                                1e21, -2.5e-7, 0.1 + 0.2, 100.0, kNaN};
      for (int i = 0; i < 600; ++i) {
        BoxRecord b;
        b.index = 1000 - i;  // stored out of index order
        for (int k = 0; k < 3; ++k) {
          const double lo = Awkward(gen, k == 2 ? -1.0 : 0.0, k == 2 ? 0.5 : 3.0);
          b.lo.push_back(lo);
          b.hi.push_back(lo + Awkward(gen, 1e-9, 1.0));
        }
        if (i % 50 == 3) b.lo[0] = -0.0;
        if (i % 50 == 4) b.hi[1] = 1e-310;  // subnormal
        b.label = static_cast<BoxLabel>(i % 3);
        b.margin = i % 7 == 0 ? special[(i / 7) % 13] : Awkward(gen, -1e3, 1e3);
        b.fit_error = i % 11 == 0 ? kNaN : Awkward(gen, 0.0, 1e-6);
        b.depth = i % 17;
        boxes_.push_back(b);
      }
      store.WriteBoxes(poly_, boxes_);
      store.FinishStage(poly_, clearance::StageStatus::kCompleted, "{}", 600);

      // Grid stage over a, b (5 x 4 values, the a values uneven) and a probabilistic stage
      // with random points.
      grid_ = store.BeginStage(testing::DemoStage(campaign_, 1, "grid",
                                                  clearance::MethodKind::kGrid, {"a", "b"}));
      prob_ = store.BeginStage(testing::DemoStage(campaign_, 2, "prob",
                                                  clearance::MethodKind::kProbabilistic,
                                                  {"a", "b"}));
      std::vector<SampleRecord> grid, prob;
      const double as[] = {0.0, 0.1, 1.0 / 3.0, 2.75, 4.0}, bs[] = {0.0, 1.3, 2.6, 3.9};
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 5; ++i) {
          SampleRecord s;
          s.index = 5 * j + i;
          s.params = std::vector<double>{as[i], bs[j]};
          s.min_margin = (i + j) % 6 == 5 ? kNaN : 4.4 - as[i] - bs[j];
          s.pass = s.min_margin > 0;
          s.verdicts = {{s.pass, s.min_margin}};
          grid.push_back(s);
        }
      for (int i = 0; i < 300; ++i) {
        SampleRecord s;
        s.index = (i * 37) % 300;
        s.params = std::vector<double>{Awkward(gen, 0.0, 4.0), Awkward(gen, 0.0, 4.0)};
        s.min_margin = Awkward(gen, -1.0, 1.0);
        s.pass = s.min_margin > 0;
        s.verdicts = {{s.pass, s.min_margin}};
        prob.push_back(s);
      }
      store.WriteSamples(grid_, grid);
      store.WriteSamples(prob_, prob);
      grid_samples_ = grid;
      prob_samples_ = prob;

      // A completed campaign with a completed box stage (its map can be cached); the campaign
      // above is still running.
      c.name = "done";
      done_campaign_ = store.BeginCampaign(c);
      p.campaign_id = done_campaign_;
      done_poly_ = store.BeginStage(p);
      store.WriteBoxes(done_poly_, std::vector<BoxRecord>(boxes_.begin(), boxes_.begin() + 50));
      store.FinishStage(done_poly_, clearance::StageStatus::kCompleted, "{}", 50);
      store.FinishCampaign(done_campaign_, clearance::CampaignStatus::kCompleted);
    }
    ServerOptions o;
    o.listen = "127.0.0.1:0";
    o.db_path = path;
    o.threads = 2;
    server_ = new Server(o);
    server_->Start();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
    boxes_.clear();
    grid_samples_.clear();
    prob_samples_.clear();
  }

  static testing::HttpResponse GetMap(std::int64_t campaign, std::int64_t stage,
                                      const std::string& query, const std::string& headers = "") {
    return testing::Get(server_->port(), "/api/v1/campaigns/" + std::to_string(campaign) +
                                             "/methods/" + std::to_string(stage) + "/map?" + query,
                        headers);
  }

  static json Served(std::int64_t stage, const std::string& query) {
    const testing::HttpResponse r = testing::Get(
        server_->port(), "/api/v1/campaigns/" + std::to_string(campaign_) + "/methods/" +
                             std::to_string(stage) + "/map?" + query);
    EXPECT_EQ(r.status, 200) << query << "\n" << r.body.substr(0, 300);
    return json::parse(r.body);
  }

  static json Axis(const std::string& name, double lo, double hi) {
    return {{"name", name}, {"lo", lo}, {"hi", hi}};
  }

  // The box map on a, b at slice c = `c`, built from the written records.
  static json ExpectedBoxes(double c, std::int64_t limit, std::int64_t offset) {
    std::map<std::int64_t, const BoxRecord*> by_index;
    for (const auto& b : boxes_) by_index[b.index] = &b;
    json items = json::array();
    json counts = {{"cleared", 0}, {"not_cleared", 0}, {"undetermined", 0}};
    std::int64_t total = 0;
    for (const auto& [index, b] : by_index) {
      if (!(b->lo[2] <= c && c <= b->hi[2])) continue;
      const std::string label = clearance::ToString(b->label);
      counts[label] = counts[label].get<std::int64_t>() + 1;
      if (total++ < offset || static_cast<std::int64_t>(items.size()) >= limit) continue;
      items.push_back({{"index", index},
                       {"x", {b->lo[0], b->hi[0]}},
                       {"y", {b->lo[1], b->hi[1]}},
                       {"label", label},
                       {"margin", Num(b->margin)},
                       {"fit_error", Num(b->fit_error)},
                       {"depth", b->depth}});
    }
    return {{"campaign_id", campaign_}, {"stage_id", poly_},         {"method", "polynomial"},
            {"kind", "boxes"},          {"x", Axis("a", 0.0, 4.0)}, {"y", Axis("b", 0.0, 4.0)},
            {"at", {{"c", c}}},         {"counts", counts}, {"criterion", nullptr},          {"items", items},
            {"limit", limit},           {"offset", offset},          {"total", total}};
  }

  static testing::TempDir* dir_;
  static Server* server_;
  static std::int64_t campaign_, poly_, grid_, prob_, done_campaign_, done_poly_;
  static std::vector<BoxRecord> boxes_;
  static std::vector<SampleRecord> grid_samples_, prob_samples_;
};

testing::TempDir* WebMapTextTest::dir_ = nullptr;
Server* WebMapTextTest::server_ = nullptr;
std::int64_t WebMapTextTest::campaign_ = 0, WebMapTextTest::poly_ = 0, WebMapTextTest::grid_ = 0,
             WebMapTextTest::prob_ = 0, WebMapTextTest::done_campaign_ = 0,
             WebMapTextTest::done_poly_ = 0;
std::vector<BoxRecord> WebMapTextTest::boxes_;
std::vector<SampleRecord> WebMapTextTest::grid_samples_, WebMapTextTest::prob_samples_;

TEST_F(WebMapTextTest, BoxMapMatchesTheStoredBoxesFieldByField) {
  const json want = ExpectedBoxes(0.0, 10000, 0);
  ASSERT_GT(want["total"].get<int>(), 100);
  ASSERT_LT(want["total"].get<int>(), 600);  // the slice really filters
  ExpectSameJson(want, Served(poly_, "x=a&y=b"));
}

TEST_F(WebMapTextTest, BoxMapPagesAndSlicesMatchTooWithEveryDigitOfTheSliceValue) {
  const double c = -1.0 / 7.0;
  char at[64];
  std::snprintf(at, sizeof at, "at=c:%.17g", c);
  ExpectSameJson(ExpectedBoxes(c, 25, 40),
                 Served(poly_, std::string("x=a&y=b&limit=25&offset=40&") + at));
  ExpectSameJson(ExpectedBoxes(c, 1, 0), Served(poly_, std::string("x=a&y=b&limit=1&") + at));
}

TEST_F(WebMapTextTest, GridMapCellsMatchTheStoredSamples) {
  // Cell bounds: halfway to the neighbouring grid values, the outer halves mirrored.
  auto bounds = [](const std::vector<double>& v, std::size_t k) {
    const std::size_t n = v.size();
    const double l = k > 0 ? 0.5 * (v[k - 1] + v[k]) : v[0] - 0.5 * (v[1] - v[0]);
    const double r = k + 1 < n ? 0.5 * (v[k] + v[k + 1]) : v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]);
    return json::array({l, r});
  };
  const std::vector<double> as = {0.0, 0.1, 1.0 / 3.0, 2.75, 4.0}, bs = {0.0, 1.3, 2.6, 3.9};
  json items = json::array();
  json counts = {{"cleared", 0}, {"not_cleared", 0}};
  for (const auto& s : grid_samples_) {  // written in index order
    const auto i = static_cast<std::size_t>(s.index % 5), j = static_cast<std::size_t>(s.index / 5);
    const char* label = s.pass ? "cleared" : "not_cleared";
    counts[label] = counts[label].get<int>() + 1;
    items.push_back({{"index", s.index},
                     {"x", bounds(as, i)},
                     {"y", bounds(bs, j)},
                     {"x_value", as[i]},
                     {"y_value", bs[j]},
                     {"label", label},
                     {"margin", Num(s.min_margin)}});
  }
  const json want = {{"campaign_id", campaign_}, {"stage_id", grid_},
                     {"method", "grid"},         {"kind", "cells"},
                     {"x", Axis("a", 0.0, 4.0)}, {"y", Axis("b", 0.0, 4.0)},
                     {"at", json::object()},     {"counts", counts}, {"criterion", nullptr},
                     {"items", items},           {"limit", 10000},
                     {"offset", 0},              {"total", 20}};
  ExpectSameJson(want, Served(grid_, "x=a&y=b"));
}

TEST_F(WebMapTextTest, PointMapMatchesTheStoredSamplesInIndexOrder) {
  std::map<std::int64_t, const SampleRecord*> by_index;
  for (const auto& s : prob_samples_) by_index[s.index] = &s;
  json items = json::array();
  json counts = {{"cleared", 0}, {"not_cleared", 0}};
  for (const auto& [index, s] : by_index) {
    const char* label = s->pass ? "cleared" : "not_cleared";
    counts[label] = counts[label].get<int>() + 1;
    if (index < 10 || items.size() >= 200) continue;
    items.push_back({{"index", index},
                     {"x_value", s->params[1]},
                     {"y_value", s->params[0]},
                     {"label", label},
                     {"margin", Num(s->min_margin)}});
  }
  const json want = {{"campaign_id", campaign_}, {"stage_id", prob_},
                     {"method", "probabilistic"}, {"kind", "points"},
                     {"x", Axis("b", 0.0, 4.0)},  {"y", Axis("a", 0.0, 4.0)},
                     {"at", json::object()},      {"counts", counts}, {"criterion", nullptr},
                     {"items", items},            {"limit", 200},
                     {"offset", 10},              {"total", 300}};
  ExpectSameJson(want, Served(prob_, "x=b&y=a&limit=200&offset=10"));
}

TEST_F(WebMapTextTest, CompletedStageMapHasAnEtagAndRevalidatesWith304) {
  const testing::HttpResponse first = GetMap(done_campaign_, done_poly_, "x=a&y=b");
  ASSERT_EQ(first.status, 200);
  const std::string etag = first.Header("etag");
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(first.Header("cache-control"), "no-cache");
  EXPECT_EQ(json::parse(first.body)["kind"], "boxes");
  // The same request with the tag: 304, no body; a list with a weak form of it matches too.
  const testing::HttpResponse again =
      GetMap(done_campaign_, done_poly_, "x=a&y=b", "If-None-Match: " + etag + "\r\n");
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  EXPECT_EQ(again.Header("etag"), etag);
  EXPECT_EQ(GetMap(done_campaign_, done_poly_, "x=a&y=b",
                   "If-None-Match: \"nope\", W/" + etag + "\r\n")
                .status,
            304);
  // Another slice, page or axis order is another document with another tag.
  for (const char* q : {"x=a&y=b&at=c:0.25", "x=a&y=b&limit=3", "x=b&y=a"}) {
    const testing::HttpResponse other =
        GetMap(done_campaign_, done_poly_, q, "If-None-Match: " + etag + "\r\n");
    EXPECT_EQ(other.status, 200) << q;
    EXPECT_NE(other.Header("etag"), etag) << q;
    EXPECT_FALSE(other.Header("etag").empty()) << q;
  }
}

TEST_F(WebMapTextTest, MapOfARunningCampaignIsNeverCached) {
  const testing::HttpResponse r = GetMap(campaign_, poly_, "x=a&y=b", "If-None-Match: *\r\n");
  EXPECT_EQ(r.status, 200);
  EXPECT_TRUE(r.Header("etag").empty());
  EXPECT_EQ(r.Header("cache-control"), "no-store");
}

}  // namespace
}  // namespace clearrig::web
