#include "clearance/lti/margins.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "clearance/lti/freq_response.h"

namespace clearance {
namespace {

constexpr double kDegPerRad = 57.295779513082320877;  // 180 / pi
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Db(std::complex<double> z) { return 20.0 * std::log10(std::abs(z)); }

// The loop sampled on a log grid with continuous phase (deg).
struct Sweep {
  std::vector<double> w, mag_db, phase_deg;
  std::vector<std::complex<double>> l;
};

Sweep Sample(const FrequencyFunction& f, double w_min, double w_max, int points_per_decade) {
  if (!(w_min > 0.0) || !(w_max > w_min) || !std::isfinite(w_max) || points_per_decade < 2)
    throw std::invalid_argument("margins: need 0 < w_min < w_max (finite) and points_per_decade >= 2");
  const int n = std::max(2, static_cast<int>(std::ceil(std::log10(w_max / w_min) * points_per_decade)) + 1);
  Sweep s;
  s.w = LogSpace(w_min, w_max, n);
  s.l.reserve(s.w.size());
  for (double w : s.w) s.l.push_back(f(w));
  s.mag_db.resize(s.w.size());
  s.phase_deg.resize(s.w.size());
  for (size_t i = 0; i < s.w.size(); ++i) {
    s.mag_db[i] = Db(s.l[i]);
    if (i == 0) {
      // Start in (-270, 90] deg: a phase lag reads as negative (e.g. K/s^2 starts at -180).
      s.phase_deg[0] = std::arg(s.l[0]) * kDegPerRad;
      if (s.phase_deg[0] > 90.0) s.phase_deg[0] -= 360.0;
    } else {
      s.phase_deg[i] = s.phase_deg[i - 1] + std::arg(s.l[i] / s.l[i - 1]) * kDegPerRad;
    }
  }
  return s;
}

// Bisection in log w for a sign change of g on [lo, hi]; g(lo) < 0 != g(hi) < 0.
template <typename G>
double Bisect(const G& g, double lo, double hi) {
  const bool lo_neg = g(lo) < 0.0;
  for (int it = 0; it < 100 && hi / lo - 1.0 > 1e-14; ++it) {
    const double mid = std::sqrt(lo * hi);
    if ((g(mid) < 0.0) == lo_neg) lo = mid; else hi = mid;
  }
  return std::sqrt(lo * hi);
}

// Continuous phase (deg) at w inside grid interval i.
double PhaseAt(const FrequencyFunction& f, const Sweep& s, size_t i, double w) {
  return s.phase_deg[i] + std::arg(f(w) / s.l[i]) * kDegPerRad;
}

// Every w in the grid where the continuous phase crosses `level` (deg), ascending.
std::vector<double> PhaseLevelCrossings(const FrequencyFunction& f, const Sweep& s, double level) {
  std::vector<double> out;
  for (size_t i = 0; i + 1 < s.w.size(); ++i) {
    const double a = s.phase_deg[i] - level, b = s.phase_deg[i + 1] - level;
    if ((a < 0.0) == (b < 0.0)) continue;
    out.push_back(Bisect([&](double w) { return PhaseAt(f, s, i, w) - level; }, s.w[i], s.w[i + 1]));
  }
  return out;
}

double WrapDeg(double x) {  // to (-180, 180]
  x = std::fmod(x, 360.0);
  if (x <= -180.0) x += 360.0;
  if (x > 180.0) x -= 360.0;
  return x;
}

Margins MarginsOf(const FrequencyFunction& f, const Sweep& s) {
  Margins m;
  for (size_t i = 0; i + 1 < s.w.size(); ++i) {
    // Gain crossovers: |L| = 1.
    if ((s.mag_db[i] < 0.0) != (s.mag_db[i + 1] < 0.0)) {
      const double w = Bisect([&](double x) { return Db(f(x)); }, s.w[i], s.w[i + 1]);
      m.gain_crossovers.push_back({w, WrapDeg(PhaseAt(f, s, i, w) + 180.0)});
    }
    // Phase crossovers: phase = -180 + 360 k for every k between the two samples.
    const double lo = std::min(s.phase_deg[i], s.phase_deg[i + 1]);
    const double hi = std::max(s.phase_deg[i], s.phase_deg[i + 1]);
    for (double k = std::floor((lo + 180.0) / 360.0); k <= std::ceil((hi + 180.0) / 360.0); k += 1.0) {
      const double level = -180.0 + 360.0 * k;
      if ((s.phase_deg[i] - level < 0.0) == (s.phase_deg[i + 1] - level < 0.0)) continue;
      const double w = Bisect([&](double x) { return PhaseAt(f, s, i, x) - level; }, s.w[i], s.w[i + 1]);
      m.phase_crossovers.push_back({w, -Db(f(w))});
    }
  }
  auto by_w = [](const Crossover& a, const Crossover& b) { return a.w_rad_s < b.w_rad_s; };
  std::sort(m.gain_crossovers.begin(), m.gain_crossovers.end(), by_w);
  std::sort(m.phase_crossovers.begin(), m.phase_crossovers.end(), by_w);
  for (const Crossover& c : m.phase_crossovers) {
    if (std::isinf(m.gain_margin_db) || std::abs(c.margin) < std::abs(m.gain_margin_db)) {
      m.gain_margin_db = c.margin;
      m.phase_crossover_rad_s = c.w_rad_s;
    }
  }
  for (const Crossover& c : m.gain_crossovers) {
    if (std::isinf(m.phase_margin_deg) || std::abs(c.margin) < std::abs(m.phase_margin_deg)) {
      m.phase_margin_deg = c.margin;
      m.gain_crossover_rad_s = c.w_rad_s;
    }
  }
  return m;
}

PitchBandwidth BandwidthOf(const FrequencyFunction& f, const Sweep& s) {
  PitchBandwidth bw;
  const std::vector<double> w135 = PhaseLevelCrossings(f, s, -135.0);
  const std::vector<double> w180 = PhaseLevelCrossings(f, s, -180.0);
  if (s.phase_deg.front() <= -135.0) {
    bw.phase_bandwidth_rad_s = 0.0;  // no 45 deg phase margin at any frequency of the grid
  } else if (!w135.empty()) {
    bw.phase_bandwidth_rad_s = w135.front();
  }
  if (!w180.empty()) {
    const double w_180 = w180.front();
    bw.w180_rad_s = w_180;
    const double level_db = Db(f(w_180)) + 6.0;
    // Highest frequency below w180 where the gain is still >= |G(j w180)| + 6 dB.
    bw.gain_bandwidth_rad_s = 0.0;
    for (size_t i = s.w.size() - 1; i-- > 0;) {
      if (s.w[i] >= w_180) continue;
      const double hi_w = std::min(s.w[i + 1], w_180);
      const double a = s.mag_db[i] - level_db, b = Db(f(hi_w)) - level_db;
      if (a >= 0.0 && b < 0.0) {
        bw.gain_bandwidth_rad_s = Bisect([&](double x) { return Db(f(x)) - level_db; }, s.w[i], hi_w);
        break;
      }
    }
    const double w2 = 2.0 * w_180;
    if (w2 <= s.w.back()) {
      const size_t i = static_cast<size_t>(std::upper_bound(s.w.begin(), s.w.end(), w2) - s.w.begin()) - 1;
      const double phi2 = PhaseAt(f, s, std::min(i, s.w.size() - 2), w2);
      bw.phase_delay_s = -(phi2 + 180.0) / (kDegPerRad * w2);
    }
  }
  bw.bandwidth_rad_s = std::min(bw.gain_bandwidth_rad_s, bw.phase_bandwidth_rad_s);
  bw.gain_limited = bw.gain_bandwidth_rad_s < bw.phase_bandwidth_rad_s;
  return bw;
}

FrequencyFunction SisoFunction(const StateSpace& g, const char* who) {
  if (g.num_inputs() != 1 || g.num_outputs() != 1)
    throw std::invalid_argument(std::string(who) + ": system must be SISO (1 input, 1 output)");
  auto fr = std::make_shared<FrequencyResponder>(g);
  return [fr](double w) { return fr->EvalEntry({0.0, w}, 0, 0); };
}

// Automatic grid: two decades beyond the nonzero pole magnitudes, widened while the ends of the
// response are not settled (|L| >= 1 or phase still moving at the top; |L| rising at the bottom).
void AutoRange(const StateSpace& g, const FrequencyFunction& f, MarginOptions* o) {
  double lo = 1.0, hi = 1.0;
  if (g.num_states() > 0) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(g.a, false);
    for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
      const double r = std::abs(es.eigenvalues()(i));
      if (r > 1e-9) {
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
    }
  }
  if (o->w_min_rad_s <= 0.0) {
    double w = 0.01 * lo;
    while (w > 1e-8) {
      const std::complex<double> a = f(w), b = f(w / 10.0);
      const bool rising = std::abs(a) < 1.0 && std::abs(b) > 1.01 * std::abs(a);
      const bool turning = std::abs(std::arg(b / a)) * kDegPerRad > 1.0;
      if (!rising && !turning) break;
      w /= 10.0;
    }
    o->w_min_rad_s = w;
  }
  if (o->w_max_rad_s <= 0.0) {
    double w = 100.0 * hi;
    while (w < 1e8) {
      const std::complex<double> a = f(w), b = f(w * 10.0);
      const bool high = std::abs(a) >= 1.0;
      const bool turning = std::abs(std::arg(b / a)) * kDegPerRad > 1.0;
      if (!high && !turning) break;
      w *= 10.0;
    }
    o->w_max_rad_s = w;
  }
}

}  // namespace

