// mu fidelity of the seed-002 QTW workflow (issue 16): the band-fitted W_U is admissible and
// tight against the exact-l(w) figures at all 48 (schedule, weight set, design point) cases, the
// certified J_RS / J_NP are the H-infinity norms over all frequencies, and the J_RP certificate is
// never below mu anywhere in the sweep band. Every check compares with a value computed another
// way (a denser or shifted grid, random frequencies, an analytic case).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/lti/freq_response.h"
#include "clearance/mu/model_studies.h"
#include "clearance/mu/mu_bounds.h"
#include "clearance/mu/qtw_robustness.h"

namespace clearance::mu {
namespace {

// The sup of f over [w0, w1] (and its value at w -> inf, at_infinity), found independently of
// HinfNorm and the certificates: 40 000 log-spaced points and a golden-section refinement
// around the best one, kept inside the range.
double DenseSup(const std::function<double(double)>& f, double w0, double w1, double at_infinity = 0.0) {
  double best = at_infinity, arg = 0.0;
  for (int i = 0; i < 40000; ++i) {
    const double w = w0 * std::pow(w1 / w0, i / 39999.0);
    const double v = f(w);
    if (v > best) best = v, arg = w;
  }
  if (arg > 0.0) {
    const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = std::max(std::log(arg) - 1e-3, std::log(w0)), b = std::min(std::log(arg) + 1e-3, std::log(w1));
    for (int i = 0; i < 60; ++i) {
      const double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
      if (f(std::exp(x1)) >= f(std::exp(x2))) b = x2;
      else a = x1;
    }
    best = std::max(best, f(std::exp(0.5 * (a + b))));
  }
  return best;
}

struct Case {
  std::string schedule, weights, point;
};

std::vector<Case> AllCases() {
  std::vector<Case> out;
  for (const char* s : {"baseline", "A", "B", "C"})
    for (const char* w : {"WP0", "WP1"})
      for (const char* p : {"CLEAN", "0", "15", "30", "50", "70"}) out.push_back({s, w, p});
  return out;
}

TEST(QtwFidelity, TheBandFitIsAdmissibleTightAndCertifiedAtAll48Cases) {
  double worst_rs = 0.0, worst_rp = 0.0;
  std::mt19937 rng(16);
  for (const Case& c : AllCases()) {
    SCOPED_TRACE(c.schedule + "/" + c.weights + "/" + c.point);
    const QtwPointInput in = QtwPointInputAt(c.schedule, c.weights, c.point, SweepOptions{});
    const QtwRobustnessResult r = EvaluateQtwDesignPoint(in);
    ASSERT_TRUE(r.nominally_stable);
    const double w0 = in.sweep.w_min_rad_s, w1 = in.sweep.w_max_rad_s;

    // Admissible on 3 001 frequencies shifted off both the sweep grid and the coverage grid
    // (10x the sweep's density): |W_U| >= l(w) everywhere.
    std::vector<double> probe;
    for (int i = 0; i <= 3000; ++i) probe.push_back(w0 * 1.0007 * std::pow(w1 / w0 / 1.0014, i / 3000.0));
    const std::vector<double> l = QtwRelativeError(in.g_q_nominal, in.g_q_perturbed, probe);
    for (std::size_t i = 0; i < probe.size(); ++i)
      ASSERT_GE(r.w_u.Magnitude(probe[i]), l[i]) << probe[i] << " rad/s: l / |W_U| - 1 = " << l[i] / r.w_u.Magnitude(probe[i]) - 1;

    // Tight: within 5 % of the exact-l figures (the target).
    EXPECT_LE(r.j_rs, 1.05 * r.j_rs_exact_l);
    EXPECT_LE(r.j_rp, 1.05 * r.j_rp_exact_l);
    worst_rs = std::max(worst_rs, r.j_rs / r.j_rs_exact_l);
    worst_rp = std::max(worst_rp, r.j_rp / r.j_rp_exact_l);

    // Stable and minimum phase: every section parameter positive.
    for (const auto& q : r.w_u.sections) {
      EXPECT_GT(q.wn_zero, 0.0);
      EXPECT_GT(q.zeta_zero, 0.0);
      EXPECT_GT(q.wn_pole, 0.0);
      EXPECT_GT(q.zeta_pole, 0.0);
    }

    // Certified J_RS, J_NP: the H-infinity norms, against an independent dense sup.
    const FrequencyResponder n0(QtwClosedLoop(in, ZpkWeight{}));
    const Eigen::MatrixXcd n0_inf = n0.EvalJw(1e9);
    // (10 decades around the sweep, and w -> inf.)
    const double rs = DenseSup([&](double w) { return r.w_u.Magnitude(w) * std::abs(n0.EvalJw(w)(0, 0)); }, 1e-6,
                               1e4, r.w_u.gain * std::abs(n0_inf(0, 0)));
    const double np = DenseSup([&](double w) { return std::abs(n0.EvalJw(w)(1, 1)); }, 1e-6, 1e4, std::abs(n0_inf(1, 1)));
    EXPECT_NEAR(r.j_rs, rs, 1e-6 * rs);
    EXPECT_NEAR(r.j_np, np, 1e-6 * np);
    EXPECT_GE(r.j_rs * (1 + 1e-6), r.j_rs_grid);
    EXPECT_GE(r.j_np * (1 + 1e-6), r.j_np_grid);

    // The J_RP certificate is an upper bound of mu at random frequencies of the band (for two
    // complex scalar blocks mu is exact: the closed form), above the attained peak, and close.
    std::uniform_real_distribution<double> u(std::log(w0), std::log(w1));
    const BlockStructure rp = ComplexScalars(2);
    for (int i = 0; i < 300; ++i) {
      const double w = std::exp(u(rng));
      Eigen::MatrixXcd m = n0.EvalJw(w);
      m.row(0) *= r.w_u.Magnitude(w);
      ASSERT_LE(MuLowerBound(m, rp).value, r.j_rp_certified) << w;
    }
    EXPECT_GE(r.j_rp_certified, r.j_rp);
    EXPECT_LE(r.j_rp_certified, r.j_rp * 1.01);
    // ... and above an independent sup of mu over the band: 40 000 frequencies (mu of two complex
    // scalar blocks in closed form) and a golden-section refinement around the largest.
    const double mu_sup = DenseSup(
        [&](double w) {
          const Eigen::MatrixXcd m = n0.EvalJw(w);
          const double wu = r.w_u.Magnitude(w);
          return MuTwoComplexScalars(wu * m(0, 0), wu * m(0, 1), m(1, 0), m(1, 1));
        },
        w0, w1);
    EXPECT_GE(r.j_rp_certified, mu_sup);
    EXPECT_NEAR(r.j_rp, mu_sup, 1e-6 * mu_sup);
    // A target below the peak forces every interval near it through the per-interval band
    // bound (HinfNormOnBand with its own D): still a valid bound, and tight.
    if (c.schedule == "A" && c.weights == "WP0") {
      const double forced = CertifiedMuUpperOnBand(QtwClosedLoop(in, r.w_u), r.curves.w_rad_s, 0.9 * r.j_rp);
      EXPECT_GE(forced, mu_sup);
      EXPECT_LE(forced, mu_sup * 1.01);
    }
    EXPECT_LE(r.j_rp_lower, r.j_rp);
  }
  std::printf("worst J_RS / J_RS(exact l) %.4f, J_RP / J_RP(exact l) %.4f\n", worst_rs, worst_rp);
}

TEST(QtwFidelity, TheExactLFiguresAreLowerBoundsOfAnyAdmissibleWeight) {
  // The seed-style least-squares fit is admissible too: its figures cannot be below exact l, and
  // the exact-l figures do not depend on the fit at all.
  for (const char* p : {"15", "70"}) {
    QtwPointInput in = QtwPointInputAt("A", "WP0", p, SweepOptions{});
    const QtwRobustnessResult band = EvaluateQtwDesignPoint(in);
    in.fit = QtwPointInput::WeightFit::kLeastSquares;
    const QtwRobustnessResult ls = EvaluateQtwDesignPoint(in);
    EXPECT_EQ(ls.j_rs_exact_l, band.j_rs_exact_l) << p;
    EXPECT_EQ(ls.j_rp_exact_l, band.j_rp_exact_l) << p;
    EXPECT_GE(ls.j_rs_grid, ls.j_rs_exact_l * (1 - 1e-9)) << p;
    EXPECT_GE(ls.j_rp, ls.j_rp_exact_l * (1 - 1e-9)) << p;
    // ... and the band fit is the tighter one by far at these points (issue 16: 1.70 and 2.04).
    EXPECT_LT(band.j_rs, 0.8 * ls.j_rs) << p;
  }
}

TEST(QtwFidelity, AConstantRelativeErrorIsFittedExactly) {
  // G_p = G_nom / (1 + delta): l(w) = delta at every frequency, so the tight weight is the
  // constant delta, J_RS(exact l) = delta ||N0_11||_inf and the fitted J_RS equals it.
  QtwPointInput in = QtwPointInputAt("A", "WP0", "30", SweepOptions{});
  const double delta = 0.3;
  StateSpace gp = in.g_q_nominal;
  gp.c /= 1.0 + delta;
  gp.d /= 1.0 + delta;
  in.g_q_perturbed = {gp};
  const QtwRobustnessResult r = EvaluateQtwDesignPoint(in);
  for (double l : r.curves.l) ASSERT_NEAR(l, delta, 1e-12);
  const FrequencyResponder n0(QtwClosedLoop(in, ZpkWeight{}));
  double t_max = 0.0;
  for (double w : r.curves.w_rad_s) t_max = std::max(t_max, std::abs(n0.EvalJw(w)(0, 0)));
  EXPECT_NEAR(r.j_rs_exact_l, delta * t_max, 1e-3 * delta * t_max);  // grid vs refined peak
  EXPECT_NEAR(r.j_rs, r.j_rs_exact_l, 0.01 * r.j_rs_exact_l);
  EXPECT_NEAR(r.j_rp, r.j_rp_exact_l, 0.01 * r.j_rp_exact_l);
}

TEST(QtwFidelity, BadFitSettingsAreRefused) {
  QtwPointInput in = QtwPointInputAt("A", "WP0", "30", SweepOptions{});
  in.weight_order = 3;
  EXPECT_THROW(EvaluateQtwDesignPoint(in), std::invalid_argument);
  in.weight_order = 4;
  in.fit_target_ratio = 1.0;
  EXPECT_THROW(EvaluateQtwDesignPoint(in), std::invalid_argument);
  in.fit_target_ratio = 1.04;
  in.coverage_density = 0;
  EXPECT_THROW(EvaluateQtwDesignPoint(in), std::invalid_argument);
}


// Golden-data regression of the 48 cases against tests/unit/mu/golden/qtw_robustness.json.
// Tolerances (stated in the file): the fit-independent figures (exact l, J_NP) to 1e-8 relative;
// the figures with the fitted weight (J_RS, J_RP, its certificate) to 2e-2, since the fit is an
// optimisation whose last digits follow rounding (all stay within 5 % of exact l, tested above).
// Regenerate (after a deliberate change only):
//   CLEARRIG_UPDATE_GOLDEN=1 test_mu_qtw_fidelity --gtest_filter=*Golden*
TEST(QtwFidelity, GoldenFigures) {
  constexpr double kExactTol = 1e-8, kFitTol = 2e-2;
  const char* src = std::getenv("CLEARRIG_SOURCE_DIR");
  const std::string path = std::string(src ? src : ".") + "/tests/unit/mu/golden/qtw_robustness.json";
  nlohmann::json now;
  for (const Case& c : AllCases()) {
    const QtwRobustnessResult r = QtwRobustnessAt(c.schedule, c.weights, c.point);
    now[c.point + "/" + c.schedule + "/" + c.weights] = {
        {"j_rs_exact_l", r.j_rs_exact_l}, {"j_rp_exact_l", r.j_rp_exact_l}, {"j_np", r.j_np},
        {"j_rs", r.j_rs}, {"j_rp", r.j_rp}, {"j_rp_certified", r.j_rp_certified}};
  }
  if (std::getenv("CLEARRIG_UPDATE_GOLDEN")) {
    nlohmann::json out;
    out["description"] = "seed-002 QTW robustness (issue 16): 4 schedules x 2 weight sets x 6 design points";
    out["tolerance"] = {{"exact", kExactTol}, {"fit", kFitTol},
                        {"rule", "relative; exact: j_rs_exact_l, j_rp_exact_l, j_np; fit: j_rs, j_rp, j_rp_certified"}};
    out["cases"] = now;
    std::ofstream(path) << out.dump(1) << "\n";
    GTEST_SKIP() << "golden file rewritten: " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in.good()) << "missing golden file " << path;
  const nlohmann::json golden = nlohmann::json::parse(in);
  ASSERT_EQ(golden.at("cases").size(), now.size());
  for (const auto& [id, fig] : now.items()) {
    ASSERT_TRUE(golden.at("cases").contains(id)) << id;
    for (const auto& [key, v] : fig.items()) {
      const double want = golden.at("cases").at(id).at(key).get<double>();
      const double tol = (key == "j_rs" || key == "j_rp" || key == "j_rp_certified") ? kFitTol : kExactTol;
      EXPECT_NEAR(v.get<double>(), want, tol * std::abs(want)) << id << " " << key;
    }
  }
}

}  // namespace
}  // namespace clearance::mu
