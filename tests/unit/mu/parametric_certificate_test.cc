// The band certificate of the parametric mu peak (band_certificate.h): a true upper bound of
// mu(M(jw)) at every w of the sweep band, on an analytic LFT and on the MH1000 (seed 004).
#include "clearance/mu/band_certificate.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "clearance/lti/freq_response.h"
#include "clearance/mu/model_studies.h"
#include "clearance/mu/parametric_lft.h"

namespace clearance::mu {
namespace {

using cd = std::complex<double>;

// Largest lower bound found at `count` random log-uniform frequencies of the band.
double LowerBoundsOnBand(const ParametricLft& lft, double w_min, double w_max, int count, std::uint32_t seed,
                         double* w_at) {
  const FrequencyResponder fr(lft.m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(std::log(w_min), std::log(w_max));
  MuOptions o;
  o.lower_bound_starts = 2;
  double best = 0.0;
  for (int k = 0; k < count; ++k) {
    const double w = std::exp(u(rng));
    const double lb = MuLowerBound(fr.EvalJw(w), lft.structure, o).value;
    if (lb > best) {
      best = lb;
      *w_at = w;
    }
  }
  return best;
}

TEST(ScalingMatrices, ReproduceUpperBoundAt) {
  // GIVEN a mixed structure (repeated real, real, complex scalar, full) and optimised scalings
  BlockStructure s;
  s.blocks = {{BlockKind::kRealScalar, 2, "r2"}, {BlockKind::kRealScalar, 1, "r1"},
              {BlockKind::kComplexScalar, 1, "c1"}, {BlockKind::kComplexFull, 2, "f2"}};
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  Eigen::MatrixXcd m(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) m(i, j) = cd(nd(rng), nd(rng));
  const UpperBound ub = MuUpperBound(m, s);
  Eigen::MatrixXcd t, ti, gh;
  ASSERT_TRUE(ScalingMatrices(s, ub.scalings, &t, &ti, &gh));
  // THEN T T^-1 = I, Gh is Hermitian and lambda_max(Mh^* Mh + j (Gh Mh - Mh^* Gh)) = UpperBoundAt^2
  EXPECT_LT((t * ti - Eigen::MatrixXcd::Identity(6, 6)).norm(), 1e-10);
  EXPECT_LT((gh - gh.adjoint()).norm(), 1e-14);
  const Eigen::MatrixXcd mh = t * m * ti;
  Eigen::MatrixXcd h = mh.adjoint() * mh + cd(0, 1) * (gh * mh - mh.adjoint() * gh);
  h = 0.5 * (h + h.adjoint()).eval();
  const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd>(h).eigenvalues().maxCoeff();
  const double at = UpperBoundAt(m, s, ub.scalings);
  EXPECT_NEAR(std::sqrt(std::max(lmax, 0.0)), at, 1e-10 * at);
  EXPECT_NEAR(at, ub.value, 1e-10 * ub.value);
}

// A(delta) = [-1 + h d1, 1; -4, -1 + h d2]: trace -2 + h (d1 + d2), det a11 a22 + 4. An eigenvalue
// at j w (w > 0) needs a22 = -a11 = -x and 4 - x^2 = w^2, i.e. box size (1 + |x|) / h, so
//   mu(w) = h / (1 + sqrt(4 - w^2)) for w <= 2, 0 for w > 2: the sup over a band holding 2 is h.
void TwoParameterPlant(const std::vector<double>& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b) {
  a->resize(2, 2);
  *a << p[0], 1.0, -4.0, p[1];
  b->resize(2, 1);
  *b << 0.0, 1.0;
}

ParametricLft AnalyticLft(double h) {
  const Eigen::MatrixXd k = Eigen::MatrixXd::Zero(1, 2);
  return BuildStateFeedbackLft(TwoParameterPlant, {-1.0, -1.0}, {0, 1}, {h, h}, {"a11", "a22"}, k);
}

TEST(MuSweep, ReturnsTheScalingsOfEveryGridValueAndOfThePeak) {
  const ParametricLft lft = AnalyticLft(0.5);
  const FrequencyResponder fr(lft.m);
  for (bool peak_only : {true, false}) {
    SweepOptions opt;
    opt.points = 30;
    opt.peak_only = peak_only;
    const MuSweepResult sw = MuSweep([&](double w) { return fr.EvalJw(w); }, lft.structure, opt);
    ASSERT_EQ(sw.scalings.size(), sw.w_rad_s.size());
    ASSERT_EQ(sw.polished.size(), sw.w_rad_s.size());
    int polished = 0;
    for (size_t i = 0; i < sw.w_rad_s.size(); ++i) {
      EXPECT_NEAR(UpperBoundAt(fr.EvalJw(sw.w_rad_s[i]), lft.structure, sw.scalings[i]), sw.upper[i], 1e-9 * sw.upper[i]);
      polished += sw.polished[i] ? 1 : 0;
    }
    EXPECT_EQ(polished, peak_only ? 30 - sw.skipped : 30);
    ASSERT_GT(sw.peak_scalings.size(), 0);
    EXPECT_NEAR(UpperBoundAt(fr.EvalJw(sw.peak.w_rad_s), lft.structure, sw.peak_scalings), sw.peak.value,
                1e-9 * sw.peak.value);
  }
}

TEST(BandCertificate, AnalyticTwoParameterPeakIsBoundedTightly) {
  const double h = 0.5;
  const ParametricLft lft = AnalyticLft(h);
  // The analytic mu at a few frequencies is between the lower bound and UpperBoundAt there.
  const FrequencyResponder fr(lft.m);
  for (double w : {0.3, 1.0, 1.7, 1.99}) {
    const double exact = h / (1 + std::sqrt(4 - w * w));
    EXPECT_LE(MuLowerBound(fr.EvalJw(w), lft.structure).value, exact * (1 + 1e-6)) << w;
    EXPECT_GE(MuUpperBound(fr.EvalJw(w), lft.structure).value, exact * (1 - 1e-9)) << w;
  }
  for (int points : {20, 60, 300}) {
    SweepOptions opt;
    opt.points = points;
    const ParametricMuReport r = AnalyseParametricLft(lft, opt);
    std::printf("analytic h = %.2f, %3d points: mu_upper %.6f, certified %.6f (splits %d, re-optimised %d), "
                "lower %.6f, exact sup %.6f\n",
                h, points, r.mu_upper, r.mu_upper_certified, r.certificate_splits, r.certificate_reoptimised,
                r.mu_lower, h);
    // THEN the certificate is at least the exact sup (attained at w = 2) and the grid peak,
    // and within 1 % of the exact sup
    ASSERT_TRUE(std::isfinite(r.mu_upper_certified));
    EXPECT_GE(r.mu_upper_certified, h * (1 - 1e-9));
    EXPECT_GE(r.mu_upper_certified, r.mu_upper * (1 - 1e-12));
    EXPECT_LE(r.mu_upper_certified, h * 1.01);
    // and above every lower bound found at random frequencies of the band
    double w_at = 0.0;
    const double lb = LowerBoundsOnBand(lft, opt.w_min_rad_s, opt.w_max_rad_s, 200, 11u + points, &w_at);
    EXPECT_GE(r.mu_upper_certified, lb) << "lower bound " << lb << " at " << w_at;
  }
}

TEST(BandCertificate, PoleOnTheAxisInsideTheBandGivesInfinityNotAWrongNumber) {
  // GIVEN A(delta) = [h d1, 1; -4, h d2]: nominal poles at +- 2j, inside the band [0.5, 3.6] but
  // between grid points (mu(M(jw)) -> inf as w -> 2)
  const Eigen::MatrixXd k = Eigen::MatrixXd::Zero(1, 2);
  const ParametricLft lft = BuildStateFeedbackLft(TwoParameterPlant, {0.0, 0.0}, {0, 1}, {0.5, 0.5}, {"a11", "a22"}, k);
  const FrequencyResponder fr(lft.m);
  SweepOptions opt;
  opt.points = 5;
  opt.w_min_rad_s = 0.5;
  opt.w_max_rad_s = 3.6;
  opt.peak_only = true;
  opt.lower_at_peak = false;
  const MuSweepResult sw = MuSweep([&](double w) { return fr.EvalJw(w); }, lft.structure, opt);
  // THEN the grid peak is finite but no depth of bisection covers w = 2: +inf, never finite
  EXPECT_TRUE(std::isfinite(sw.peak.value));
  for (int depth : {0, 8, 30}) {
    BandCertificateOptions co;
    co.max_depth = depth;
    const BandCertificate c = CertifyMuOnBand(lft.m, lft.structure, sw, co);
    EXPECT_GT(c.uncovered, 0) << depth;
    EXPECT_TRUE(std::isinf(c.value)) << depth;
  }
}

TEST(BandCertificate, CoarseGridIsCoveredByBisection) {
  // GIVEN the analytic LFT on three grid points over four decades
  const ParametricLft lft = AnalyticLft(0.5);
  const FrequencyResponder fr(lft.m);
  SweepOptions opt;
  opt.points = 3;
  opt.peak_only = true;
  const MuSweepResult sw = MuSweep([&](double w) { return fr.EvalJw(w); }, lft.structure, opt);
  // THEN bisection covers the band, above the exact sup 0.5 and within 1 % of it
  const BandCertificate c = CertifyMuOnBand(lft.m, lft.structure, sw);
  EXPECT_EQ(c.uncovered, 0);
  EXPECT_GE(c.value, 0.5 * (1 - 1e-9));
  EXPECT_LE(c.value, 0.5 * 1.01);
  EXPECT_GT(c.splits, 0);
}

TEST(BandCertificate, IsAnUpperBoundEvenFromCheapScalings) {
  // GIVEN the MH1000 K1 LFT and a sweep whose scalings are Osborne's (G = 0) at every grid point
  const ParametricLft lft = Mh1000Lft("K1");
  const FrequencyResponder fr(lft.m);
  SweepOptions opt;
  opt.points = 40;
  opt.peak_only = true;
  MuSweepResult sw = MuSweep([&](double w) { return fr.EvalJw(w); }, lft.structure, opt);
  for (size_t i = 0; i < sw.w_rad_s.size(); ++i) sw.scalings[i] = OsborneUpperBound(fr.EvalJw(sw.w_rad_s[i]), lft.structure).scalings;
  sw.peak_scalings.resize(0);
  const BandCertificate c = CertifyMuOnBand(lft.m, lft.structure, sw);
  double w_at = 0.0;
  const double lb = LowerBoundsOnBand(lft, opt.w_min_rad_s, opt.w_max_rad_s, 300, 5u, &w_at);
  std::printf("MH1000 K1 from Osborne scalings: certified %.5f (peak %.5f), splits %d, re-optimised %d; "
              "best random lower bound %.5f at %.4g rad/s\n",
              c.value, sw.peak.value, c.splits, c.reoptimised, lb, w_at);
  // THEN the certificate still holds above every lower bound found
  ASSERT_TRUE(std::isfinite(c.value));
  EXPECT_GE(c.value, lb);
  EXPECT_GE(c.value, sw.peak.value * (1 - 1e-12));
}

struct ComputeMuResultPrinter {
  ComputeMuResultPrinter(const Eigen::MatrixXcd& m, const BlockStructure& s) : r(ComputeMu(m, s)) {}
  MuResult r;
};

// The MH1000 studies of the campaigns (RunParametric: gain = the campaign's SCAS): the demo's
// four parameters and the regression campaign's nine aerodynamic coefficients, gain K4.
struct Mh1000Case {
  const char* gain;
  std::vector<std::string> names;
  int points;
  std::vector<std::string> free;
};

TEST(BandCertificate, Mh1000PeakIsCertifiedOverTheBand) {
  const std::vector<Mh1000Case> cases = {
      {"K4", {"C_Zq", "C_mq", "C_Zdelta", "C_mdelta"}, 60, {"C_mq", "C_mdelta"}},  // deploy/campaigns/mh1000-demo.yaml
      {"K4", {}, 40, {}},   // regression-mh1000.yaml
      {"K4", {}, 300, {}},  // the stage's default grid
  };
  for (const auto& k : cases) {
    const ParametricLft lft = Mh1000Lft(k.gain, k.names);
    const FrequencyResponder fr(lft.m);
    SweepOptions opt;
    opt.points = k.points;
    opt.peak_only = true;  // as AnalyseParametricLft
    const auto t0 = std::chrono::steady_clock::now();
    const MuSweepResult sw = MuSweep([&](double w) { return fr.EvalJw(w); }, lft.structure, opt);
    const auto t1 = std::chrono::steady_clock::now();
    BandCertificateOptions co;
    const BandCertificate c = CertifyMuOnBand(lft.m, lft.structure, sw, co);
    const auto t2 = std::chrono::steady_clock::now();
    const double ts = std::chrono::duration<double>(t1 - t0).count(), tc = std::chrono::duration<double>(t2 - t1).count();
    double w_at = 0.0;
    const double lb = LowerBoundsOnBand(lft, opt.w_min_rad_s, opt.w_max_rad_s, 300, 17u, &w_at);
    double lower = std::max(sw.at_peak.lower, lb);
    std::printf("MH1000 %s %zu parameters %3d points: mu_upper %.5f @ %.4g, certified %.5f @ %.4g, mu_lower %.5f "
                "(random-w lower %.5f @ %.4g); gap certified/lower %.2f %%, upper/lower %.2f %%; splits %d, "
                "re-optimised %d; sweep %.3f s, certificate %.3f s (%.1f %%)\n",
                k.gain, lft.names.size(), k.points, sw.peak.value, sw.peak.w_rad_s, c.value, c.w_rad_s,
                sw.at_peak.lower, lb, w_at, 100 * (c.value / lower - 1), 100 * (sw.peak.value / lower - 1), c.splits,
                c.reoptimised, ts, tc, 100 * tc / ts);
    // The largest anchor bound: both bounds there, optimised cold (a peak the grid missed shows
    // up here with a lower bound above the sweep's mu_upper).
    const ComputeMuResultPrinter at{fr.EvalJw(c.anchor_peak_w_rad_s), lft.structure};
    std::printf("    largest anchor bound %.5f at %.5g rad/s: there upper %.5f, lower %.5f (cold)\n", c.anchor_peak,
                c.anchor_peak_w_rad_s, at.r.upper, at.r.lower);
    // The whole report (as RunParametric: sweep, certificate, mu-sensitivities): the share the
    // certificate adds.
    const auto t3 = std::chrono::steady_clock::now();
    const ParametricMuReport rep = AnalyseParametricLft(lft, opt);
    const double tr = std::chrono::duration<double>(std::chrono::steady_clock::now() - t3).count();
    std::printf("    report %.3f s, of which the certificate ~%.1f %% (+%.1f %% over the report without it)\n", tr,
                100 * tc / tr, 100 * tc / (tr - tc));
    EXPECT_EQ(rep.mu_upper_certified, c.value);
    lower = std::max(lower, at.r.lower);
    std::printf("    gap certified / best lower bound %.2f %%, sweep mu_upper / best lower bound %.2f %%\n",
                100 * (c.value / lower - 1), 100 * (sw.peak.value / lower - 1));
    if (!k.free.empty()) {  // the demo stage also runs skewed mu
      const auto t4 = std::chrono::steady_clock::now();
      (void)SkewedParametricLft(lft, k.free, opt);
      const double tk = std::chrono::duration<double>(std::chrono::steady_clock::now() - t4).count();
      std::printf("    with skewed mu (%.3f s) the stage's certificate share is %.1f %%\n", tk, 100 * tc / (tr + tk));
    }
    // THEN the certificate is finite, never below a lower bound found anywhere in the band nor
    // below the grid peak, within 0.5 % of the largest anchor bound (target 0.1 %) and within
    // 2.5 % of the best lower bound found (the 40-point grid misses the peak at 1.73 rad/s, where
    // the lower bounds found here are up to 1.2 % loose)
    ASSERT_TRUE(std::isfinite(c.value)) << k.gain;
    EXPECT_EQ(c.uncovered, 0);
    EXPECT_GE(c.value, lower);
    EXPECT_GE(c.value, sw.peak.value * (1 - 1e-12));
    EXPECT_GE(c.anchor_peak, sw.peak.value * (1 - 1e-12));
    EXPECT_LE(c.value, c.anchor_peak * 1.005);
    EXPECT_LE(c.value, lower * 1.025);
  }
}

}  // namespace
}  // namespace clearance::mu
