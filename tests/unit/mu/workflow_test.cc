// Sweeps, skewed mu, weight fitting, the QTW (seed 002) and parametric (seed 004) workflows.
#include <cmath>
#include <cstdio>
#include <complex>
#include <random>

#include <gtest/gtest.h>

#include "clearance/lti/freq_response.h"
#include "clearance/mu/parametric_lft.h"
#include "clearance/mu/qtw_robustness.h"
#include "clearance/mu/skewed_mu.h"
#include "clearance/mu/sweep.h"
#include "clearance/mu/weight_fit.h"

namespace clearance::mu {
namespace {

using cd = std::complex<double>;

TEST(MuSweep, FindsLightlyDampedPeakBetweenGridPoints) {
  SweepOptions opt;
  const auto grid = LogGrid(opt);
  const double wn = std::sqrt(grid[150] * grid[151]);  // exactly between two grid points
  const double zeta = 1e-3;
  auto m = [&](double w) {
    Eigen::MatrixXcd g(1, 1);
    g(0, 0) = wn * wn / cd(wn * wn - w * w, 2 * zeta * wn * w);
    return g;
  };
  const double truth = 1.0 / (2 * zeta * std::sqrt(1 - zeta * zeta));
  const MuSweepResult r = MuSweep(m, {{{BlockKind::kComplexFull, 1, ""}}}, opt);
  double grid_max = 0.0;
  for (double v : r.upper) grid_max = std::max(grid_max, v);
  EXPECT_LT(grid_max, 0.2 * truth);  // the grid alone misses it
  EXPECT_NEAR(r.peak.value, truth, 1e-3 * truth);
  EXPECT_NEAR(r.peak.w_rad_s, wn * std::sqrt(1 - 2 * zeta * zeta), 1e-5 * wn);
}

// M(s) = R (sI - A)^-1 L of a random stable 4-state loop with `blocks` real parameters, each
// entering through a rank-1 direction (one real scalar block per parameter).
MatrixOfFrequency RandomRealLft(int blocks, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  const int n = 4;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = nd(rng);
  const double shift = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues().real().maxCoeff();
  a -= (shift + 0.3) * Eigen::MatrixXd::Identity(n, n);  // stable, lightly damped
  Eigen::MatrixXd l(n, blocks), r(blocks, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < blocks; ++j) {
      l(i, j) = nd(rng);
      r(j, i) = nd(rng);
    }
  StateSpace g;
  g.a = a;
  g.b = l;
  g.c = r;
  g.d = Eigen::MatrixXd::Zero(blocks, blocks);
  const FrequencyResponder fr(g);
  return [fr](double w) { return fr.EvalJw(w); };
}

TEST(MuSweep, SkippedFrequenciesDoNotChangeThePeak) {
  // GIVEN random real-parameter LFTs; the reference polishes every grid frequency (the cold
  // optimisation of MuUpperBound at each point, independent of the neighbours), the peak-only
  // sweep polishes only where no cheap certificate is below the running maximum
  SweepOptions opt;
  opt.points = 60;
  opt.lower_at_peak = false;
  opt.peak_only = true;
  int skipped = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const MatrixOfFrequency m = RandomRealLft(5, seed);
    const BlockStructure s = RealScalars(5);
    const MuSweepResult sk = MuSweep(m, s, opt);
    skipped += sk.skipped;
    double reference = 0.0, grid = 0.0;
    for (size_t k = 0; k < sk.w_rad_s.size(); ++k) {
      const Eigen::MatrixXcd mk = m(sk.w_rad_s[k]);
      reference = std::max(reference, std::min(MuUpperBound(mk, s).value, OsborneUpperBound(mk, s).value));
      grid = std::max(grid, sk.upper[k]);
      // THEN every stored value, skipped or not, is a valid upper bound (>= a lower bound there)
      if (k % 6 == 0) {
        EXPECT_GE(sk.upper[k], MuLowerBound(mk, s).value * (1 - 1e-9)) << seed << " " << k;
      }
    }
    // AND the grid maximum is never above that of the fully polished grid, and within 2 % below
    // it (polishing also tries a warm start, which can only tighten a point)
    EXPECT_LE(grid, reference * (1 + 1e-12)) << seed;
    EXPECT_GE(grid, reference * (1 - 2e-2)) << seed;
    std::printf("seed %u: peak-only grid max %.6g, cold-polished reference %.6g, skipped %d\n", seed, grid, reference, sk.skipped);
    // AND the refined peak is certified at its frequency and not below the grid maximum
    EXPECT_GE(sk.peak.value, grid);
    EXPECT_LE(sk.peak.value, MuUpperBound(m(sk.peak.w_rad_s), s).value * (1 + 1e-12)) << seed;
    EXPECT_GE(sk.peak.value, MuLowerBound(m(sk.peak.w_rad_s), s).value * (1 - 1e-9)) << seed;
  }
  EXPECT_GT(skipped, 100);  // the shortcut was exercised (240 grid points in all)
}

TEST(RefinePeaks, EarlyStoppedLosersDoNotChangeTheSearch) {
  // GIVEN a smooth peak and an f that returns an adversarial value (far below) whenever its true
  // value is below the floor it is given, as an early-stopped optimiser may
  std::vector<double> grid, values;
  for (int i = 0; i < 20; ++i) grid.push_back(std::exp(0.1 * i));
  auto truth = [](double w) { return 1.0 / (1.0 + 40.0 * std::pow(std::log(w) - 0.93, 2)) + 0.1 * std::sin(3 * w); };
  for (double w : grid) values.push_back(truth(w));
  auto exact = [&](double w, double) { return truth(w); };
  auto lazy = [&](double w, double floor) { return truth(w) < floor ? floor - 1.0 : truth(w); };
  // WHEN both are refined THEN the search takes the same steps and finds the same peak
  const Peak a = RefinePeaks(exact, grid, values, 3, 30, nullptr);
  const Peak b = RefinePeaks(lazy, grid, values, 3, 30, nullptr);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.w_rad_s, b.w_rad_s);
  // AND a bracket tolerance stops earlier at a frequency within that tolerance
  const Peak c = RefinePeaks(lazy, grid, values, 3, 30, nullptr, 1e-4);
  EXPECT_NEAR(std::log(c.w_rad_s), std::log(a.w_rad_s), 1e-4);
  EXPECT_LE(c.value, a.value);
  EXPECT_NEAR(c.value, a.value, 1e-6);
}

