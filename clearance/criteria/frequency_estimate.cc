#include "clearance/criteria/frequency_estimate.h"

#include <cmath>
#include <limits>

namespace clearance {

std::vector<std::complex<double>> EstimateFrequencyResponse(const ResponseTrace& trace,
                                                            const std::vector<double>& frequencies_hz) {
  using C = std::complex<double>;
  const std::size_t n = trace.time_s.size();
  std::vector<C> out;
  out.reserve(frequencies_hz.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double f : frequencies_hz) {
    if (n < 2 || trace.command.size() != n || trace.response.size() != n || !(f > 0.0)) {
      out.emplace_back(nan, nan);
      continue;
    }
    const double w = 2.0 * M_PI * f;
    C u_sum(0.0, 0.0), y_sum(0.0, 0.0);
    C e0 = std::polar(1.0, -w * trace.time_s[0]);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double h = trace.time_s[k + 1] - trace.time_s[k];
      const C e1 = std::polar(1.0, -w * trace.time_s[k + 1]);
      u_sum += trace.command[k] * (e0 - e1);                            // x 1/(j w) below
      y_sum += 0.5 * h * (trace.response[k] * e0 + trace.response[k + 1] * e1);
      e0 = e1;
    }
    const C u = u_sum / C(0.0, w);
    out.push_back(y_sum / u);
  }
  return out;
}

std::vector<double> SweepAnalysisFrequencies(double f0_hz, double f1_hz, int points) {
  const double lo = f0_hz + 0.1 * (f1_hz - f0_hz), hi = f1_hz - 0.1 * (f1_hz - f0_hz);
  std::vector<double> f;
  if (points <= 1) return {std::sqrt(lo * hi)};
  for (int i = 0; i < points; ++i) f.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (points - 1)));
  return f;
}

}  // namespace clearance
