// Doublet and frequency-sweep criteria against closed loops whose responses are known in
// closed form: a first-order loop T(s) = a / (s + a) and a second-order loop
// T(s) = wn^2 / (s^2 + 2 zeta wn s + wn^2).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "clearance/criteria/frequency_estimate.h"
#include "clearance/criteria/library.h"
#include "clearance/criteria/manoeuvre_criteria.h"
#include "clearance/util/error.h"

namespace clearance {
namespace {

StateSpace FirstOrder(double a) {
  StateSpace g;
  g.a = Eigen::MatrixXd::Constant(1, 1, -a);
  g.b = Eigen::MatrixXd::Constant(1, 1, a);
  g.c = Eigen::MatrixXd::Constant(1, 1, 1.0);
  g.d = Eigen::MatrixXd::Zero(1, 1);
  g.input_names = {"theta_cmd"};
  g.output_names = {"theta"};
  g.Validate();
  return g;
}

StateSpace SecondOrder(double wn, double zeta) {
  StateSpace g;
  g.a.resize(2, 2);
  g.a << 0.0, 1.0, -wn * wn, -2.0 * zeta * wn;
  g.b.resize(2, 1);
  g.b << 0.0, wn * wn;
  g.c.resize(1, 2);
  g.c << 1.0, 0.0;
  g.d = Eigen::MatrixXd::Zero(1, 1);
  g.input_names = {"theta_cmd"};
  g.output_names = {"theta"};
  g.Validate();
  return g;
}

std::complex<double> SecondOrderT(double wn, double zeta, double f_hz) {
  const std::complex<double> s(0.0, 2.0 * M_PI * f_hz);
  return wn * wn / (s * s + 2.0 * zeta * wn * s + wn * wn);
}

ManoeuvreSpec Sweep(double f0, double f1, double duration, double tail) {
  ManoeuvreSpec m;
  m.kind = ManoeuvreKind::kSweep;
  m.amplitude_rad = 0.03;
  m.f0_hz = f0;
  m.f1_hz = f1;
  m.duration_s = duration;
  m.tail_s = tail;
  return m;
}

ManoeuvreSpec Doublet(double amp, double half) {
  ManoeuvreSpec m;
  m.kind = ManoeuvreKind::kDoublet;
  m.amplitude_rad = amp;
  m.half_period_s = half;
  m.tail_s = 10.0;
  return m;
}

TEST(Manoeuvre, doublet_and_sweep_commands_follow_their_definitions) {
  const ManoeuvreSpec d = Doublet(0.05, 1.5);
  EXPECT_EQ(ManoeuvreCommand(d, -0.01), 0.0);
  EXPECT_EQ(ManoeuvreCommand(d, 0.0), 0.05);
  EXPECT_EQ(ManoeuvreCommand(d, 1.49), 0.05);
  EXPECT_EQ(ManoeuvreCommand(d, 1.5), -0.05);
  EXPECT_EQ(ManoeuvreCommand(d, 2.99), -0.05);
  EXPECT_EQ(ManoeuvreCommand(d, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(d.record_s(), 13.0);
  const ManoeuvreSpec s = Sweep(0.1, 1.1, 10.0, 5.0);
  // Instantaneous frequency f0 + (f1 - f0) t / T: phase 2 pi (0.1 t + 0.05 t^2).
  for (double t : {0.0, 0.3, 2.0, 7.7, 10.0})
    EXPECT_NEAR(ManoeuvreCommand(s, t), 0.03 * std::sin(2 * M_PI * (0.1 * t + 0.05 * t * t)), 1e-15) << t;
  EXPECT_EQ(ManoeuvreCommand(s, 10.01), 0.0);
  EXPECT_DOUBLE_EQ(s.record_s(), 15.0);
}

TEST(FrequencyEstimate, a_sweep_of_a_first_order_loop_gives_its_analytic_response) {
  const double a = 2.0;
  const ManoeuvreSpec m = Sweep(0.05, 2.0, 40.0, 6.0);
  const ResponseTrace t = SimulateManoeuvre(FirstOrder(a), m, m.record_s(), 0.005);
  const std::vector<double> f = SweepAnalysisFrequencies(m.f0_hz, m.f1_hz, 6);
  ASSERT_EQ(f.size(), 6u);
  EXPECT_NEAR(f.front(), 0.05 + 0.195, 1e-12);
  EXPECT_NEAR(f.back(), 2.0 - 0.195, 1e-12);
  const auto est = EstimateFrequencyResponse(t, f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::complex<double> exact = a / (std::complex<double>(0.0, 2 * M_PI * f[i]) + a);
    // Tolerance: trapezoidal quadrature of the response at 200 Hz, (w h)^2 / 12 < 1e-3.
    EXPECT_NEAR(20 * std::log10(std::abs(est[i])), 20 * std::log10(std::abs(exact)), 0.01) << f[i];
    EXPECT_NEAR(std::arg(est[i]) * 180 / M_PI, std::arg(exact) * 180 / M_PI, 0.1) << f[i];
  }
}

TEST(FrequencyEstimate, a_sweep_of_a_resonant_loop_finds_its_peak) {
  const double wn = 4.0, zeta = 0.25;
  const ManoeuvreSpec m = Sweep(0.1, 1.5, 60.0, 12.0);
  const ResponseTrace t = SimulateManoeuvre(SecondOrder(wn, zeta), m, m.record_s(), 0.005);
  const std::vector<double> f = {0.3, 0.5, 0.6, wn * std::sqrt(1 - 2 * zeta * zeta) / (2 * M_PI), 0.7, 1.0};
  const auto est = EstimateFrequencyResponse(t, f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::complex<double> exact = SecondOrderT(wn, zeta, f[i]);
    EXPECT_NEAR(20 * std::log10(std::abs(est[i])), 20 * std::log10(std::abs(exact)), 0.02) << f[i];
    EXPECT_NEAR(std::arg(est[i]) * 180 / M_PI, std::arg(exact) * 180 / M_PI, 0.2) << f[i];
  }
  // The resonance peak of T: 1 / (2 zeta sqrt(1 - zeta^2)) = 6.3 dB at wn sqrt(1 - 2 zeta^2).
  EXPECT_NEAR(20 * std::log10(std::abs(est[3])), -20 * std::log10(2 * zeta * std::sqrt(1 - zeta * zeta)), 0.02);
}

TEST(DoubletMetrics, a_first_order_loop_returns_at_its_closed_form_time) {
  // y = A (1 - e^{-a t}) on [0, h), then -A + (y_h + A) e^{-a (t - h)} on [h, 2h), then y_2h e^{-a (t - 2h)}.
  const double a = 1.5, h = 1.0, amp = 0.05;
  const ManoeuvreSpec m = Doublet(amp, h);
  const ResponseTrace t = SimulateManoeuvre(FirstOrder(a), m, m.record_s(), 0.001);
  DoubletSpec spec;
  spec.return_band_pct = 10.0;
  const DoubletMetrics d = ComputeDoubletMetrics(t, m, spec);
  const double yh = amp * (1 - std::exp(-a * h));
  const double y2h = -amp + (yh + amp) * std::exp(-a * h);
  EXPECT_NEAR(d.return_time_s, std::log(std::abs(y2h) / (0.1 * amp)) / a, 2e-3);
  EXPECT_NEAR(d.peak_pct, std::max(std::abs(yh), std::abs(y2h)) / amp * 100, 0.1);
}

TEST(DoubletCriterion, passes_within_its_limits_and_fails_a_slow_return) {
  const ManoeuvreSpec m = Doublet(0.05, 1.0);
  DoubletSpec spec;
  spec.return_time_s = 1.0;
  spec.peak_pct = 150.0;
  const CriterionPtr c = MakeDoubletCriterion("doublet", spec);
  EXPECT_TRUE(c->manoeuvre_only());
  EXPECT_TRUE(c->judges(ManoeuvreKind::kDoublet));
  EXPECT_FALSE(c->judges(ManoeuvreKind::kSweep));
  const StateSpace fast = FirstOrder(3.0);  // returns in ln(9.0) / 3 = 0.73 s (closed form above)
  const StateSpace slow = FirstOrder(1.5);  // returns in ln(6.04) / 1.5 = 1.20 s
  std::string metrics;
  const CriterionVerdict ok = c->EvaluateManoeuvre(SimulateManoeuvre(fast, m, m.record_s(), 0.01), m, &fast, &metrics);
  EXPECT_TRUE(ok.pass) << ok.margin;
  EXPECT_NEAR(ok.margin, 1.0 - 0.732, 0.01);
  EXPECT_NE(metrics.find("\"return_time_s\":"), std::string::npos) << metrics;
  const CriterionVerdict bad = c->EvaluateManoeuvre(SimulateManoeuvre(slow, m, m.record_s(), 0.01), m, &slow, nullptr);
  EXPECT_FALSE(bad.pass);
  EXPECT_LT(bad.margin, 0.0);
  // A resonant loop overshoots on the reversal: the peak bound fails.
  const StateSpace resonant = SecondOrder(3.0, 0.1);
  const CriterionVerdict peak = c->EvaluateManoeuvre(SimulateManoeuvre(resonant, m, m.record_s(), 0.01), m, &resonant, nullptr);
  EXPECT_FALSE(peak.pass);
  // The record ends before the response has returned: margin -1.
  ManoeuvreSpec short_tail = m;
  short_tail.tail_s = 0.5;
  EXPECT_NE(c->CheckManoeuvre(short_tail).find("tail_s"), std::string::npos);
  const CriterionVerdict cut = c->EvaluateManoeuvre(SimulateManoeuvre(slow, short_tail, short_tail.record_s(), 0.01), short_tail, &slow, nullptr);
  EXPECT_EQ(cut.margin, -1.0);
}

TEST(FrequencyResponseCriterion, agrees_with_its_own_model_and_rejects_a_delayed_response) {
  const ManoeuvreSpec m = Sweep(0.05, 1.5, 40.0, 8.0);
  FrequencyResponseSpec spec;
  spec.gain_error_db = 1.0;
  spec.phase_error_deg = 10.0;
  spec.peak_db = 3.0;
  const CriterionPtr c = MakeFrequencyResponseCriterion("sweep", spec);
  const StateSpace g = SecondOrder(5.0, 0.7);  // well damped, no resonance peak
  std::string metrics;
  const CriterionVerdict ok = c->EvaluateManoeuvre(SimulateManoeuvre(g, m, m.record_s(), 0.005), m, &g, &metrics);
  EXPECT_TRUE(ok.pass) << ok.margin << " " << metrics;
  EXPECT_GT(ok.margin, 0.9) << metrics;  // the estimate agrees with T(jw) to << 1 dB / 10 deg
  EXPECT_NE(metrics.find("\"points\":[{\"frequency_hz\":"), std::string::npos) << metrics;
  // The "rig" response has an extra first-order lag at 2 rad/s: ~37 deg more phase lag at 1.2 Hz.
  StateSpace lagged;
  lagged.a.resize(3, 3);
  lagged.a << 0, 1, 0, -25, -7, 0, 2, 0, -2;
  lagged.b.resize(3, 1);
  lagged.b << 0, 25, 0;
  lagged.c.resize(1, 3);
  lagged.c << 0, 0, 1;
  lagged.d = Eigen::MatrixXd::Zero(1, 1);
  lagged.Validate();
  const CriterionVerdict bad = c->EvaluateManoeuvre(SimulateManoeuvre(lagged, m, m.record_s(), 0.005), m, &g, nullptr);
  EXPECT_FALSE(bad.pass);
  EXPECT_LT(bad.margin, -1.0);
  // A resonant loop breaks the peak bound even against itself.
  const StateSpace res = SecondOrder(4.0, 0.15);
  const CriterionVerdict peak = c->EvaluateManoeuvre(SimulateManoeuvre(res, m, m.record_s(), 0.005), m, &res, &metrics);
  EXPECT_FALSE(peak.pass) << metrics;
}

TEST(FrequencyResponseCriterion, on_the_model_simulates_the_sweep_and_unstable_loops_fail) {
  FrequencyResponseSpec spec;
  spec.peak_db = 3.0;
  spec.dt_s = 0.005;
  const CriterionPtr c = MakeFrequencyResponseCriterion("sweep", spec);
  const ManoeuvreSpec m = Sweep(0.1, 1.5, 30.0, 8.0);
  models::ClosedLoop loop;
  loop.system = SecondOrder(4.0, 0.15);
  LoopPoint p;
  p.loop = &loop;
  p.command_input = "theta_cmd";
  p.response_output = "theta";
  std::string metrics;
  const CriterionVerdict v = c->EvaluateManoeuvreOnModel(p, m, &metrics);
  EXPECT_FALSE(v.pass);
  // Peak over the default analysis frequencies is below the true 10.6 dB peak but far above 3 dB.
  EXPECT_LT(v.margin, -1.0) << metrics;
  loop.system.a(1, 1) = +0.5;  // negative damping
  EXPECT_EQ(c->EvaluateManoeuvreOnModel(p, m, nullptr).margin, -1.0);
  ManoeuvreSpec narrow = m;
  narrow.f1_hz = 0.2;
  FrequencyResponseSpec fixed = spec;
  fixed.frequencies_hz = {0.5};
  EXPECT_NE(MakeFrequencyResponseCriterion("f", fixed)->CheckManoeuvre(narrow).find("outside the sweep band"), std::string::npos);
  EXPECT_THROW(c->Evaluate(p), std::logic_error);
}

TEST(ManoeuvreParse, bad_entries_name_the_field) {
  struct Case { const char* yaml; const char* expect; };
  const Case cases[] = {
      {"[pitch_stepp]", "pitch_stepp"},
      {"[{doublet: {amplitude_deg: 3}}]", "half_period_s"},
      {"[{doublet: {amplitude_deg: 0, half_period_s: 1}}]", "amplitude_deg"},
      {"[{doublet: {amplitude_deg: 3, half_period_s: 1, tial_s: 3}}]", "tial_s"},
      {"[{sweep: {amplitude_deg: 2, f0_hz: 1, f1_hz: 0.5, duration_s: 20}}]", "f1_hz"},
      {"[{sweep: {amplitude_deg: 2, f0_hz: 0.01, f1_hz: 1, duration_s: 20}}]", "at least one cycle"},
      {"[{swep: {amplitude_deg: 2}}]", "did you mean 'sweep'"},
  };
  for (const Case& c : cases) {
    const YamlView v = YamlView::Parse(std::string("m: ") + c.yaml, "m.yaml");
    try {
      (void)ParseManoeuvre(v.Get("m").At(0));
      ADD_FAILURE() << "accepted " << c.yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("m.yaml:1:"), std::string::npos) << e.what();
    }
  }
  const YamlView ok = YamlView::Parse("m: [pitch_step, {sweep: {amplitude_deg: 2, f0_hz: 0.1, f1_hz: 1, duration_s: 20}}]", "m.yaml");
  EXPECT_EQ(ParseManoeuvre(ok.Get("m").At(0)).kind, ManoeuvreKind::kPitchStep);
  const ManoeuvreSpec s = ParseManoeuvre(ok.Get("m").At(1));
  EXPECT_EQ(s.kind, ManoeuvreKind::kSweep);
  EXPECT_NEAR(s.amplitude_rad, 2 * M_PI / 180, 1e-15);
  EXPECT_EQ(s.tail_s, 5.0);
}

TEST(ManoeuvreParse, criteria_entries_need_a_requirement) {
  const YamlView v = YamlView::Parse(
      "c:\n  - {name: d, type: doublet_response, return_band_pct: 5}\n  - {name: f, type: frequency_response, points: 4}\n"
      "  - {name: g, type: frequency_response, frequencies_hz: [0.5, -1], peak_db: 3}\n"
      "  - {name: ok, type: frequency_response, frequencies_hz: [0.5, 1], phase_error_deg: 20}\n",
      "c.yaml");
  EXPECT_THROW(ParseCriterion(v.Get("c").At(0)), InputError);
  EXPECT_THROW(ParseCriterion(v.Get("c").At(1)), InputError);
  try {
    ParseCriterion(v.Get("c").At(2));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml:4:"), std::string::npos) << e.what();
  }
  const CriterionPtr ok = ParseCriterion(v.Get("c").At(3));
  EXPECT_EQ(ok->type(), "frequency_response");
  EXPECT_TRUE(ok->judges(ManoeuvreKind::kSweep));
}

// weighted_sensitivity on a loop whose ||W_S S||_inf sits just above sigma_max(D): S = 1 +
// c (a + b) s / ((s + a)(s + b)) peaks at 1 + c at w = sqrt(a b) = 29 rad/s, far from its poles;
// with W_S = 0.998 the true norm is 0.998 (1 + c) = 1.002 > 1: the criterion must fail. This is
// the regime of issue 16's HinfNorm fix (a norm just above sigma_max(D) = 0.998, which would read
// as a pass); this small case the old iteration also got right -- the 13-state QTW N11 it got
// wrong is checked in test_mu_qtw_fidelity. (The criterion had no test before.)
TEST(WeightedSensitivity, ANormJustAboveTheFeedthroughFailsTheCriterion) {
  const double c = 0.004, a = 2.0, b = 420.0, k = 0.998;
  models::ClosedLoop loop;
  StateSpace& g = loop.system;
  g.a.resize(2, 2);
  g.a << 0, 1, -a * b, -(a + b);
  g.b.resize(2, 1);
  g.b << 0, 1;
  g.c.resize(1, 2);
  g.c << 0, c * (a + b);
  g.d = Eigen::MatrixXd::Ones(1, 1);
  g.input_names = {"theta_cmd"};
  g.output_names = {"e_theta"};
  g.Validate();
  StateSpace w;
  w.a = Eigen::MatrixXd::Zero(0, 0);
  w.b = Eigen::MatrixXd::Zero(0, 1);
  w.c = Eigen::MatrixXd::Zero(1, 0);
  w.d = Eigen::MatrixXd::Constant(1, 1, k);
  w.Validate();
  const CriterionPtr crit = MakeWeightedSensitivityCriterion("ws", "", w);
  LoopPoint p;
  p.loop = &loop;
  p.poles = Eigen::EigenSolver<Eigen::MatrixXd>(g.a).eigenvalues();
  p.command_input = "theta_cmd";
  p.error_output = "e_theta";
  const CriterionVerdict v = crit->Evaluate(p);
  EXPECT_FALSE(v.pass);
  EXPECT_NEAR(v.margin, 1.0 - k * (1.0 + c), 1e-6);
}

}  // namespace
}  // namespace clearance
