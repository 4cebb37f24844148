#include "clearance/mu/sweep.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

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

Peak RefinePeak(const std::function<double(double)>& f, const std::vector<double>& grid,
                const std::vector<double>& values, int max_peaks, int iterations) {
  Peak best;
  const int n = static_cast<int>(grid.size());
  if (n == 0) return best;
  std::vector<int> maxima;
  for (int i = 0; i < n; ++i) {
    const double v = values[static_cast<size_t>(i)];
    const bool left = i == 0 || v >= values[static_cast<size_t>(i - 1)];
    const bool right = i == n - 1 || v >= values[static_cast<size_t>(i + 1)];
    if (left && right) maxima.push_back(i);
    if (v > best.value || i == 0) best = {v, grid[static_cast<size_t>(i)]};
  }
  std::sort(maxima.begin(), maxima.end(), [&](int a, int b) { return values[static_cast<size_t>(a)] > values[static_cast<size_t>(b)]; });
  if (static_cast<int>(maxima.size()) > max_peaks) maxima.resize(static_cast<size_t>(max_peaks));
  constexpr double kG = 0.6180339887498949;
  for (int i : maxima) {
    double a = std::log(grid[static_cast<size_t>(std::max(i - 1, 0))]);
    double b = std::log(grid[static_cast<size_t>(std::min(i + 1, n - 1))]);
    if (b <= a) continue;
    double c = b - kG * (b - a), d = a + kG * (b - a);
    double fc = f(std::exp(c)), fd = f(std::exp(d));
    for (int it = 0; it < iterations; ++it) {
      if (fc > fd) {
        b = d; d = c; fd = fc; c = b - kG * (b - a); fc = f(std::exp(c));
      } else {
        a = c; c = d; fc = fd; d = a + kG * (b - a); fd = f(std::exp(d));
      }
    }
    if (fc > best.value) best = {fc, std::exp(c)};
    if (fd > best.value) best = {fd, std::exp(d)};
  }
  return best;
}

MuSweepResult MuSweep(const MatrixOfFrequency& m, const BlockStructure& s, const SweepOptions& opt) {
  MuSweepResult r;
  r.w_rad_s = LogGrid(opt);
  r.upper.reserve(r.w_rad_s.size());
  Eigen::VectorXd warm;
  std::vector<Eigen::VectorXd> scal;
  MuOptions go = opt.mu;
  double running = 0.0;
  for (double w : r.w_rad_s) {
    if (opt.peak_only) go.stop_below = running;
    const UpperBound ub = MuUpperBound(m(w), s, go, warm.size() ? &warm : nullptr);
    warm = ub.scalings;
    scal.push_back(warm);
    r.upper.push_back(ub.value);
    running = std::max(running, ub.value);
  }
  Eigen::VectorXd pw;
  auto f = [&](double w) {
    // Warm start from the nearest grid point's scalings.
    const auto it = std::lower_bound(r.w_rad_s.begin(), r.w_rad_s.end(), w);
    const size_t k = std::min<size_t>(static_cast<size_t>(it - r.w_rad_s.begin()), r.w_rad_s.size() - 1);
    return MuUpperBound(m(w), s, opt.mu, &scal[k]).value;
  };
  r.peak = RefinePeak(f, r.w_rad_s, r.upper, opt.max_peaks, opt.refine_iterations);
  MuOptions o = opt.mu;
  o.compute_lower = opt.lower_at_peak;
  r.at_peak = ComputeMu(m(r.peak.w_rad_s), s, o);
  r.at_peak.upper = std::max(r.at_peak.upper, 0.0);
  return r;
}

}  // namespace clearance::mu
