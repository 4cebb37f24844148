#include "clearance/prob/mh1000_workflow.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "clearance/lti/margins.h"

namespace clearance::prob {
namespace {

// theta / (-v) of the closed loop (A - b k, b) as N(s) / D(s), both from the Leverrier-Faddeev
// recursion on the 4x4 closed-loop matrix (descending powers; D monic, degree 4; N degree 3).
struct PitchTransfer {
  double d[5];
  double n[4];
  std::complex<double> operator()(double w) const {
    const std::complex<double> s(0.0, w);
    std::complex<double> num = n[0];
    for (int i = 1; i < 4; ++i) num = num * s + n[i];
    std::complex<double> den = d[0];
    for (int i = 1; i < 5; ++i) den = den * s + d[i];
    return num / den;
  }
};

PitchTransfer MakePitchTransfer(const Eigen::Matrix4d& acl, const Eigen::Vector4d& b) {
  PitchTransfer t{};
  t.d[0] = 1.0;
  Eigen::Matrix4d nk = Eigen::Matrix4d::Identity();
  for (int k = 1; k <= 4; ++k) {
    t.n[k - 1] = (nk * b)(3);  // C = e_theta^T
    const Eigen::Matrix4d an = acl * nk;
    t.d[k] = -an.trace() / k;
    nk = an + t.d[k] * Eigen::Matrix4d::Identity();
  }
  // Orient so that a positive command gives a positive steady attitude (theta / (-v) for the
  // MH1000's trailing-edge-down-positive elevon).
  const double dc = t.d[4] != 0.0 ? t.n[3] / t.d[4] : t.n[3];
  if (dc < 0.0) {
    for (double& c : t.n) c = -c;
  }
  return t;
}

CriterionVerdict PerformanceVerdict(const PitchPerformanceSpec& perf, const Mh1000ClosedLoop& cl) {
  const double bw_margin = perf.bandwidth_rad_s.Margin(cl.bandwidth_rad_s);
  const double tau_margin = (perf.max_phase_delay_s - cl.phase_delay_s) / (0.5 * perf.max_phase_delay_s);
  double m = std::min(bw_margin, tau_margin);
  if (std::isnan(m)) m = -std::numeric_limits<double>::infinity();
  return {m >= 0.0, m};
}

Mh1000ClosedLoop Evaluate(const models::Mh1000Model& model, const Eigen::RowVector4d& k, const double* pi,
                          const PitchPerformanceSpec& perf, bool performance) {
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  model.Matrices(pi, &a, &b);
  const Eigen::Matrix4d acl = a - b * k;
  Mh1000ClosedLoop cl;
  cl.modes = PairModes(Eigenvalues4(acl));
  if (performance) {
    const PitchTransfer t = MakePitchTransfer(acl, b);
    MarginOptions o;
    o.w_min_rad_s = perf.w_min_rad_s;
    o.w_max_rad_s = perf.w_max_rad_s;
    o.points_per_decade = perf.points_per_decade;
    const PitchBandwidth bw = ComputePitchBandwidth(FrequencyFunction([&t](double w) { return t(w); }), o);
    cl.bandwidth_rad_s = bw.bandwidth_rad_s;
    // Without a -180 deg crossing (no delay, no actuator lag in this model) tau_p is 0.
    cl.phase_delay_s = std::isnan(bw.phase_delay_s) ? 0.0 : bw.phase_delay_s;
  }
  return cl;
}

void CheckSize(const models::Mh1000Model& model, Eigen::Index n) {
  if (n != static_cast<Eigen::Index>(model.parameters().size())) {
    throw std::invalid_argument("mh1000: parameter vector must have " + std::to_string(model.parameters().size()) +
                                " entries");
  }
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<std::string> Mh1000CriterionNames() { return {"S_RSRA", "S_RPRA"}; }

Mh1000ClosedLoop EvaluateMh1000(const models::Mh1000Model& model, const Eigen::RowVector4d& k,
                                const Eigen::VectorXd& pi, const PitchPerformanceSpec& perf) {
  CheckSize(model, pi.size());
  return Evaluate(model, k, pi.data(), perf, true);
}

EvaluatorFactory Mh1000Evaluator(const models::Mh1000Model& model, const Eigen::RowVector4d& k,
                                 const ModalSpec& modal, const PitchPerformanceSpec& perf, bool performance) {
  const models::Mh1000Model* m = &model;
  return [m, k, modal, perf, performance]() -> SampleEvaluator {
    return [m, k, modal, perf, performance](const Eigen::VectorXd& pi, std::vector<CriterionVerdict>& out) {
      CheckSize(*m, pi.size());
      const Mh1000ClosedLoop cl = Evaluate(*m, k, pi.data(), perf, performance);
      out[0] = EvaluateModes(modal, cl.modes);
      out[1] = performance ? PerformanceVerdict(perf, cl) : CriterionVerdict{true, 1.0};
    };
  };
}

ParameterSpace ParameterSpaceFromModel(const models::AircraftModel& model) {
  std::vector<UncertainParameter> params;
  for (const models::ParameterInfo& p : model.parameters()) {
    UncertainParameter u;
    u.name = p.name;
    switch (p.distribution) {
      case models::Distribution::kUniform:
        u.distribution = Distribution::Uniform(p.lo, p.hi, p.nominal);
        break;
      case models::Distribution::kGaussian:
        u.distribution = Distribution::Gaussian(p.mean, p.sigma);
        break;
      case models::Distribution::kFixed:
        u.distribution = Distribution::Fixed(p.nominal);
        break;
    }
    params.push_back(u);
  }
  return ParameterSpace(std::move(params));
}

GainBox Mh1000DefaultGainBox(const models::Mh1000Data& data) {
  if (data.gains.empty()) throw std::invalid_argument("mh1000: no Table 4 gains to build a gain box from");
  Eigen::RowVector4d lo = Eigen::RowVector4d::Constant(std::numeric_limits<double>::infinity());
  Eigen::RowVector4d hi = -lo;
  for (const auto& g : data.gains) {
    lo = lo.cwiseMin(g.second);
    hi = hi.cwiseMax(g.second);
  }
  const Eigen::RowVector4d width = hi - lo;
  GainBox box;
  box.lo = lo - width;
  box.hi = hi + width;
  return box;
}

Mh1000WorkflowResult RunMh1000Workflow(const models::Mh1000Model& model, const Mh1000WorkflowOptions& options) {
  Mh1000WorkflowResult result;
  const ParameterSpace space = ParameterSpaceFromModel(model);
  const Eigen::VectorXd nominal = space.Nominal();

  // Critical vertices (Eqs. 12-15) and their matrices.
  std::vector<int> critical;
  for (const std::string& name : options.critical) critical.push_back(model.ParameterIndex(name));
  std::vector<Eigen::MatrixXd> va, vb;
  for (const Eigen::VectorXd& p : CriticalVertices(space, critical)) {
    Eigen::Matrix4d a;
    Eigen::Vector4d b;
    model.Matrices(p.data(), &a, &b);
    va.emplace_back(a);
    vb.emplace_back(b);
  }
  const ModalVertexCriterion s_rgs(va, vb, options.modal);

  // Algorithm 1: RGS.
  const GainBox box = options.gain_box.lo.size() > 0 ? options.gain_box : Mh1000DefaultGainBox(model.data());
  RgsOptions rgs = options.rgs;
  rgs.seed = options.seed;
  rgs.jobs = options.jobs;
  auto t0 = std::chrono::steady_clock::now();
  result.rgs = RunRgs(box, rgs, GainCriterion(s_rgs));
  result.seconds_rgs = Seconds(t0);

  // Algorithm 2: PP on the nominal model.
  Eigen::Matrix4d a0;
  Eigen::Vector4d b0;
  model.Matrices(nominal.data(), &a0, &b0);
  result.k_pp = PlacePoles(a0, b0, PolesFromModes(options.pp_targets));

  // Candidates: the best RGS successes by margin, PP, and the paper's Table 4.
  std::vector<RgsSuccess> best = result.rgs.successes;
  std::stable_sort(best.begin(), best.end(), [](const RgsSuccess& x, const RgsSuccess& y) { return x.margin > y.margin; });
  if (static_cast<int>(best.size()) > options.max_rgs_candidates) best.resize(static_cast<std::size_t>(std::max(0, options.max_rgs_candidates)));
  std::vector<Mh1000Candidate> cands;
  for (std::size_t i = 0; i < best.size(); ++i) {
    Mh1000Candidate c;
    c.name = "RGS" + std::to_string(i + 1);
    c.origin = "rgs";
    c.gain = Eigen::Map<const Eigen::RowVector4d>(best[i].gain.data());
    cands.push_back(c);
  }
  {
    Mh1000Candidate c;
    c.name = "PP";
    c.origin = "pp";
    c.gain = result.k_pp;
    cands.push_back(c);
  }
  if (options.include_table4) {
    for (const char* name : {"K1", "K2", "K3", "K4", "K5", "KPP"}) {
      const auto it = model.data().gains.find(name);
      if (it == model.data().gains.end()) continue;
      Mh1000Candidate c;
      c.name = std::string("paper_") + name;
      c.origin = "table4";
      c.gain = it->second;
      cands.push_back(c);
    }
  }

  // Algorithms 3 and 4 at rho = 1 (all 16 parameters), then the degradation curves.
  RsraOptions ro;
  ro.samples = options.samples;
  ro.seed = options.seed;
  ro.jobs = options.jobs;
  ro.keep_worst = options.keep_worst;
  ro.confidence = options.confidence;
  ro.criteria = Mh1000CriterionNames();
  DegradationOptions deg;
  deg.rhos = options.rhos;
  for (int i = 0; i < space.size(); ++i) (i < options.amplified_count ? deg.amplified : deg.frozen).push_back(i);
  deg.rsra = ro;
  t0 = std::chrono::steady_clock::now();
  for (Mh1000Candidate& c : cands) {
    c.nominal = Evaluate(model, c.gain, nominal.data(), options.performance, true);
    c.s_rgs = s_rgs(Eigen::MatrixXd(c.gain));
    const EvaluatorFactory f = Mh1000Evaluator(model, c.gain, options.modal, options.performance);
    c.full = RunRsra(space, ro, f);
    c.curve = ComputeDegradation(space, deg, f);
    result.evaluations += c.full.num_samples * static_cast<std::int64_t>(1 + c.curve.points.size());
  }
  result.seconds_analysis = Seconds(t0);

  // Eqs. 23-25.
  auto inputs = [&](const Mh1000Candidate& c) {
    CandidateProbabilities p;
    p.name = c.name;
    p.p_stability = c.full.criteria[0].probability;
    p.p_performance = c.full.criteria[1].probability;
    p.p_stability_rho1 = c.curve.ProbabilityAt(0, options.weights.rho1);
    p.p_stability_rho2 = c.curve.ProbabilityAt(0, options.weights.rho2);
    p.p_performance_rho1 = c.curve.ProbabilityAt(1, options.weights.rho1);
    p.p_performance_rho2 = c.curve.ProbabilityAt(1, options.weights.rho2);
    p.min_dp = 1.0 / static_cast<double>(c.full.num_samples);
    return p;
  };
  std::vector<CandidateProbabilities> all, table4;
  for (const Mh1000Candidate& c : cands) {
    all.push_back(inputs(c));
    if (c.origin == "table4" && c.name != "paper_KPP") table4.push_back(inputs(c));
  }
  result.selection = SelectBestGain(all, options.weights);
  if (!table4.empty()) result.selection_table4 = SelectBestGain(table4, options.weights);
  result.candidates = std::move(cands);
  return result;
}

}  // namespace clearance::prob
