// mu on a whole band: FTD bound at fixed scalings (Fan, Tits & Doyle 1991) + Weyl/resolvent Lipschitz term.
#include "clearance/mu/band_certificate.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

namespace clearance::mu {
namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

// sigma_max(x) from the smaller Gram matrix (only an upper bound's constant: relative rounding of
// the largest singular value only).
double Norm2(const MatrixXcd& x) {
  if (x.size() == 0) return 0.0;
  const MatrixXcd gram = x.rows() < x.cols() ? MatrixXcd(x * x.adjoint()) : MatrixXcd(x.adjoint() * x);
  const double l = Eigen::SelfAdjointEigenSolver<MatrixXcd>(gram, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  return std::sqrt(std::max(l, 0.0)) * (1.0 + 1e-12);
}

// What one anchor frequency w0 with fixed scalings contributes: beta0^2 = UpperBoundAt(M(jw0))^2,
// sigma = sigma_min(j w0 I - A), and the constants of the Lipschitz term (band_certificate.h):
// beta(w)^2 <= beta0^2 + 2 rho c1 + (rho c2)^2, rho = |w - w0| / (sigma - |w - w0|).
struct Anchor {
  double w = 0.0;
  VectorXd scal;
  double beta = kInf;  // UpperBoundAt at w0 (+inf: scalings singular)
  double sigma = 0.0;
  double c1 = kInf, c2 = kInf;
};

class Certifier {
 public:
  Certifier(const StateSpace& g, const BlockStructure& s, const BandCertificateOptions& opt, double target)
      : g_(g), s_(s), opt_(opt), target_(target), n_(g.num_states()) {}

  // M(j w), its resolvent and sigma_min; beta for the given scalings only (no constants).
  struct Point {
    MatrixXcd m, r0;
    double sigma = 0.0;
  };
  Point Evaluate(double w) const {
    MatrixXcd shifted = -g_.a.cast<cd>();
    shifted.diagonal().array() += cd(0.0, w);
    Point p;
    const Eigen::JacobiSVD<MatrixXcd> svd(shifted);
    p.sigma = n_ ? svd.singularValues()(n_ - 1) : kInf;
    if (n_ && !(p.sigma > 0)) throw std::invalid_argument("CertifyMuOnBand: j w is a pole of M");
    p.r0 = n_ ? Eigen::PartialPivLU<MatrixXcd>(shifted).inverse() : MatrixXcd();
    p.m = g_.c.cast<cd>() * p.r0 * g_.b.cast<cd>() + g_.d.cast<cd>();
    return p;
  }

  // Fills the anchor's constants for its scalings at point p (a->beta = UpperBoundAt there).
  void Finish(const Point& p, Anchor* a) const {
    a->sigma = p.sigma;
    MatrixXcd t, ti, gh;
    if (!std::isfinite(a->beta) || !ScalingMatrices(s_, a->scal, &t, &ti, &gh)) {
      a->beta = a->c1 = a->c2 = kInf;
      return;
    }
    const MatrixXcd pm = t * g_.c.cast<cd>();      // P = T C
    const MatrixXcd q = g_.b.cast<cd>() * ti;      // Q = B T^-1
    const MatrixXcd x = t * p.m * ti - cd(0.0, 1.0) * gh;  // X = Mh0 - j Gh
    const MatrixXcd xp = x.adjoint() * pm;
    const double r0q = Norm2(p.r0 * q), nq = Norm2(q);
    a->c1 = std::min(Norm2(xp) * r0q, Norm2(xp * p.r0) * nq);
    a->c2 = std::min(Norm2(pm) * r0q, Norm2(pm * p.r0) * nq);
  }

  // The bound of the anchor over |w - w0| <= h.
  double Reach(const Anchor& a, double h) const {
    if (!(h > 0)) return a.beta;
    if (!(h < a.sigma) || !std::isfinite(a.beta)) return kInf;
    const double rho = h / (a.sigma - h);
    const double b2 = a.beta * a.beta + 2.0 * rho * a.c1 + rho * rho * a.c2 * a.c2;
    if (std::isnan(b2)) return kInf;  // never let a NaN bound be dropped by a max/min below
    return std::sqrt(std::max(b2, 0.0));
  }

  // Bound over [a.w, b.w], a covering [a.w, x] and b covering [x, b.w], x where they balance.
  double Balanced(const Anchor& a, const Anchor& b) const {
    const double len = b.w - a.w;
    double best = std::min(Reach(b, len), Reach(a, len));
    double lo = a.w, hi = b.w;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * b.w; ++it) {
      const double x = 0.5 * (lo + hi);
      const double fa = Reach(a, x - a.w), fb = Reach(b, b.w - x);
      best = std::min(best, std::max(fa, fb));
      if (fa < fb) lo = x;
      else hi = x;
    }
    return best;
  }

  double Tau() const { return (1.0 + opt_.relative_target) * target_; }

  // An anchor at w with the better of the candidate scalings, re-optimised when too loose.
  Anchor Make(double w, const std::vector<const VectorXd*>& candidates) {
    const Point p = Evaluate(w);
    Anchor best;
    best.w = w;
    std::vector<const VectorXd*> tried;
    for (const VectorXd* c : candidates) {
      if (!c || c->size() == 0) continue;
      bool dup = false;
      for (const VectorXd* t : tried) dup = dup || (t->size() == c->size() && *t == *c);
      if (dup) continue;
      tried.push_back(c);
      const double v = UpperBoundAt(p.m, s_, *c);
      if (best.scal.size() == 0 || v < best.beta) {
        best.scal = *c;
        best.beta = v;
      }
    }
    if (best.scal.size() == 0 || !(best.beta <= (1.0 + 0.5 * opt_.relative_target) * target_)) {
      if (reoptimised_ < opt_.max_reoptimised) {
        MuOptions o = opt_.mu;
        o.stop_below = target_;
        UpperBound ub = MuUpperBound(p.m, s_, o, best.scal.size() ? &best.scal : nullptr);
        // A warm start from a neighbour's scalings can stall in the basin of a kink (MuSweep's
        // stall check): when it does not get below the target, also start cold, keep the smaller.
        if (best.scal.size() && !(ub.value < target_)) {
          const UpperBound cold = MuUpperBound(p.m, s_, o);
          if (cold.value < ub.value) ub = cold;
        }
        ++reoptimised_;
        if (best.scal.size() == 0 || ub.value < best.beta) {
          best.scal = ub.scalings;
          best.beta = UpperBoundAt(p.m, s_, best.scal);
        }
      } else if (best.scal.size() == 0) {
        best.scal = OsborneUpperBound(p.m, s_).scalings;
        best.beta = UpperBoundAt(p.m, s_, best.scal);
      }
    }
    Finish(p, &best);
    // The certificate is at least this anchor's own bound: refining others below it gains nothing.
    if (std::isfinite(best.beta)) target_ = std::max(target_, best.beta);
    if (std::isfinite(best.beta) && best.beta > anchor_peak_) {
      anchor_peak_ = best.beta;
      anchor_peak_w_ = w;
    }
    ++anchors_;
    return best;
  }

  // Max of the bound over [a.w, b.w], bisecting where it exceeds the target.
  double Segment(const Anchor& a, const Anchor& b, int depth) {
    const double v = Balanced(a, b);
    if (v <= Tau() || depth >= opt_.max_depth || anchors_ >= opt_.max_anchors) {
      if (!std::isfinite(v)) ++uncovered_;
      if (v > worst_) {
        worst_ = v;
        worst_w_ = Reach(a, 0.0) >= Reach(b, 0.0) ? a.w : b.w;
      }
      return v;
    }
    const Anchor mid = Make(0.5 * (a.w + b.w), {&a.scal, &b.scal});
    ++splits_;
    return std::max(Segment(a, mid, depth + 1), Segment(mid, b, depth + 1));
  }

  int splits_ = 0, reoptimised_ = 0, uncovered_ = 0, anchors_ = 0;
  double worst_ = 0.0, worst_w_ = 0.0, anchor_peak_ = 0.0, anchor_peak_w_ = 0.0;

 private:
  const StateSpace& g_;
  const BlockStructure& s_;
  const BandCertificateOptions& opt_;
  double target_;
  int n_;
};

}  // namespace

