// mu upper bound by D and G scalings (Fan, Tits & Doyle 1991, IEEE TAC 36(1)): Osborne start,
// then the generic BFGS (bfgs.h) on a smoothed lambda_max of the scaled LMI matrix.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <vector>

#include "clearance/mu/bfgs.h"
#include "clearance/mu/mu_bounds.h"
#include "clearance/mu/mu_bounds_internal.h"

namespace clearance::mu {
namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using internal::CheckInput;
constexpr cd kJ(0.0, 1.0);

bool FullT(const Block& b) { return b.kind != BlockKind::kComplexFull && b.size > 1; }

// Parameter layout of the upper-bound optimiser: per block either one log-scale y (T = e^y I)
// or a general complex r x r T (2 r^2 reals, repeated scalars); then G for real blocks
// (1 real for r = 1, r^2 reals for a Hermitian r x r block).
struct Layout {
  std::vector<int> offset, d_off, d_cnt, g_off, g_cnt;
  int total = 0;
  explicit Layout(const BlockStructure& s) : offset(s.Offsets()) {
    for (const auto& b : s.blocks) {
      d_off.push_back(total);
      const int c = FullT(b) ? 2 * b.size * b.size : 1;
      d_cnt.push_back(c);
      total += c;
    }
    for (const auto& b : s.blocks) {
      g_off.push_back(total);
      const int c = b.kind == BlockKind::kRealScalar ? b.size * b.size : 0;
      g_cnt.push_back(c);
      total += c;
    }
  }
};

VectorXd InitialParams(const BlockStructure& s, const Layout& l) {
  VectorXd th = VectorXd::Zero(l.total);
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    if (FullT(s.blocks[i])) {
      const int r = s.blocks[i].size;
      for (int a = 0; a < r; ++a) th(l.d_off[i] + 2 * (a * r + a)) = 1.0;  // T = I
    }
  }
  return th;
}

// Osborne-style balancing (Frobenius norm of D M D^-1 minimised blockwise, D = d_i I).
void OsborneStart(const MatrixXcd& m, const BlockStructure& s, const Layout& l, VectorXd* th) {
  const int k = static_cast<int>(s.blocks.size());
  Eigen::MatrixXd a(k, k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      a(i, j) = m.block(l.offset[i], l.offset[j], s.blocks[i].size, s.blocks[j].size).squaredNorm();
    }
  }
  VectorXd d2 = VectorXd::Ones(k);
  for (int sweep = 0; sweep < 20; ++sweep) {
    for (int i = 0; i < k; ++i) {
      double rows = 0.0, cols = 0.0;
      for (int j = 0; j < k; ++j) {
        if (j == i) continue;
        rows += a(i, j) / d2(j);
        cols += a(j, i) * d2(j);
      }
      if (rows > 1e-300 && cols > 1e-300) d2(i) = std::clamp(std::sqrt(cols / rows), 1e-12, 1e12);
    }
  }
  for (int i = 0; i < k; ++i) {
    const double y = 0.5 * std::log(d2(i));
    if (FullT(s.blocks[i])) {
      const int r = s.blocks[i].size;
      for (int q = 0; q < r; ++q) (*th)(l.d_off[i] + 2 * (q * r + q)) = std::exp(y);
    } else {
      (*th)(l.d_off[i]) = y;
    }
  }
}

// Evaluates the (smoothed) largest eigenvalue of
//   H = Mh^* Mh + j (Gh Mh - Mh^* Gh),  Mh = T M T^-1,
// whose square root bounds mu (Fan-Tits-Doyle LMI after the congruence D = T^* T).
// T and Gh are block diagonal, so Mh and Gh Mh are formed block row / column wise in O(n^2 r)
// (r the largest block) instead of dense products; Mh^* Gh = (Gh Mh)^* since Gh is Hermitian.
// Work buffers are members: one objective serves every evaluation of one bound.
class UpperObjective {
 public:
  UpperObjective(const MatrixXcd& m, const BlockStructure& s, const Layout& l)
      : m_(m), s_(s), l_(l), n_(static_cast<int>(m.rows())), es_(n_), blocks_(s.blocks.size()) {}

