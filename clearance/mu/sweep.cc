#include "clearance/mu/sweep.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace clearance::mu {

std::vector<double> LogGrid(const SweepOptions& opt) {
  if (!(opt.w_min_rad_s > 0) || !(opt.w_max_rad_s > opt.w_min_rad_s) || opt.points < 2) {
    throw std::invalid_argument("SweepOptions: need 0 < w_min_rad_s < w_max_rad_s and points >= 2");
  }
  std::vector<double> w(static_cast<size_t>(opt.points));
  const double a = std::log(opt.w_min_rad_s), b = std::log(opt.w_max_rad_s);
  for (int i = 0; i < opt.points; ++i) w[static_cast<size_t>(i)] = std::exp(a + (b - a) * i / (opt.points - 1));
  return w;
}

Peak RefinePeaks(const std::function<double(double, double)>& f, const std::vector<double>& grid,
                 const std::vector<double>& values, int max_peaks, int iterations,
                 const std::vector<bool>* candidates, double tolerance_log_w) {
  Peak best;
  const int n = static_cast<int>(grid.size());
  if (n == 0) return best;
  std::vector<int> maxima;
  for (int i = 0; i < n; ++i) {
    const double v = values[static_cast<size_t>(i)];
    const bool left = i == 0 || v >= values[static_cast<size_t>(i - 1)];
    const bool right = i == n - 1 || v >= values[static_cast<size_t>(i + 1)];
    const bool allowed = !candidates || (*candidates)[static_cast<size_t>(i)];
    if (left && right && allowed) maxima.push_back(i);
    if (v > best.value || i == 0) best = {v, grid[static_cast<size_t>(i)]};
  }
  std::sort(maxima.begin(), maxima.end(), [&](int a, int b) { return values[static_cast<size_t>(a)] > values[static_cast<size_t>(b)]; });
  if (static_cast<int>(maxima.size()) > max_peaks) maxima.resize(static_cast<size_t>(max_peaks));
  constexpr double kG = 0.6180339887498949;
  bool first = true;
  for (int i : maxima) {
    // The largest maximum is refined exactly (floor 0); the others only matter where they rise
    // above the best value so far, so f may stop below that floor.
    const double floor = first ? 0.0 : best.value;
    first = false;
    double a = std::log(grid[static_cast<size_t>(std::max(i - 1, 0))]);
    double b = std::log(grid[static_cast<size_t>(std::min(i + 1, n - 1))]);
    if (b <= a) continue;
    // Golden-section search (Kiefer 1953) on log w. A new point is only compared with the
    // retained interior point and, when below it, becomes a bracket end whose value is never used
    // again, so its evaluation may stop below max(floor, retained value): same decisions, less work.
    double c = b - kG * (b - a), d = a + kG * (b - a);
    double fc = f(std::exp(c), floor), fd = f(std::exp(d), std::max(floor, fc));
    for (int it = 0; it < iterations && b - a > tolerance_log_w; ++it) {
      if (fc > fd) {
        b = d; d = c; fd = fc; c = b - kG * (b - a); fc = f(std::exp(c), std::max(floor, fd));
      } else {
        a = c; c = d; fc = fd; d = a + kG * (b - a); fd = f(std::exp(d), std::max(floor, fc));
      }
    }
    if (fc > best.value) best = {fc, std::exp(c)};
    if (fd > best.value) best = {fd, std::exp(d)};
  }
  return best;
}

Peak RefinePeak(const std::function<double(double)>& f, const std::vector<double>& grid,
                const std::vector<double>& values, int max_peaks, int iterations) {
  return RefinePeaks([&](double w, double) { return f(w); }, grid, values, max_peaks, iterations, nullptr);
}