Margins ComputeMargins(const FrequencyFunction& loop, const MarginOptions& options) {
  return MarginsOf(loop, Sample(loop, options.w_min_rad_s, options.w_max_rad_s, options.points_per_decade));
}

Margins ComputeMargins(const StateSpace& loop, const MarginOptions& options) {
  const FrequencyFunction f = SisoFunction(loop, "ComputeMargins");
  MarginOptions o = options;
  AutoRange(loop, f, &o);
  return ComputeMargins(f, o);
}

PitchBandwidth ComputePitchBandwidth(const FrequencyFunction& attitude, const MarginOptions& options) {
  return BandwidthOf(attitude,
                     Sample(attitude, options.w_min_rad_s, options.w_max_rad_s, options.points_per_decade));
}

PitchBandwidth ComputePitchBandwidth(const StateSpace& attitude, const MarginOptions& options) {
  const FrequencyFunction f = SisoFunction(attitude, "ComputePitchBandwidth");
  MarginOptions o = options;
  const bool auto_max = options.w_max_rad_s <= 0.0;
  AutoRange(attitude, f, &o);
  PitchBandwidth bw = ComputePitchBandwidth(f, o);
  // Widen the top of the grid until it reaches 2 w180 (or 1e6 rad/s without a w180).
  while (auto_max && o.w_max_rad_s < 1e6 &&
         (std::isnan(bw.w180_rad_s) ? true : 2.0 * bw.w180_rad_s > o.w_max_rad_s)) {
    o.w_max_rad_s = std::isnan(bw.w180_rad_s) ? 10.0 * o.w_max_rad_s : 4.0 * bw.w180_rad_s;
    bw = ComputePitchBandwidth(f, o);
  }
  return bw;
}

}  // namespace clearance
