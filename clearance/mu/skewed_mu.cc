#include "clearance/mu/skewed_mu.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearance::mu {

Eigen::MatrixXcd ScaleBlockRows(const Eigen::MatrixXcd& m, const BlockStructure& s, int j, double alpha) {
  const auto off = s.Offsets();
  Eigen::MatrixXcd r = m;
  r.middleRows(off[static_cast<size_t>(j)], s.blocks[static_cast<size_t>(j)].size) *= alpha;
  return r;
}

SkewedMuResult SkewedMu(const Eigen::MatrixXcd& m, const BlockStructure& s, const std::vector<bool>& free,
                        const MuOptions& opt, bool compute_lower, int bisection_steps) {
  if (free.size() != s.blocks.size()) throw std::invalid_argument("SkewedMu: free must have one entry per block");
  bool any = false;
  for (bool f : free) any = any || f;
  if (!any) throw std::invalid_argument("SkewedMu: no free block");
  const auto off = s.Offsets();
  auto scaled = [&](double k) {
    Eigen::MatrixXcd r = m;
    for (size_t i = 0; i < s.blocks.size(); ++i)
      if (free[i]) r.middleRows(off[i], s.blocks[i].size) *= k;
    return r;
  };
  SkewedMuResult out;
  out.worst_real.assign(s.blocks.size(), 0.0);
  MuOptions uo = opt;
  const double inf = std::numeric_limits<double>::infinity();
  // Upper bound on nu: largest k certified non-singular.
  if (MuUpperBound(scaled(0.0), s, uo).value >= 1.0) {
    out.upper = inf;
  } else {
    double lo = 0.0, hi = 1.0;
    int guard = 0;
    while (MuUpperBound(scaled(hi), s, uo).value < 1.0 && guard++ < 60) {
      lo = hi;
      hi *= 2.0;
    }
    if (guard >= 60) {
      out.upper = 0.0;  // no singular Delta for any k up to 2^60
    } else {
      for (int it = 0; it < bisection_steps; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (MuUpperBound(scaled(mid), s, uo).value < 1.0) lo = mid; else hi = mid;
      }
      out.upper = lo > 0 ? 1.0 / lo : inf;
    }
  }
  if (!compute_lower) return out;
  // Lower bound on nu: smallest k at which a singular Delta (norm <= 1) of the scaled M exists.
  auto singular_at = [&](double k, LowerBound* lb) {
    const Eigen::MatrixXcd mk = scaled(k);
    const UpperBound ub = MuUpperBound(mk, s, uo);
    *lb = MuLowerBound(mk, s, uo, &ub);
    return lb->value >= 1.0;
  };
  LowerBound lb;
  const double k_start = std::isfinite(out.upper) && out.upper > 0 ? 1.0 / out.upper : 1.0;
  double hi = k_start, lo = 0.0;
  int guard = 0;
  while (!singular_at(hi, &lb) && guard++ < 40) {
    lo = hi;
    hi *= 1.5;
  }
  if (guard >= 40) return out;
  LowerBound best = lb;
  for (int it = 0; it < bisection_steps / 2; ++it) {
    const double mid = 0.5 * (lo + hi);
    LowerBound t;
    if (singular_at(mid, &t)) {
      hi = mid;
      best = t;
    } else {
      lo = mid;
    }
  }
  // Delta of the scaled problem (norm 1/value <= 1) -> physical Delta: free blocks times k.
  Eigen::MatrixXcd d = best.worst_delta;
  for (size_t i = 0; i < s.blocks.size(); ++i)
    if (free[i]) d.block(off[i], off[i], s.blocks[i].size, s.blocks[i].size) *= hi;
  out.worst_delta = d;
  out.lower = 1.0 / hi;
  for (size_t i = 0; i < s.blocks.size(); ++i)
    if (s.blocks[i].kind == BlockKind::kRealScalar) out.worst_real[i] = d(off[i], off[i]).real();
  return out;
}

std::vector<double> MuSensitivities(const MatrixOfFrequency& m, const BlockStructure& s, double eps,
                                    const SweepOptions& opt) {
  SweepOptions o = opt;
  o.lower_at_peak = false;
  o.peak_only = true;  // only the peaks are used
  const double base = MuSweep(m, s, o).peak.value;
  std::vector<double> sens;
  for (size_t j = 0; j < s.blocks.size(); ++j) {
    auto mj = [&](double w) { return ScaleBlockRows(m(w), s, static_cast<int>(j), 1.0 + eps); };
    const double pj = MuSweep(mj, s, o).peak.value;
    sens.push_back(std::abs(pj - base) / eps);
  }
  return sens;
}

}  // namespace clearance::mu