TEST(MuSweep, PeakOnlyMatchesTheExhaustiveSweep) {
  // GIVEN random real-parameter LFTs; the reference optimises every grid point (warm chain) and
  // refines with 30 full golden-section steps
  SweepOptions fast;
  fast.points = 60;
  fast.lower_at_peak = false;
  fast.peak_only = true;
  SweepOptions full = fast;
  full.peak_only = false;
  full.refine_tolerance_log_w = 0.0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    const MatrixOfFrequency m = RandomRealLft(5, seed);
    const BlockStructure s = RealScalars(5);
    const MuSweepResult a = MuSweep(m, s, fast), b = MuSweep(m, s, full);
    // THEN the peak-only peak is at most 1 % above the exhaustive one (it may be lower: both are
    // certified, and a warm chain can be loose) and not below the lower bound at either peak
    // frequency (it did not miss the exhaustive sweep's peak)
    const double lo_a = MuLowerBound(m(a.peak.w_rad_s), s).value, lo_b = MuLowerBound(m(b.peak.w_rad_s), s).value;
    std::printf("seed %u: peak-only %.6g @ %.5g (%d cold re-checks), exhaustive %.6g @ %.5g, lower %.6g / %.6g\n",
                seed, a.peak.value, a.peak.w_rad_s, a.peak_rechecks, b.peak.value, b.peak.w_rad_s, lo_a, lo_b);
    EXPECT_LE(a.peak.value, b.peak.value * (1 + 1e-2)) << seed;
    EXPECT_GE(a.peak.value, lo_a * (1 - 1e-9)) << seed;
    // (seed 1: loose warm values led the golden section to 1.013 rad/s, whose cold re-check gave
    // 15.7, below the lower bound 16.3 at 1.024 rad/s; the other refinement points are now
    // re-checked cold too, so the peak is >= mu at every evaluated frequency)
    EXPECT_GE(a.peak.value, lo_b * (1 - 1e-9)) << seed;
    // AND the peak is at least the largest lower bound on the grid (both sweeps' grids are equal)
    double lo_grid = 0.0;
    for (double w : a.w_rad_s) lo_grid = std::max(lo_grid, MuLowerBound(m(w), s).value);
    EXPECT_GE(a.peak.value, lo_grid * (1 - 1e-9)) << seed;
    EXPECT_GE(b.peak.value, lo_grid * (1 - 1e-9)) << seed;
    // AND every exact-curve value is certified: at least the lower bound at its frequency
    for (size_t k = 0; k < b.w_rad_s.size(); k += 7) {
      EXPECT_GE(b.upper[k], MuLowerBound(m(b.w_rad_s[k]), s).value * (1 - 1e-9)) << seed << " " << k;
    }
  }
}

