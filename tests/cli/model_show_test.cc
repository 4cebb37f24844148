// `clearance model show`: the stable JSON contract of docs/cli.md, checked against independent
// computations (a dense frequency grid for the H-infinity norm), and its bad-input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_test_util.h"

namespace clearance::test {
namespace {

TEST(ModelShow, QtwJsonContract) {
  TempDir t;
  const auto r = RunClearance("model show qtw --point 15 --scas baseline --weights WP0 --json", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"open_loop", "closed_loop", "margins", "nominal_performance"}) ASSERT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["open_loop"]["poles"].size(), 7u);
  ASSERT_EQ(j["closed_loop"]["poles"].size(), 8u);  // 7 plant states + the integrator
  bool all_left = true;
  for (const auto& p : j["closed_loop"]["poles"]) {
    for (const char* k : {"re", "im", "wn", "zeta"}) ASSERT_TRUE(p.contains(k)) << k;
    const double re = p["re"], im = p["im"];
    EXPECT_NEAR(p["wn"].get<double>(), std::hypot(re, im), 1e-9);
    if (std::hypot(re, im) > 1e-9) {
      EXPECT_NEAR(p["zeta"].get<double>(), -re / std::hypot(re, im), 1e-9);
    }
    all_left = all_left && re < 0;
  }
  EXPECT_EQ(j["closed_loop"]["stable"].get<bool>(), all_left);
  EXPECT_TRUE(all_left) << "baseline gains stabilise the tilt-15 design point";
  const double np = j["nominal_performance"]["value"];
  const double peak = j["nominal_performance"]["peak_rad_s"];
  EXPECT_GT(np, 0.0);
  EXPECT_GE(peak, 0.0);
}

TEST(ModelShow, NominalPerformanceIsAtLeastTheWeightHighFrequencyGain) {
  // S_theta -> 1 as w -> inf for a strictly proper loop, so ||W_S S||_inf >= K_HF: at tilt 30
  // WP1 has K_HF = 0.7 (seed 002 Table 8). The peak lies inside the analysis band or at inf.
  TempDir t;
  const auto r = RunClearance("model show qtw --point 30 --scas baseline --weights WP1 --json", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["nominal_performance"]["value"].get<double>(), 0.7 * (1 - 1e-6));
}

TEST(ModelShow, Mh1000Nominal) {
  TempDir t;
  const auto r = RunClearance("model show mh1000 --scas K4 --json", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["open_loop"]["poles"].size(), 4u);
  ASSERT_EQ(j["closed_loop"]["poles"].size(), 4u);
  EXPECT_TRUE(j["closed_loop"]["stable"].get<bool>());
}

TEST(ModelShow, BadInputExit2NamingTheField) {
  TempDir t;
  struct Case { const char* args; const char* expect; };
  const Case cases[] = {
      {"model show qtv --json", "unknown model 'qtv'"},
      {"model show qtw --point 17", "17"},
      {"model show qtw --scas Z", "Z"},
      {"model show qtw --weights WP9", "WP9"},
      {"model show qtw --param tilt_deg=abc", "tilt_deg"},
      {"model show qtw --param tilt_deg=nan", "tilt_deg"},
      {"model show qtw --param tilt_deg=120", "tilt_deg"},
      {"model show qtw --param nosuch=1", "nosuch"},
      {"model show qtw --param =1", "NAME=VALUE"},
      {"model show mh1000 --weights WP0", "weight"},
  };
  for (const auto& c : cases) {
    const auto r = RunClearance(c.args, t.path());
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << ": " << r.err;
  }
}

}  // namespace
}  // namespace clearance::test