namespace {

// Exact-curve sweep: a warm-started value whose ratio to the Osborne certificate rose by more than
// this factor from the previous frequency is re-checked by a cold optimisation.
constexpr double kStallRatio = 1.05;

// Peak-only grid pass, lazy: every grid value starts as a cheap certified bound (Osborne-balanced
// sigma_max, G = 0); then, repeatedly, the point with the largest value is "polished" (the
// smaller of the cold optimisation and one warm-started from its certificate) and its
// scalings are tried as certificates on the neighbours (one eigenvalue problem each, walking
// outward while they tighten). It stops when the largest value is a polished one. Every stored
// value is a certified bound; an unpolished point's value is <= the reported maximum, and so
// would be its polished value, so the grid maximum is never above that of polishing every point
// with the cold optimisation (the unskipped reference). exact[i] marks polished points.
void PeakOnlyGrid(const MatrixOfFrequency& m, const BlockStructure& s, const SweepOptions& opt,
                  MuSweepResult* r, std::vector<Eigen::VectorXd>* scal, std::vector<bool>* exact) {
  const size_t n = r->w_rad_s.size();
  std::vector<Eigen::MatrixXcd> mw(n);
  r->upper.assign(n, 0.0);
  scal->assign(n, Eigen::VectorXd());
  exact->assign(n, false);
  for (size_t i = 0; i < n; ++i) {
    mw[i] = m(r->w_rad_s[i]);
    const UpperBound c = OsborneUpperBound(mw[i], s);
    r->upper[i] = c.value;
    (*scal)[i] = c.scalings;
  }
  double polished_max = 0.0;  // largest value of a fully polished point so far
  for (;;) {
    const size_t i = static_cast<size_t>(std::max_element(r->upper.begin(), r->upper.end()) - r->upper.begin());
    if ((*exact)[i]) break;
    // Polish: the cold optimisation and a warm one from the current certificate (a polished
    // neighbour's scalings when one reached this point); the optimiser stops on iteration limits
    // of a non-smooth problem, so either can be the looser one: keep the smaller certified bound.
    // Both may stop once certified below polished_max: such a point cannot hold the maximum, so
    // the maximum is still a fully polished value.
    MuOptions o = opt.mu;
    o.stop_below = std::max(o.stop_below, polished_max);
    for (int pass = 0; pass < 2 && !(r->upper[i] < o.stop_below); ++pass) {
      const Eigen::VectorXd start = (*scal)[i];
      const UpperBound ub = pass == 0 ? MuUpperBound(mw[i], s, o) : MuUpperBound(mw[i], s, o, &start);
      if (ub.value < r->upper[i]) {
        r->upper[i] = ub.value;
        (*scal)[i] = ub.scalings;
      }
    }
    (*exact)[i] = true;
    if (!(r->upper[i] < o.stop_below)) polished_max = std::max(polished_max, r->upper[i]);
    for (int dir : {-1, 1}) {
      for (long j = static_cast<long>(i) + dir; j >= 0 && j < static_cast<long>(n); j += dir) {
        const size_t k = static_cast<size_t>(j);
        if ((*exact)[k]) break;
        const double c = UpperBoundAt(mw[k], s, (*scal)[i]);
        if (!(c < r->upper[k])) break;
        r->upper[k] = c;
        (*scal)[k] = (*scal)[i];
      }
    }
  }
  for (size_t i = 0; i < n; ++i) r->skipped += (*exact)[i] ? 0 : 1;
}

}  // namespace