TEST(MuSweep, ExactCurveRecoversFromAStalledWarmStart) {
  // GIVEN the random LFT whose warm chain stalled after its sharp peak (seed 1: 20.5 at 1.08 rad/s
  // where the cold optimisation certifies 11.3)
  SweepOptions opt;
  opt.points = 60;
  opt.lower_at_peak = false;
  const MatrixOfFrequency m = RandomRealLft(5, 1);
  const BlockStructure s = RealScalars(5);
  const MuSweepResult r = MuSweep(m, s, opt);
  // THEN no grid value is more than 5 % above the cold optimisation there (the stall check
  // restarts cold), and none is below the lower bound
  for (size_t k = 25; k < 40; ++k) {
    const Eigen::MatrixXcd mk = m(r.w_rad_s[k]);
    EXPECT_LE(r.upper[k], MuUpperBound(mk, s).value * 1.05) << k;
    EXPECT_GE(r.upper[k], MuLowerBound(mk, s).value * (1 - 1e-9)) << k;
  }
}

TEST(SkewedMu, EqualsWorstCaseGainOfMobiusMap) {
  std::mt19937 rng(11);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::MatrixXcd n(2, 2);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) n(i, j) = cd(nd(rng), nd(rng));
    n(0, 0) *= 0.6 / std::abs(n(0, 0));  // |N11| < 1: robustly stable
    // max over |Delta| <= 1 of |N22 + b Delta / (1 - a Delta)|: the image of the unit disc is the
    // disc with centre conj(a)/(1-|a|^2) and radius 1/(1-|a|^2) scaled by b = N12 N21.
    const cd a = n(0, 0), b = n(0, 1) * n(1, 0);
    const double den = 1 - std::norm(a);
    const double truth = std::abs(n(1, 1) + b * std::conj(a) / den) + std::abs(b) / den;
    const SkewedMuResult r = SkewedMu(n, ComplexScalars(2), {false, true});
    EXPECT_NEAR(r.upper, truth, 1e-6 * truth) << trial;
    EXPECT_NEAR(r.lower, truth, 1e-3 * truth) << trial;
    EXPECT_LE(std::abs(r.worst_delta(0, 0)), 1 + 1e-9);
  }
}

TEST(WeightFit, CoversRelativeErrorAtEveryGridFrequency) {
  SweepOptions opt;
  const auto w = LogGrid(opt);
  std::vector<double> l;
  for (double x : w) {
    const cd s(0, x);
    const cd g1 = 1.0 / (s * s + 0.4 * s + 1.0), g2 = 1.2 / (s * s + 0.3 * s + 1.3);
    l.push_back(std::abs((g1 - g2) / g2) + 0.02 * x / (1 + x));
  }
  const ZpkWeight wu = FitCoveringWeight(w, l, 4);
  double worst = 0.0;
  for (size_t k = 0; k < w.size(); ++k) {
    EXPECT_GE(wu.Magnitude(w[k]), l[k]) << k;
    worst = std::max(worst, wu.Magnitude(w[k]) / l[k]);
  }
  for (size_t i = 0; i < wu.poles.size(); ++i) {
    EXPECT_GT(wu.poles[i], 0.0);
    EXPECT_GT(wu.zeros[i], 0.0);
  }
  // The state-space form has the same magnitude.
  const StateSpace g = wu.ToStateSpace();
  EXPECT_NEAR(MaxSingularValue(g, 0.7), wu.Magnitude(0.7), 1e-9 * wu.Magnitude(0.7));
}

TEST(WeightFit, SecondOrderSectionsRealiseTheirMagnitude) {
  ZpkWeight w;
  w.gain = 0.7;
  w.zeros = {0.5};
  w.poles = {3.0};
  w.sections = {{1.2, 0.3, 2.0, 0.1}, {8.0, 2.5, 20.0, 1.4}};  // complex and real roots
  const StateSpace g = w.ToStateSpace();
  EXPECT_EQ(g.num_states(), w.order());
  for (double x : {0.01, 0.3, 1.2, 2.0, 7.0, 50.0}) {
    const cd s(0, x);
    cd h = w.gain * (s + 0.5) / (s + 3.0);
    h *= (s * s + 2.0 * 0.3 * 1.2 * s + 1.44) / (s * s + 2.0 * 0.1 * 2.0 * s + 4.0);
    h *= (s * s + 2.0 * 2.5 * 8.0 * s + 64.0) / (s * s + 2.0 * 1.4 * 20.0 * s + 400.0);
    EXPECT_NEAR(w.Magnitude(x), std::abs(h), 1e-12 * std::abs(h)) << x;
    EXPECT_NEAR(MaxSingularValue(g, x), std::abs(h), 1e-9 * std::abs(h)) << x;
  }
  const Eigen::VectorXcd p = Eigen::EigenSolver<Eigen::MatrixXd>(g.a).eigenvalues();
  EXPECT_LT(p.real().maxCoeff(), 0.0);
}

