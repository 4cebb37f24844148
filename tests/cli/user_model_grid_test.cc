// A grid campaign on a user expression model whose stable region is known in closed form, run by
// the real `clearance` executable into a real SQLite file and checked cell by cell.
//
// The model: theta/u = 1 / (s (s + a) (s + b)) (an integrator and two lags, corners a and b in
// rad/s) under the user law u = -K theta + v. Closed loop: s^3 + (a+b) s^2 + a b s + K.
// Routh-Hurwitz for s^3 + c2 s^2 + c1 s + c0: stable iff c2 > 0, c0 > 0 and c2 c1 > c0, here
// a b (a + b) > K -- nonlinear in both parameters. For the shifted half-plane Re s < -sigma the
// same test applies to p(z - sigma). The expected verdicts below come from these formulas only;
// the campaign's verdicts come from eigenvalues of the parsed expression model closed by the
// parsed law.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "web/json_reader.h"
#include "tests/cli/cli_test_util.h"

namespace clearance::test {
namespace {

constexpr double kGain = 6.0;
constexpr double kLo = 0.4, kHi = 3.0;
constexpr int kPoints = 41;
constexpr double kSigma = 0.2;

const char* kCampaign = R"yaml(campaign: closed-form-grid
model:
  expression:
    name: lag-lag-integrator
    parameters:
      - {name: a, unit: rad/s, nominal: 2.0, range: [0.4, 3.0]}
      - {name: b, unit: rad/s, nominal: 1.5, range: [0.4, 3.0]}
    states: [theta, q, q_dot]
    inputs: [u]
    A: [[0, 1, 0], [0, 0, 1], [0, "-a * b", "-(a + b)"]]
    B: [[0], [0], [1]]
scas:
  static_feedback: {name: P, measured_outputs: [theta], controlled_inputs: [u], gain: [[6]]}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: shifted, type: d_region, region: [{half_plane: {sigma: 0.2}}]}
stages:
  - {name: grid, method: grid, axes: [a, b], points: 41, batch: 500}
)yaml";

// Routh-Hurwitz for a monic cubic; `slack` receives min(c2, c0, c2 c1 - c0) (its sign is the
// verdict, its size says how far the node is from the boundary).
bool HurwitzCubic(double c2, double c1, double c0, double* slack) {
  *slack = std::min({c2, c0, c2 * c1 - c0});
  return *slack > 0;
}

// Coefficients of p(z - sigma) for p(s) = s^3 + c2 s^2 + c1 s + c0 (binomial expansion).
void Shift(double c2, double c1, double c0, double sigma, double* d2, double* d1, double* d0) {
  *d2 = c2 - 3 * sigma;
  *d1 = 3 * sigma * sigma - 2 * c2 * sigma + c1;
  *d0 = -sigma * sigma * sigma + c2 * sigma * sigma - c1 * sigma + c0;
}

