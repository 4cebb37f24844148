// The mu workflows on the built-in QTW and MH1000 models.
#include "clearance/mu/model_studies.h"

#include "clearance/lti/freq_response.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

namespace clearance::mu {
namespace {

TEST(QtwStudy, EveryDesignPointHasCoveringWeightAndOrderedMetrics) {
  for (const char* sched : {"baseline", "A"}) {
    const auto results = QtwRobustnessStudy(sched, "WP0");
    ASSERT_EQ(results.size(), 6u);
    for (const auto& r : results) {
      for (size_t k = 0; k < r.curves.w_rad_s.size(); ++k) ASSERT_GE(r.curves.w_u_mag[k], r.curves.l[k]) << r.point;
      if (!r.nominally_stable) continue;
      EXPECT_LE(r.j_rs, r.j_rp * (1 + 1e-9)) << r.point;
      EXPECT_LE(r.j_np, r.j_rp * (1 + 1e-9)) << r.point;
      EXPECT_LE(r.j_rp_lower, r.j_rp * (1 + 1e-12)) << r.point;
      std::printf("%-8s %-6s J_RS %.4f @ %.3g  J_NP %.4f @ %.3g  J_RP %.4f [lb %.4f] @ %.3g\n", sched,
                  r.point.c_str(), r.j_rs, r.j_rs_peak_rad_s, r.j_np, r.j_np_peak_rad_s, r.j_rp, r.j_rp_lower,
                  r.j_rp_peak_rad_s);
    }
  }
}

TEST(QtwStudy, UnknownPointThrows) {
  EXPECT_THROW(QtwRobustnessAt("A", "WP0", "45"), std::invalid_argument);
}

TEST(Mh1000Study, AerodynamicCoefficientsEnterAffinely) {
  const ParametricLft lft = Mh1000Lft("K1");
  ASSERT_EQ(lft.names.size(), 9u);
  for (size_t i = 0; i < lft.names.size(); ++i) EXPECT_LT(lft.affinity_error[i], 1e-9) << lft.names[i];
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(lft.a_cl_nominal, false).eigenvalues();
  EXPECT_LT(ev.real().maxCoeff(), 0.0);
}

TEST(Mh1000Study, SensitivitiesAndSkewedMuAreConsistent) {
  const ParametricLft lft = Mh1000Lft("K1");
  SweepOptions opt;
  opt.points = 30;
  const ParametricMuReport r = AnalyseParametricLft(lft, opt);
  EXPECT_LE(r.mu_lower, r.mu_upper * (1 + 1e-9));
  ASSERT_EQ(r.sensitivity.size(), 9u);
  std::printf("MH1000 K1 aero: mu in [%.4f, %.4f] at %.3g rad/s, margin %.3f\n", r.mu_lower, r.mu_upper,
              r.peak_w_rad_s, r.stability_margin);
  for (size_t i = 0; i < r.names.size(); ++i) std::printf("  Sen(%s) = %.4g\n", r.names[i].c_str(), r.sensitivity[i]);
  opt.points = 12;  // skewed mu costs a bisection per frequency
  opt.w_min_rad_s = 0.5;
  opt.w_max_rad_s = 10.0;
  const SkewedMuReport s = SkewedParametricLft(lft, {"C_mq", "C_Zq"}, opt);
  EXPECT_LE(s.nu_lower, s.nu_upper * (1 + 1e-9));
  // Fixing parameters can only enlarge the admissible range of the free ones.
  EXPECT_GE(s.allowable_scaling, r.stability_margin * (1 - 1e-6));
  std::printf("skewed (free C_mq, C_Zq): allowable %.3f, destabilising %.3f at %.3g rad/s\n", s.allowable_scaling,
              s.destabilising_scaling, s.w_rad_s);
}

TEST(Mh1000Study, PeakOnlySweepMatchesTheExhaustiveSweepOn14Parameters) {
  // GIVEN the 14-parameter MH1000 LFT of bench_mu (BM_RealMu14Sweep), default 300-point grid
  const ParametricLft lft = Mh1000Lft("K1", Mh1000NonCriticalParameters());
  const FrequencyResponder fr(lft.m);
  auto m = [&](double w) { return fr.EvalJw(w); };
  SweepOptions fast;
  fast.lower_at_peak = false;
  fast.peak_only = true;
  SweepOptions full = fast;  // every grid point optimised, 30 full golden-section steps
  full.peak_only = false;
  full.refine_tolerance_log_w = 0.0;
  const MuSweepResult a = MuSweep(m, lft.structure, fast), b = MuSweep(m, lft.structure, full);
  const double lo_a = MuLowerBound(m(a.peak.w_rad_s), lft.structure).value;
  const double lo_b = MuLowerBound(m(b.peak.w_rad_s), lft.structure).value;
  std::printf("MH1000 14 parameters: peak-only %.5f @ %.5g (lower %.5f), exhaustive %.5f @ %.5g (lower %.5f), skipped %d\n",
              a.peak.value, a.peak.w_rad_s, lo_a, b.peak.value, b.peak.w_rad_s, lo_b, a.skipped);
  // THEN the peak-only peak is certified (>= the lower bound at both peak frequencies), at most
  // 1 % above the exhaustive peak, and within 2 % of the lower bound (the bound gap)
  EXPECT_GE(a.peak.value, lo_a * (1 - 1e-9));
  EXPECT_GE(a.peak.value, lo_b * (1 - 1e-9));
  EXPECT_LE(a.peak.value, b.peak.value * (1 + 1e-2));
  EXPECT_LE(a.peak.value, std::max(lo_a, lo_b) * (1 + 2e-2));
  EXPECT_GT(a.skipped, 250);
}

}  // namespace
}  // namespace clearance::mu