TEST(WeightFit, TheBandFitReachesABandThatAnOrderFourWeightFits) {
  // l = |W*| of a known order-4 weight with a resonant bump and a steep drop; u = 1.1 l: the
  // band is feasible (position 0 is reachable), the fit covers l on the grid and stays inside.
  SweepOptions opt;
  const auto w = LogGrid(opt);
  ZpkWeight truth;
  truth.gain = 0.4;
  truth.sections = {{0.3, 0.9, 1.3, 0.15}, {6.0, 0.6, 2.5, 0.7}};
  std::vector<double> l, u;
  for (double x : w) {
    l.push_back(truth.Magnitude(x));
    u.push_back(1.1 * l.back());
  }
  const BandFit f = FitBandWeight(w, l, u, 2);
  for (size_t k = 0; k < w.size(); ++k) ASSERT_GE(f.weight.Magnitude(w[k]), l[k]) << w[k];
  EXPECT_LT(f.band_position, 1.0);
  double worst = 0.0;
  for (size_t k = 0; k < w.size(); ++k) worst = std::max(worst, f.weight.Magnitude(w[k]) / l[k]);
  EXPECT_LE(worst, 1.1);
  EXPECT_NEAR(std::log(worst) / std::log(1.1), f.band_position, 1e-9);
  EXPECT_GT(f.evaluations, 0);
  EXPECT_THROW(FitBandWeight(w, l, std::vector<double>(3, 1.0), 2), std::invalid_argument);
  std::vector<double> bad = l;
  bad[5] = 0.0;
  EXPECT_THROW(FitBandWeight(w, bad, u, 2), std::invalid_argument);
}

// A small stable pitch-rate channel q / [d1 d2] with one perturbed neighbour.
StateSpace RateChannel(double m_alpha, double m_q, double e1, double e2) {
  StateSpace g;
  g.a.resize(2, 2);
  g.a << -1.0, 1.0, m_alpha, m_q;  // [alpha q]
  g.b.resize(2, 2);
  g.b << 0.0, 0.0, e1, e2;
  g.c.resize(1, 2);
  g.c << 0.0, 1.0;
  g.d = Eigen::MatrixXd::Zero(1, 2);
  g.Validate();
  return g;
}

TEST(QtwWorkflow, MetricsAreOrderedAndWeightCovers) {
  QtwPointInput in;
  in.point = "synthetic";
  in.g_q_nominal = RateChannel(-4.0, -2.0, -0.05, -0.03);
  in.g_q_perturbed = {RateChannel(-3.5, -1.8, -0.055, -0.03), RateChannel(-4.4, -2.2, -0.045, -0.028)};
  in.gains = {-50.0, -20.0, 10.0, 8.0};
  in.ws_k_hf = 0.5;
  in.ws_z = 0.5;
  in.ws_p = 0.005;
  const QtwRobustnessResult r = EvaluateQtwDesignPoint(in);
  ASSERT_TRUE(r.nominally_stable);
  for (size_t k = 0; k < r.curves.w_rad_s.size(); ++k) EXPECT_GE(r.curves.w_u_mag[k], r.curves.l[k]);
  EXPECT_LE(r.j_rs, r.j_rp * (1 + 1e-9));
  EXPECT_LE(r.j_np, r.j_rp * (1 + 1e-9));
  EXPECT_LE(r.j_rp_lower, r.j_rp * (1 + 1e-12));
  EXPECT_NEAR(r.j_rp_lower, r.j_rp, 1e-3 * r.j_rp);  // two complex scalar blocks: mu is exact
  for (size_t k = 0; k < r.curves.w_rad_s.size(); ++k) {
    EXPECT_GE(r.curves.s_wc[k], r.curves.s_nominal[k] * (1 - 1e-9)) << k;
  }
  // J_NP against an independent dense evaluation of |W_S S_theta| on 20000 points.
  const StateSpace p = QtwAugmentedPlant(in.g_q_nominal, r.w_u.ToStateSpace(), [&] {
    StateSpace ws;
    ws.a = Eigen::MatrixXd::Constant(1, 1, -in.ws_p);
    ws.b = Eigen::MatrixXd::Ones(1, 1);
    ws.c = Eigen::MatrixXd::Constant(1, 1, in.ws_k_hf * (in.ws_z - in.ws_p));
    ws.d = Eigen::MatrixXd::Constant(1, 1, in.ws_k_hf);
    return ws;
  }());
  // Nominal S_theta from first principles: loop L = C(s) G(s) / s on the theta channel.
  double dense = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double w = 1e-2 * std::pow(1e4, k / 19999.0);
    const cd s(0, w);
    const FrequencyResponder fg(in.g_q_nominal);
    const Eigen::MatrixXcd gq = fg.EvalJw(w);
    // u_j = k_pi(s) e + k_j q, q = gq u, theta = q / s, e = w - theta.
    const cd kpi = in.gains.k_p + in.gains.k_i / s;
    const cd g1 = gq(0, 0), g2 = gq(0, 1);
    // q = (g1 + g2) kpi e + (g1 k1 + g2 k2) q  ->  q = (g1+g2) kpi e / (1 - g1 k1 - g2 k2)
    const cd qe = (g1 + g2) * kpi / (1.0 - g1 * in.gains.k_flelv - g2 * in.gains.k_pwelv);
    const cd sens = 1.0 / (1.0 + qe / s);
    const double wsm = in.ws_k_hf * std::hypot(w, in.ws_z) / std::hypot(w, in.ws_p);
    dense = std::max(dense, std::abs(sens) * wsm);
  }
  EXPECT_NEAR(r.j_np, dense, 1e-4 * dense);
  EXPECT_EQ(p.num_inputs(), 4);
}