  // Returns the smoothed value; lambda_max in *exact; gradient in *grad (may be null: then only
  // the eigenvalues are computed).
  double Eval(const VectorXd& th, double t, double* exact, VectorXd* grad) {
    mh_ = m_;
    for (size_t i = 0; i < s_.blocks.size(); ++i) {
      const int r = s_.blocks[i].size, o = l_.offset[i];
      BlockScaling& bs = blocks_[i];
      if (FullT(s_.blocks[i])) {
        bs.t.resize(r, r);
        for (int a = 0; a < r; ++a)
          for (int b = 0; b < r; ++b)
            bs.t(a, b) = cd(th(l_.d_off[i] + 2 * (a * r + b)), th(l_.d_off[i] + 2 * (a * r + b) + 1));
        Eigen::PartialPivLU<MatrixXcd> lu(bs.t);
        if (!(std::abs(lu.determinant()) > 1e-200)) return Inf(exact);
        bs.ti = lu.inverse();
        tmp_.noalias() = bs.t * mh_.middleRows(o, r);
        mh_.middleRows(o, r) = tmp_;
      } else {
        bs.scale = std::exp(std::clamp(th(l_.d_off[i]), -300.0, 300.0));
        mh_.middleRows(o, r) *= bs.scale;
      }
      if (l_.g_cnt[i] > 0) {
        bs.g.resize(r, r);
        int p = l_.g_off[i];
        for (int a = 0; a < r; ++a) bs.g(a, a) = th(p++);
        for (int a = 0; a < r; ++a)
          for (int b = a + 1; b < r; ++b) {
            bs.g(a, b) = cd(th(p), th(p + 1));
            bs.g(b, a) = cd(th(p), -th(p + 1));
            p += 2;
          }
      }
    }
    for (size_t i = 0; i < s_.blocks.size(); ++i) {
      const int r = s_.blocks[i].size, o = l_.offset[i];
      if (FullT(s_.blocks[i])) {
        tmp_.noalias() = mh_.middleCols(o, r) * blocks_[i].ti;
        mh_.middleCols(o, r) = tmp_;
      } else {
        mh_.middleCols(o, r) /= blocks_[i].scale;
      }
    }
    h_.noalias() = mh_.adjoint() * mh_;
    if (has_g_) {
      gm_.setZero(n_, n_);  // Gh Mh, block rows
      for (size_t i = 0; i < s_.blocks.size(); ++i) {
        if (l_.g_cnt[i] == 0) continue;
        const int r = s_.blocks[i].size, o = l_.offset[i];
        gm_.middleRows(o, r).noalias() = blocks_[i].g * mh_.middleRows(o, r);
      }
      h_ += kJ * gm_;
      h_ -= kJ * gm_.adjoint();
    }
    h_ = 0.5 * (h_ + h_.adjoint()).eval();
    es_.compute(h_, grad ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
    const VectorXd& lam = es_.eigenvalues();
    const double lmax = lam(n_ - 1);
    if (exact) *exact = lmax;
    double sum = 0.0;
    w_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      w_(i) = std::exp(t * (lam(i) - lmax));
      sum += w_(i);
    }
    w_ /= sum;
    const double f = lmax + std::log(sum) / t;
    if (!grad) return f;
    grad->setZero(l_.total);
    for (int e = 0; e < n_; ++e) {
      if (w_(e) < 1e-14) continue;
      const double we = w_(e);
      x_ = es_.eigenvectors().col(e);
      z_.noalias() = mh_ * x_;
      gx_.setZero(n_);  // Gh x
      if (has_g_) {
        for (size_t i = 0; i < s_.blocks.size(); ++i) {
          if (l_.g_cnt[i] == 0) continue;
          const int r = s_.blocks[i].size, o = l_.offset[i];
          gx_.segment(o, r).noalias() = blocks_[i].g * x_.segment(o, r);
        }
      }
      r_ = z_ - kJ * gx_;
      sv_.noalias() = mh_.adjoint() * r_;
      for (size_t i = 0; i < s_.blocks.size(); ++i) {
        const int rr = s_.blocks[i].size, o = l_.offset[i];
        if (FullT(s_.blocks[i])) {
          const MatrixXcd c = z_.segment(o, rr) * r_.segment(o, rr).adjoint() -
                              x_.segment(o, rr) * sv_.segment(o, rr).adjoint();
          const MatrixXcd b = blocks_[i].ti * c;
          for (int a = 0; a < rr; ++a)
            for (int q = 0; q < rr; ++q) {
              (*grad)(l_.d_off[i] + 2 * (a * rr + q)) += we * 2.0 * b(q, a).real();
              (*grad)(l_.d_off[i] + 2 * (a * rr + q) + 1) += -we * 2.0 * b(q, a).imag();
            }
        } else {
          double acc = 0.0;
          for (int a = o; a < o + rr; ++a)
            acc += (z_(a) * std::conj(r_(a)) - x_(a) * std::conj(sv_(a))).real();
          (*grad)(l_.d_off[i]) += we * 2.0 * acc;
        }
        if (l_.g_cnt[i] > 0) {
          // dF/dG = Q = j (z x^* - x z^*) restricted to the block.
          int p = l_.g_off[i];
          auto q = [&](int a, int b) { return kJ * (z_(o + a) * std::conj(x_(o + b)) - x_(o + a) * std::conj(z_(o + b))); };
          for (int a = 0; a < rr; ++a) (*grad)(p++) += we * q(a, a).real();
          for (int a = 0; a < rr; ++a)
            for (int b = a + 1; b < rr; ++b) {
              (*grad)(p) += we * 2.0 * q(a, b).real();
              (*grad)(p + 1) += we * 2.0 * q(a, b).imag();
              p += 2;
            }
        }
      }
    }
    return f;
  }