MuSweepResult MuSweep(const MatrixOfFrequency& m, const BlockStructure& s, const SweepOptions& opt) {
  MuSweepResult r;
  r.w_rad_s = LogGrid(opt);
  std::vector<Eigen::VectorXd> scal;
  std::vector<bool> exact;
  if (opt.peak_only) {
    PeakOnlyGrid(m, s, opt, &r, &scal, &exact);
  } else {
    r.upper.reserve(r.w_rad_s.size());
    Eigen::VectorXd warm;
    double prev_ratio = 0.0;  // previous value / its Osborne certificate
    for (double w : r.w_rad_s) {
      const Eigen::MatrixXcd mw = m(w);
      UpperBound ub = MuUpperBound(mw, s, opt.mu, warm.size() ? &warm : nullptr);
      // Stall check: the warm chain can stay in the basin of a kink it has passed (found 1.8x
      // above the cold optimisation after a sharp peak). Relative to the Osborne certificate of
      // the same frequency such a value stands out; then also restart cold, keep the smaller.
      const double osb = OsborneUpperBound(mw, s).value;
      if (warm.size() && osb > 0 && ub.value > kStallRatio * prev_ratio * osb) {
        const UpperBound cold = MuUpperBound(mw, s, opt.mu);
        if (cold.value < ub.value) ub = cold;
      }
      prev_ratio = osb > 0 ? ub.value / osb : 0.0;
      warm = ub.scalings;
      scal.push_back(warm);
      r.upper.push_back(ub.value);
    }
  }
  // Refinement: warm start from the nearest frequency evaluated so far (grid or refinement).
  double last_w = 0.0;
  Eigen::VectorXd last_scal;
  std::vector<std::pair<double, double>> evals;  // (certified warm value, w) of every refinement point
  // (w, certified value, its scalings) of every off-grid evaluation: the peak's certificate.
  std::vector<std::tuple<double, double, Eigen::VectorXd>> certs;
  auto f = [&](double w, double floor) {
    const auto it = std::lower_bound(r.w_rad_s.begin(), r.w_rad_s.end(), w);
    size_t k = std::min<size_t>(static_cast<size_t>(it - r.w_rad_s.begin()), r.w_rad_s.size() - 1);
    if (k > 0 && std::abs(std::log(r.w_rad_s[k - 1] / w)) < std::abs(std::log(r.w_rad_s[k] / w))) --k;
    const bool use_last = last_scal.size() && std::abs(std::log(last_w / w)) < std::abs(std::log(r.w_rad_s[k] / w));
    MuOptions o = opt.mu;
    o.stop_below = floor;
    const UpperBound ub = MuUpperBound(m(w), s, o, use_last ? &last_scal : &scal[k]);
    last_w = w;
    last_scal = ub.scalings;
    evals.emplace_back(ub.value, w);
    certs.emplace_back(w, ub.value, ub.scalings);
    return ub.value;
  };
  r.peak = RefinePeaks(f, r.w_rad_s, r.upper, opt.max_peaks, opt.refine_iterations, opt.peak_only ? &exact : nullptr,
                       opt.refine_tolerance_log_w);
  if (opt.peak_only && !std::binary_search(r.w_rad_s.begin(), r.w_rad_s.end(), r.peak.w_rad_s)) {
    // The refinement's warm-started value is certified but may be loose: also run the cold
    // optimisation there (keep the smaller), and keep the polished grid maximum if larger.
    const UpperBound cold = MuUpperBound(m(r.peak.w_rad_s), s, opt.mu);
    const double peak_w = r.peak.w_rad_s;
    r.peak.value = std::min(r.peak.value, cold.value);
    certs.emplace_back(peak_w, cold.value, cold.scalings);
    const size_t g = static_cast<size_t>(std::max_element(r.upper.begin(), r.upper.end()) - r.upper.begin());
    if (r.upper[g] >= r.peak.value) r.peak = {r.upper[g], r.w_rad_s[g]};
    // Sup certificate over the evaluated frequencies: the cold re-check may lower the peak below
    // another refinement point's (loose, warm) certified value, and mu there, so any lower bound
    // there, may exceed the new peak (random LFT seed 1: 15.7 reported, lower bound 16.3 at
    // 1.024 rad/s). Re-check those points cold, largest warm value first (max of min(warm, cold)),
    // each stopping once certified below the current peak; a point whose warm value is <= the
    // peak has mu <= the peak. Afterwards peak >= mu(w), so >= every lower bound, at every grid
    // and refinement frequency.
    std::sort(evals.begin(), evals.end(), std::greater<>());
    for (const auto& [warm_value, w] : evals) {
      if (!(warm_value > r.peak.value)) break;
      if (w == peak_w) continue;
      MuOptions o = opt.mu;
      o.stop_below = r.peak.value;
      const UpperBound cold_w = MuUpperBound(m(w), s, o);
      const double v = std::min(warm_value, cold_w.value);
      certs.emplace_back(w, cold_w.value, cold_w.scalings);
      ++r.peak_rechecks;
      if (v > r.peak.value) r.peak = {v, w};
    }
  }
  // The peak's certificate: a grid point's scalings, or those of the evaluation that set it.
  const auto g = std::lower_bound(r.w_rad_s.begin(), r.w_rad_s.end(), r.peak.w_rad_s);
  if (g != r.w_rad_s.end() && *g == r.peak.w_rad_s && scal[static_cast<size_t>(g - r.w_rad_s.begin())].size() &&
      r.upper[static_cast<size_t>(g - r.w_rad_s.begin())] == r.peak.value)
    r.peak_scalings = scal[static_cast<size_t>(g - r.w_rad_s.begin())];
  for (const auto& [w, v, sc] : certs)
    if (r.peak_scalings.size() == 0 && w == r.peak.w_rad_s && v == r.peak.value) r.peak_scalings = sc;
  r.scalings = std::move(scal);
  r.polished = opt.peak_only ? exact : std::vector<bool>(r.w_rad_s.size(), true);
  MuOptions o = opt.mu;
  o.compute_lower = opt.lower_at_peak;
  r.at_peak = ComputeMu(m(r.peak.w_rad_s), s, o);
  r.at_peak.upper = std::max(r.at_peak.upper, 0.0);
  return r;
}

}  // namespace clearance::mu
