// `clearance model show`: the stable JSON contract of docs/cli.md, checked against independent
// computations (a dense frequency grid for the H-infinity norm), and its bad-input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>

#include "clearance/lti/freq_response.h"
#include "clearance/mu/model_studies.h"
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

// min over d > 0 of sigma_max(diag(d, 1) N diag(1/d, 1)) by a dense scan of log d: mu of a 2x2 N with
// two complex scalar blocks (D-scaling is exact for two blocks), without the library's closed form.
double ScannedMu2(const Eigen::MatrixXcd& n) {
  double best = 1e300;
  for (int k = -6000; k <= 6000; ++k) {
    Eigen::MatrixXcd s = n;
    const double d = std::exp(k * 1e-3);
    s(0, 1) *= d;
    s(1, 0) /= d;
    best = std::min(best, Eigen::JacobiSVD<Eigen::MatrixXcd>(s).singularValues()(0));
  }
  return best;
}

TEST(ModelShow, QtwRobustnessAgreesWithIndependentEvaluations) {
  // GIVEN design point 30 with schedule A and weight set WP0
  TempDir t;
  const auto r = RunClearance("model show qtw --point 30 --scas A --weights WP0 --json", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("robustness"));
  const auto& rb = j["robustness"];
  ASSERT_TRUE(rb.is_object()) << rb.dump();
  for (const char* k : {"j_rs", "j_np", "j_rp", "j_rp_lower", "j_np_peak_rad_s", "j_rp_peak_rad_s", "j_rp_certified",
                        "j_rs_exact_l", "j_rp_exact_l", "j_rs_grid", "j_np_grid"})
    ASSERT_TRUE(rb.contains(k) && rb[k].is_number()) << k;
  // j_rs_peak_rad_s is null when the H-infinity norm is reached as w -> inf.
  ASSERT_TRUE(rb["j_rs_peak_rad_s"].is_number() || rb["j_rs_peak_rad_s"].is_null());
  EXPECT_EQ(rb["point"], "30");
  EXPECT_TRUE(rb["nominally_stable"].get<bool>());
  const double j_rs = rb["j_rs"], j_np = rb["j_np"], j_rp = rb["j_rp"];
  // THEN J_NP equals the nominal performance of the report, which comes from a different code path
  // (models closed loop, Hamiltonian H-infinity norm of W_S S_theta, not a frequency grid).
  EXPECT_NEAR(j_np, j["nominal_performance"]["value"].get<double>(), 1e-4 * j_np);
  // AND the peaks are the values of |N11| and mu(N) at the reported frequencies, mu from a dense
  // D-scan, N from the mu library's closed loop with its fitted weight.
  const mu::QtwPointInput in = mu::QtwPointInputAt("A", "WP0", "30");
  const mu::QtwRobustnessResult lib = mu::QtwRobustnessAt("A", "WP0", "30");
  const FrequencyResponder fr(mu::QtwClosedLoop(in, lib.w_u));
  const double rs_at = rb["j_rs_peak_rad_s"].is_null() ? 1e9 : rb["j_rs_peak_rad_s"].get<double>();
  EXPECT_NEAR(std::abs(fr.EvalJw(rs_at)(0, 0)), j_rs, 1e-7 * j_rs);
  // AND the exact-l figures are below the fitted ones (lower bounds of any admissible weight)
  // but within the 5 % the band fit aims at; the J_RP certificate is above J_RP.
  EXPECT_LE(rb["j_rs_exact_l"].get<double>(), j_rs * (1 + 1e-9));
  EXPECT_LE(rb["j_rp_exact_l"].get<double>(), j_rp * (1 + 1e-9));
  EXPECT_LE(j_rs, 1.05 * rb["j_rs_exact_l"].get<double>());
  EXPECT_LE(j_rp, 1.05 * rb["j_rp_exact_l"].get<double>());
  EXPECT_GE(rb["j_rp_certified"].get<double>(), j_rp);
  EXPECT_NEAR(std::abs(fr.EvalJw(rb["j_np_peak_rad_s"].get<double>())(1, 1)), j_np, 1e-9 * j_np);
  EXPECT_NEAR(ScannedMu2(fr.EvalJw(rb["j_rp_peak_rad_s"].get<double>())), j_rp, 1e-5 * j_rp);
  // AND no frequency of a dense grid (4000 points, 1e-2..1e2 rad/s) exceeds the reported peaks.
  double rs = 0, np = 0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::MatrixXcd nw = fr.EvalJw(1e-2 * std::pow(1e4, k / 3999.0));
    rs = std::max(rs, std::abs(nw(0, 0)));
    np = std::max(np, std::abs(nw(1, 1)));
  }
  EXPECT_LE(rs, j_rs * (1 + 1e-6));
  EXPECT_LE(np, j_np * (1 + 1e-6));
  EXPECT_LE(j_rs, j_rp * (1 + 1e-9));
  EXPECT_LE(j_np, j_rp * (1 + 1e-9));
  EXPECT_LE(rb["j_rp_lower"].get<double>(), j_rp * (1 + 1e-12));
  EXPECT_EQ(rb["robust_performance"].get<bool>(), rb["j_rp_certified"].get<double>() < 1.0);
}

TEST(ModelShow, QtwRobustnessIsNullOutsideTheDesignPoints) {
  TempDir t;
  for (const char* args : {"model show qtw --point 80 --weights WP0 --json",
                           "model show qtw --point 30 --weights WP0 --param tilt_deg=31 --json"}) {
    const auto r = RunClearance(args, t.path());
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("robustness")) << args;
    EXPECT_TRUE(j["robustness"].is_null()) << args;
  }
  const auto r = RunClearance("model show qtw --point 30 --json", t.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("robustness"));  // only with --weights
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