  void set_has_g(bool v) { has_g_ = v; }

 private:
  struct BlockScaling {
    double scale = 1.0;  // T = scale I (scalar T)
    MatrixXcd t, ti, g;  // full T, T^-1, and the block of Gh
  };
  static double Inf(double* exact) {
    if (exact) *exact = std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::infinity();
  }
  const MatrixXcd& m_;
  const BlockStructure& s_;
  const Layout& l_;
  int n_;
  bool has_g_ = false;
  Eigen::SelfAdjointEigenSolver<MatrixXcd> es_;
  std::vector<BlockScaling> blocks_;
  MatrixXcd mh_, h_, gm_, tmp_;
  VectorXcd x_, z_, gx_, r_, sv_;
  VectorXd w_;
};

}  // namespace

double UpperBoundAt(const MatrixXcd& m, const BlockStructure& s, const VectorXd& scalings) {
  CheckInput(m, s);
  const Layout l(s);
  if (scalings.size() != l.total) throw std::invalid_argument("mu: scalings do not match the block structure");
  if (!scalings.allFinite()) return std::numeric_limits<double>::infinity();
  UpperObjective obj(m, s, l);
  obj.set_has_g(s.HasReal());
  double ex = 0.0;
  obj.Eval(scalings, 1.0, &ex, nullptr);
  return std::sqrt(std::max(ex, 0.0));
}

bool ScalingMatrices(const BlockStructure& s, const VectorXd& scalings, MatrixXcd* t, MatrixXcd* t_inv,
                     MatrixXcd* gh) {
  const Layout l(s);
  if (scalings.size() != l.total) throw std::invalid_argument("mu: scalings do not match the block structure");
  if (!scalings.allFinite()) return false;
  const int n = s.Dimension();
  t->setZero(n, n);
  t_inv->setZero(n, n);
  gh->setZero(n, n);
  // The same reading of the parameters as UpperObjective::Eval.
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const int r = s.blocks[i].size, o = l.offset[i];
    if (FullT(s.blocks[i])) {
      MatrixXcd tb(r, r);
      for (int a = 0; a < r; ++a)
        for (int b = 0; b < r; ++b)
          tb(a, b) = cd(scalings(l.d_off[i] + 2 * (a * r + b)), scalings(l.d_off[i] + 2 * (a * r + b) + 1));
      Eigen::PartialPivLU<MatrixXcd> lu(tb);
      if (!(std::abs(lu.determinant()) > 1e-200)) return false;
      t->block(o, o, r, r) = tb;
      t_inv->block(o, o, r, r) = lu.inverse();
    } else {
      const double e = std::exp(std::clamp(scalings(l.d_off[i]), -300.0, 300.0));
      for (int a = 0; a < r; ++a) {
        (*t)(o + a, o + a) = e;
        (*t_inv)(o + a, o + a) = 1.0 / e;
      }
    }
    if (l.g_cnt[i] > 0) {
      int p = l.g_off[i];
      for (int a = 0; a < r; ++a) (*gh)(o + a, o + a) = scalings(p++);
      for (int a = 0; a < r; ++a)
        for (int b = a + 1; b < r; ++b) {
          (*gh)(o + a, o + b) = cd(scalings(p), scalings(p + 1));
          (*gh)(o + b, o + a) = cd(scalings(p), -scalings(p + 1));
          p += 2;
        }
    }
  }
  return true;
}

