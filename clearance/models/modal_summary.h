#pragma once
// Minimal longitudinal modal classification used on the hot path (short period / phugoid).
// Natural frequency wn = |lambda|, damping zeta = -Re(lambda) / |lambda| (zeta = 0 at lambda = 0).

#include <complex>
#include <limits>

#include <Eigen/Dense>

namespace clearance::models {

/// Modal data of one closed loop. Plain value type.
struct LongitudinalModes {
  int num_unstable = 0;     ///< poles with Re >= 0
  double max_real = 0.0;    ///< largest real part, 1/s
  double min_zeta = 1.0;    ///< smallest damping ratio over all poles
  bool classical = false;   ///< at least two oscillatory pairs: short period + phugoid identified
  double wn_sp = 0.0;       ///< short-period natural frequency, rad/s (fastest oscillatory pair)
  double zeta_sp = 0.0;     ///< short-period damping
  double wn_ph = 0.0;       ///< phugoid natural frequency, rad/s (slowest oscillatory pair)
  double zeta_ph = 0.0;     ///< phugoid damping
  /// True when every pole has Re < 0.
  bool stable() const { return num_unstable == 0; }
};

/// Classifies poles: oscillatory pairs (Im > 0 representative) sorted by wn; the fastest is the
/// short period, the slowest the phugoid. Real-time safe for fixed-size vectors.
template <typename Derived>
LongitudinalModes ClassifyLongitudinal(const Eigen::MatrixBase<Derived>& poles) {
  LongitudinalModes m;
  m.max_real = -std::numeric_limits<double>::infinity();
  double wn_hi = -1.0, wn_lo = std::numeric_limits<double>::infinity();
  int pairs = 0;
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const std::complex<double> p = poles(i);
    const double wn = std::abs(p);
    const double zeta = wn > 0.0 ? -p.real() / wn : 0.0;
    if (p.real() >= 0.0) ++m.num_unstable;
    if (p.real() > m.max_real) m.max_real = p.real();
    if (zeta < m.min_zeta) m.min_zeta = zeta;
    if (p.imag() > 0.0) {
      ++pairs;
      if (wn > wn_hi) { wn_hi = wn; m.wn_sp = wn; m.zeta_sp = zeta; }
      if (wn < wn_lo) { wn_lo = wn; m.wn_ph = wn; m.zeta_ph = zeta; }
    }
  }
  m.classical = pairs >= 2;
  return m;
}

}  // namespace clearance::models