BandCertificate CertifyMuOnBand(const StateSpace& g, const BlockStructure& s, const MuSweepResult& sweep,
                                const BandCertificateOptions& opt) {
  const size_t n = sweep.w_rad_s.size();
  if (n < 2 || sweep.scalings.size() != n) throw std::invalid_argument("CertifyMuOnBand: the sweep has no per-grid scalings");
  const int dim = s.Dimension();
  if (g.num_outputs() != dim || g.num_inputs() != dim || g.d.rows() != dim || g.d.cols() != dim)
    throw std::invalid_argument("CertifyMuOnBand: the system does not match the block structure");
  Certifier c(g, s, opt, std::max(sweep.peak.value, 0.0));
  std::vector<Anchor> anchors;
  anchors.reserve(n + 1);
  for (size_t i = 0; i < n; ++i) {
    const double w = sweep.w_rad_s[i];
    const double pw = sweep.peak.w_rad_s;
    // The refined peak is an anchor too (with its own scalings), between its grid neighbours.
    if (i > 0 && pw > sweep.w_rad_s[i - 1] && pw < w)
      anchors.push_back(c.Make(pw, {&sweep.peak_scalings, &sweep.scalings[i - 1], &sweep.scalings[i]}));
    anchors.push_back(c.Make(w, {&sweep.scalings[i]}));
  }
  BandCertificate out;
  out.intervals = static_cast<int>(n - 1);
  double v = 0.0;
  for (size_t i = 0; i + 1 < anchors.size(); ++i) v = std::max(v, c.Segment(anchors[i], anchors[i + 1], 0));
  out.value = c.uncovered_ > 0 ? kInf : v * (1.0 + opt.rounding_allowance);
  out.w_rad_s = c.worst_w_;
  out.splits = c.splits_;
  out.reoptimised = c.reoptimised_;
  out.uncovered = c.uncovered_;
  out.anchor_peak = c.anchor_peak_;
  out.anchor_peak_w_rad_s = c.anchor_peak_w_;
  return out;
}

}  // namespace clearance::mu