UpperBound OsborneUpperBound(const MatrixXcd& m, const BlockStructure& s) {
  CheckInput(m, s);
  const Layout l(s);
  UpperBound out;
  out.scalings = InitialParams(s, l);
  if (m.cwiseAbs().maxCoeff() == 0.0) return out;
  OsborneStart(m, s, l, &out.scalings);
  UpperObjective obj(m, s, l);
  double ex = 0.0;
  obj.Eval(out.scalings, 1.0, &ex, nullptr);  // G = 0: sqrt(lambda_max) = sigma_max(D M D^-1)
  out.value = std::sqrt(std::max(ex, 0.0));
  return out;
}

double MuTwoComplexScalars(std::complex<double> a, std::complex<double> b, std::complex<double> c,
                           std::complex<double> e) {
  const double ab = std::abs(b), ac = std::abs(c);
  const double t = std::norm(a) + std::norm(e) + 2.0 * ab * ac;
  const double det = std::norm(a * e - b * c);
  return std::sqrt(0.5 * (t + std::sqrt(std::max(t * t - 4.0 * det, 0.0))));
}

UpperBound MuUpperBound(const MatrixXcd& m, const BlockStructure& s, const MuOptions& opt,
                        const VectorXd* warm) {
  CheckInput(m, s);
  const Layout l(s);
  UpperBound out;
  out.scalings = InitialParams(s, l);
  const double mnorm = m.cwiseAbs().maxCoeff();
  if (mnorm == 0.0) return out;
  const int n = static_cast<int>(m.rows());
  // A single full block: mu = sigma_max.
  if (s.blocks.size() == 1 && s.blocks[0].kind == BlockKind::kComplexFull) {
    out.value = Eigen::JacobiSVD<MatrixXcd>(m).singularValues()(0);
    return out;
  }
  // Two 1x1 complex blocks: mu = min_d sigma_max([a d b; c/d e]) in closed form
  // (sigma^2 roots of s^2 - T s + |det|^2, T minimised at |d b| = |c/d|).
  if (opt.allow_closed_form && n == 2 && s.blocks.size() == 2 && !s.HasReal()) {
    const double ab = std::abs(m(0, 1)), ac = std::abs(m(1, 0));
    out.value = MuTwoComplexScalars(m(0, 0), m(0, 1), m(1, 0), m(1, 1));
    if (ab > 0 && ac > 0) out.scalings(0) = 0.5 * std::log(ac / ab);
    return out;
  }
  VectorXd th = out.scalings;
  const bool warm_ok = warm && warm->size() == l.total && warm->allFinite();
  if (warm_ok) th = *warm;
  else OsborneStart(m, s, l, &th);
  UpperObjective obj(m, s, l);
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_th = th;
  const double stop_sq = opt.stop_below > 0 ? opt.stop_below * opt.stop_below : -1.0;
  BfgsOptions bfgs;
  bfgs.iterations = opt.bfgs_iterations;
  bfgs.tolerance = opt.tolerance;
  bfgs.stop_score = stop_sq;
  bfgs.max_step = 3.0;  // the scalings change by at most a factor e^3 per iteration
  // Stage 1: D only (complex bound); stage 2: D and G when real blocks exist. A warm start
  // (scalings of a neighbouring frequency, G included) skips the D-only pass and the coarsest
  // smoothing; every iterate is a certified bound, so this changes only the effort.
  const int first_stage = warm_ok && s.HasReal() ? 1 : 0;
  static constexpr double kCold[] = {20.0, 200.0, 2000.0, 20000.0};
  static constexpr double kWarm[] = {2000.0, 20000.0};
  for (int stage = first_stage; stage < (s.HasReal() ? 2 : 1); ++stage) {
    obj.set_has_g(stage == 1);
    if (stage == 1) {
      best = std::numeric_limits<double>::infinity();
      th = best_th;
    }
    const double* kb = warm_ok ? kWarm : kCold;
    const int kn = warm_ok ? 2 : 4;
    for (int ki = 0; ki < kn && !(best < stop_sq); ++ki) {
      double ex = 0.0;
      obj.Eval(th, 1.0, &ex, nullptr);
      const double t = kb[ki] / std::max(std::abs(ex), 1e-300);
      const auto smoothed = [&obj, t](const VectorXd& x, double* exact, VectorXd* grad) {
        return obj.Eval(x, t, exact, grad);
      };
      MinimiseBfgs(smoothed, bfgs, &th, &best, &best_th);
      th = best_th;
    }
    if (stage == 0 && !s.HasReal()) break;
  }
  out.value = std::sqrt(std::max(best, 0.0));
  out.scalings = best_th;
  return out;
}

}  // namespace clearance::mu