TEST(UserModelGrid, EveryStoredCellMatchesTheRouthHurwitzRegion) {
  TempDir t;
  const std::string file = t.Write("closed-form.yaml", kCampaign);
  const std::string db = t.path() + "/out.sqlite";
  const CommandResult r = RunClearance("run " + file + " --db " + db + " --quiet --jobs 2", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;

  clearrig::web::JsonReader reader(db);
  const auto list = reader.ListCampaigns(10, 0);
  ASSERT_EQ(list["items"].size(), 1u);
  const std::int64_t cid = list["items"][0]["id"];
  const auto campaign = reader.Campaign(cid);
  ASSERT_TRUE(campaign);
  EXPECT_EQ((*campaign)["status"], "completed");
  ASSERT_EQ((*campaign)["stages"].size(), 1u);
  const auto& stage = (*campaign)["stages"][0];
  EXPECT_EQ(stage["status"], "completed");
  const std::int64_t sid = stage["id"];
  const auto samples = reader.Samples(cid, sid, clearrig::web::VerdictFilter::kAll, clearrig::web::kMaxLimit, 0);
  ASSERT_TRUE(samples);
  ASSERT_EQ((*samples)["total"], kPoints * kPoints);
  ASSERT_EQ((*samples)["items"].size(), static_cast<std::size_t>(kPoints * kPoints));

  std::map<std::int64_t, bool> expected_pass;  // node index -> both criteria pass (closed form)
  int stable_cells = 0, shifted_cells = 0;
  double closest = 1e300;
  for (const auto& s : (*samples)["items"]) {
    const std::int64_t idx = s["index"];
    ASSERT_FALSE(expected_pass.count(idx)) << "index " << idx << " stored twice";
    // Mixed radix, first axis fastest: the node's grid coordinates from its index alone.
    const int i = static_cast<int>(idx % kPoints), j = static_cast<int>(idx / kPoints);
    const double a = kLo + (kHi - kLo) * i / (kPoints - 1);
    const double b = kLo + (kHi - kLo) * j / (kPoints - 1);
    ASSERT_NEAR(s["params"]["a"].get<double>(), a, 1e-12) << idx;
    ASSERT_NEAR(s["params"]["b"].get<double>(), b, 1e-12) << idx;

    const double c2 = a + b, c1 = a * b, c0 = kGain;
    double slack0 = 0, slack1 = 0, d2 = 0, d1 = 0, d0 = 0;
    const bool stable = HurwitzCubic(c2, c1, c0, &slack0);
    Shift(c2, c1, c0, kSigma, &d2, &d1, &d0);
    const bool shifted = HurwitzCubic(d2, d1, d0, &slack1);
    closest = std::min({closest, std::abs(slack0), std::abs(slack1)});
    stable_cells += stable;
    shifted_cells += shifted;

    ASSERT_EQ(s["verdicts"].size(), 2u);
    EXPECT_EQ(s["verdicts"][0]["criterion"], "stable");
    EXPECT_EQ(s["verdicts"][0]["pass"].get<bool>(), stable)
        << "a=" << a << " b=" << b << " ab(a+b)-K=" << c2 * c1 - c0 << " margin=" << s["verdicts"][0]["margin"];
    EXPECT_EQ(s["verdicts"][1]["criterion"], "shifted");
    EXPECT_EQ(s["verdicts"][1]["pass"].get<bool>(), shifted)
        << "a=" << a << " b=" << b << " shifted slack=" << slack1 << " margin=" << s["verdicts"][1]["margin"];
    // The d_region margin is the worst pole's distance to the boundary: its sign is the verdict.
    EXPECT_EQ(s["verdicts"][0]["margin"].get<double>() > 0, stable) << idx;
    EXPECT_EQ(s["pass"].get<bool>(), stable && shifted) << idx;
    expected_pass[idx] = stable && shifted;
  }
  // The grid must straddle both boundaries, and no node may sit so close to one that rounding
  // could decide it (otherwise the test would prove nothing or be flaky).
  EXPECT_GT(stable_cells, kPoints * kPoints / 5);
  EXPECT_LT(stable_cells, kPoints * kPoints * 4 / 5);
  EXPECT_GT(shifted_cells, 0);
  EXPECT_LT(shifted_cells, stable_cells);
  EXPECT_GT(closest, 1e-6);

  // The map the dashboard draws (cells of the same grid) agrees with the samples.
  const auto map = reader.MapSlice(cid, sid, "a", "b", {}, clearrig::web::kMaxLimit, 0);
  ASSERT_TRUE(map);
  EXPECT_EQ((*map)["kind"], "cells");
  ASSERT_EQ((*map)["items"].size(), expected_pass.size());
  for (const auto& cell : (*map)["items"]) {
    const std::int64_t idx = cell["index"];
    ASSERT_TRUE(expected_pass.count(idx)) << idx;
    EXPECT_EQ(cell["label"], expected_pass[idx] ? "cleared" : "not_cleared") << idx;
    const double x = cell["x_value"], y = cell["y_value"];
    EXPECT_TRUE(cell["x"][0].get<double>() <= x && x <= cell["x"][1].get<double>()) << idx;
    EXPECT_TRUE(cell["y"][0].get<double>() <= y && y <= cell["y"][1].get<double>()) << idx;
  }
}

}  // namespace
}  // namespace clearance::test