// A 2-state loop whose closed-loop matrix is affine in three parameters.
void Plant(const std::vector<double>& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b) {
  a->resize(2, 2);
  *a << p[0], 1.0, p[1], p[2];
  b->resize(2, 1);
  *b << 0.0, 1.0;
}

TEST(ParametricLft, AffineModelIsExactAndWorstCaseIsOnTheImaginaryAxis) {
  Eigen::MatrixXd k(1, 2);
  k << 0.0, 0.0;
  const std::vector<double> p0 = {-1.0, -2.0, -0.5};
  const ParametricLft lft = BuildStateFeedbackLft(Plant, p0, {0, 1, 2}, {0.4, 1.0, 0.4}, {"a11", "a21", "a22"}, k);
  for (double e : lft.affinity_error) EXPECT_LT(e, 1e-12);
  SweepOptions opt;
  opt.points = 40;
  const ParametricMuReport r = AnalyseParametricLft(lft, opt);
  ASSERT_GT(r.mu_upper, 0.0);
  EXPECT_LE(r.mu_lower, r.mu_upper * (1 + 1e-9));
  EXPECT_GT(r.mu_lower, 0.7 * r.mu_upper);
  // The worst case puts a closed-loop eigenvalue at +- j w_peak.
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(ClosedLoopAt(lft, r.worst_delta), false).eigenvalues();
  double best = 1e9;
  for (int i = 0; i < ev.size(); ++i) best = std::min(best, std::abs(ev(i) - cd(0, r.peak_w_rad_s)) + std::abs(ev(i).real()));
  EXPECT_LT(best, 1e-4 * (1 + r.peak_w_rad_s));
  // Every vertex of the box shrunk to 0.99 / mu_upper is stable (the guarantee).
  const double s = 0.99 / r.mu_upper;
  for (int v = 0; v < 8; ++v) {
    const std::vector<double> d = {s * (v & 1 ? 1 : -1), s * (v & 2 ? 1 : -1), s * (v & 4 ? 1 : -1)};
    const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(ClosedLoopAt(lft, d), false).eigenvalues();
    EXPECT_LT(e.real().maxCoeff(), 0.0) << v;
  }
  ASSERT_EQ(r.sensitivity.size(), 3u);
  // Skewed mu with a22 free: fixed parameters stay inside |delta| <= 1.
  const SkewedMuReport sk = SkewedParametricLft(lft, {"a22"}, opt);
  EXPECT_LE(sk.nu_lower, sk.nu_upper * (1 + 1e-9));
  ASSERT_EQ(sk.worst_delta.size(), 3u);
  EXPECT_LE(std::abs(sk.worst_delta[0]), 1 + 1e-6);
  EXPECT_LE(std::abs(sk.worst_delta[1]), 1 + 1e-6);
  EXPECT_NEAR(std::abs(sk.worst_delta[2]), sk.destabilising_scaling, 1e-6 * sk.destabilising_scaling);
  EXPECT_GE(sk.destabilising_scaling, sk.allowable_scaling * (1 - 1e-9));
}

}  // namespace
}  // namespace clearance::mu
