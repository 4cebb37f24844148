#include "clearance/prob/modal_spec.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearance::prob {
namespace {

struct Factor {
  double wn;
  double zeta;
};

// Second-order factor s^2 + p s + q of a root pair.
Factor FromPQ(double p, double q) {
  if (q > 0.0) {
    const double wn = std::sqrt(q);
    return {wn, p / (2.0 * wn)};
  }
  return {std::sqrt(std::abs(q)), -1.0};
}

}  // namespace

double FrequencySpread(double w_lo, double w_hi) { return (w_hi - w_lo) / (w_hi + w_lo); }

double Range::Margin(double x) const {
  if (std::isnan(x)) return -std::numeric_limits<double>::infinity();
  const double half = 0.5 * (hi - lo);
  return std::min(x - lo, hi - x) / half;
}

Eigen::Vector4cd Eigenvalues4(const Eigen::Matrix4d& a) {
  Eigen::EigenSolver<Eigen::Matrix4d> es(a, false);
  return es.eigenvalues();
}

TwoModes PairModes(const Eigen::Vector4cd& lambda) {
  // Split into complex (Im > 0 representatives) and real roots.
  std::array<std::complex<double>, 4> cplx{};
  std::array<double, 4> real{};
  int nc = 0;
  int nr = 0;
  for (int i = 0; i < 4; ++i) {
    const std::complex<double> l = lambda[i];
    if (std::abs(l.imag()) > 1e-12 * std::max(1.0, std::abs(l))) {
      if (l.imag() > 0.0) cplx[static_cast<std::size_t>(nc++)] = l;
    } else {
      real[static_cast<std::size_t>(nr++)] = l.real();
    }
  }
  std::array<Factor, 2> f{};
  int nf = 0;
  for (int i = 0; i < nc && nf < 2; ++i) {
    const std::complex<double> l = cplx[static_cast<std::size_t>(i)];
    f[static_cast<std::size_t>(nf++)] = FromPQ(-2.0 * l.real(), std::norm(l));
  }
  for (int i = 1; i < nr; ++i) {  // insertion sort by |r|
    for (int j = i; j > 0 && std::abs(real[static_cast<std::size_t>(j)]) < std::abs(real[static_cast<std::size_t>(j - 1)]); --j) {
      std::swap(real[static_cast<std::size_t>(j)], real[static_cast<std::size_t>(j - 1)]);
    }
  }
  for (int i = 0; i + 1 < nr && nf < 2; i += 2) {
    const double r1 = real[static_cast<std::size_t>(i)];
    const double r2 = real[static_cast<std::size_t>(i + 1)];
    f[static_cast<std::size_t>(nf++)] = FromPQ(-(r1 + r2), r1 * r2);
  }
  if (nf < 2) {  // odd split cannot happen for a real quartic; be defensive
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan};
  }
  if (f[0].wn < f[1].wn) std::swap(f[0], f[1]);
  return {f[0].wn, f[0].zeta, f[1].wn, f[1].zeta};
}

CriterionVerdict EvaluateModes(const ModalSpec& spec, const TwoModes& m) {
  const double margin = std::min(std::min(spec.wn_sp.Margin(m.wn_sp), spec.zeta_sp.Margin(m.zeta_sp)),
                                 std::min(spec.wn_ph.Margin(m.wn_ph), spec.zeta_ph.Margin(m.zeta_ph)));
  return {margin >= 0.0, margin};
}

CriterionVerdict EvaluateModesOverVertices(const ModalSpec& spec, const std::vector<TwoModes>& modes) {
  if (modes.empty()) throw std::invalid_argument("modal spec: no vertices");
  double margin = std::numeric_limits<double>::infinity();
  double sp_lo = margin, sp_hi = -margin, ph_lo = margin, ph_hi = -margin;
  for (const TwoModes& m : modes) {
    margin = std::min(margin, EvaluateModes(spec, m).margin);
    sp_lo = std::min(sp_lo, m.wn_sp);
    sp_hi = std::max(sp_hi, m.wn_sp);
    ph_lo = std::min(ph_lo, m.wn_ph);
    ph_hi = std::max(ph_hi, m.wn_ph);
  }
  const double spread_sp = FrequencySpread(sp_lo, sp_hi);
  const double spread_ph = FrequencySpread(ph_lo, ph_hi);
  margin = std::min(margin, (spec.max_spread_sp - spread_sp) / spec.max_spread_sp);
  margin = std::min(margin, (spec.max_spread_ph - spread_ph) / spec.max_spread_ph);
  if (std::isnan(margin)) margin = -std::numeric_limits<double>::infinity();
  return {margin >= 0.0, margin};
}

ModalVertexCriterion::ModalVertexCriterion(const std::vector<Eigen::MatrixXd>& a,
                                           const std::vector<Eigen::MatrixXd>& b, ModalSpec spec)
    : spec_(spec) {
  if (a.empty() || a.size() != b.size()) {
    throw std::invalid_argument("modal vertex criterion: need one (A, b) pair per vertex, at least one");
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].rows() != 4 || a[i].cols() != 4 || b[i].rows() != 4 || b[i].cols() != 1) {
      throw std::invalid_argument("modal vertex criterion: vertex " + std::to_string(i) +
                                  " must have a 4x4 A and a 4x1 b");
    }
    a_.emplace_back(a[i]);
    b_.emplace_back(b[i]);
  }
}

CriterionVerdict ModalVertexCriterion::operator()(const Eigen::MatrixXd& k) const {
  if (k.size() != 4) throw std::invalid_argument("modal vertex criterion: gain must have 4 entries");
  const Eigen::RowVector4d kk = Eigen::Map<const Eigen::RowVector4d>(k.data());
  double margin = std::numeric_limits<double>::infinity();
  double sp_lo = margin, sp_hi = -margin, ph_lo = margin, ph_hi = -margin;
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const Eigen::Matrix4d acl = a_[i] - b_[i] * kk;
    const TwoModes m = PairModes(Eigenvalues4(acl));
    const CriterionVerdict v = EvaluateModes(spec_, m);
    if (!v.pass) return v;
    margin = std::min(margin, v.margin);
    sp_lo = std::min(sp_lo, m.wn_sp);
    sp_hi = std::max(sp_hi, m.wn_sp);
    ph_lo = std::min(ph_lo, m.wn_ph);
    ph_hi = std::max(ph_hi, m.wn_ph);
  }
  margin = std::min(margin, (spec_.max_spread_sp - FrequencySpread(sp_lo, sp_hi)) / spec_.max_spread_sp);
  margin = std::min(margin, (spec_.max_spread_ph - FrequencySpread(ph_lo, ph_hi)) / spec_.max_spread_ph);
  return {margin >= 0.0, margin};
}

}  // namespace clearance::prob
