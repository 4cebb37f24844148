#include "clearance/mu/mu_bounds.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>

namespace clearance::mu {
namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
constexpr cd kJ(0.0, 1.0);

void CheckInput(const MatrixXcd& m, const BlockStructure& s) {
  const int n = s.Dimension();
  if (m.rows() != n || m.cols() != n) {
    throw std::invalid_argument("mu: M must be " + std::to_string(n) + "x" + std::to_string(n) +
                                " for this block structure, got " + std::to_string(m.rows()) +
                                "x" + std::to_string(m.cols()));
  }
  if (!m.allFinite()) throw std::invalid_argument("mu: M has non-finite entries");
}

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

// BFGS with Armijo backtracking on the smoothed objective; tracks the best exact lambda_max.
void Bfgs(UpperObjective& obj, double t, int iters, double tol, double stop_sq, VectorXd* th, double* best_exact,
          VectorXd* best_th) {
  const int p = static_cast<int>(th->size());
  VectorXd g(p), gn(p), hy(p);
  double ex = 0.0;
  double f = obj.Eval(*th, t, &ex, &g);
  if (ex < *best_exact) {
    *best_exact = ex;
    *best_th = *th;
  }
  Eigen::MatrixXd hinv = Eigen::MatrixXd::Identity(p, p);
  const double scale0 = std::max(std::abs(f), 1e-300);
  for (int k = 0; k < iters; ++k) {
    if (g.norm() <= tol * scale0 || *best_exact < stop_sq) break;
    VectorXd dir = -hinv * g;
    if (dir.dot(g) >= 0) {
      hinv.setIdentity();
      dir = -g;
    }
    // Limit the step so the scalings change by at most a factor e^3 per iteration.
    const double dn = dir.lpNorm<Eigen::Infinity>();
    double step = dn > 3.0 ? 3.0 / dn : 1.0;
    VectorXd tn;
    double fn = 0.0, exn = 0.0;
    bool ok = false;
    for (int ls = 0; ls < 30; ++ls) {
      tn = *th + step * dir;
      fn = obj.Eval(tn, t, &exn, &gn);
      if (std::isfinite(fn) && fn <= f + 1e-4 * step * g.dot(dir)) {
        ok = true;
        break;
      }
      step *= 0.5;
    }
    if (!ok) break;
    if (exn < *best_exact) {
      *best_exact = exn;
      *best_th = tn;
    }
    const VectorXd sv = tn - *th, y = gn - g;
    const double sy = sv.dot(y);
    if (sy > 1e-16 * sv.norm() * y.norm()) {
      // BFGS inverse update (Nocedal & Wright, Numerical Optimization, eq. 6.17) expanded as a
      // rank-2 correction, O(p^2): H+ = H - rho (s (Hy)^T + (Hy) s^T) + (rho + rho^2 y^T H y) s s^T.
      const double rho = 1.0 / sy;
      hy.noalias() = hinv * y;
      const double c = rho + rho * rho * y.dot(hy);
      hinv.noalias() -= rho * (sv * hy.transpose() + hy * sv.transpose());
      hinv.noalias() += c * (sv * sv.transpose());
    }
    const double df = f - fn;
    *th = tn;
    f = fn;
    g = gn;
    if (df <= 1e-13 * std::max(std::abs(f), 1e-300)) break;
  }
}

double SpectralRadius(const MatrixXcd& a) {
  if (a.size() == 0) return 0.0;
  Eigen::ComplexEigenSolver<MatrixXcd> es(a, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

// ---- lower bound helpers ----

MatrixXcd DeltaFromVectors(const VectorXcd& a, const VectorXcd& w, const BlockStructure& s) {
  const int n = static_cast<int>(a.size());
  MatrixXcd d = MatrixXcd::Zero(n, n);
  const auto off = s.Offsets();
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const int o = off[i], r = s.blocks[i].size;
    const VectorXcd ai = a.segment(o, r), wi = w.segment(o, r);
    if (s.blocks[i].kind == BlockKind::kComplexFull) {
      const double na = ai.norm(), nw = wi.norm();
      if (na > 1e-300 && nw > 1e-300) d.block(o, o, r, r) = wi * ai.adjoint() / (na * nw);
    } else {
      const cd aw = ai.dot(wi);  // a^* w
      const cd ph = std::abs(aw) > 1e-300 ? aw / std::abs(aw) : cd(1.0, 0.0);
      for (int q = 0; q < r; ++q) d(o + q, o + q) = ph;
    }
  }
  return d;
}

void PushVectors(const VectorXcd& a, const VectorXcd& w, const BlockStructure& s, VectorXcd* z,
                 VectorXcd* b, bool make_z) {
  const auto off = s.Offsets();
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const int o = off[i], r = s.blocks[i].size;
    const VectorXcd ai = a.segment(o, r), wi = w.segment(o, r);
    if (s.blocks[i].kind == BlockKind::kComplexFull) {
      const double na = std::max(ai.norm(), 1e-300), nw = std::max(wi.norm(), 1e-300);
      if (make_z) z->segment(o, r) = (nw / na) * ai;
      else b->segment(o, r) = (na / nw) * wi;
    } else {
      const cd wa = wi.dot(ai);  // w^* a
      const cd ph = std::abs(wa) > 1e-300 ? wa / std::abs(wa) : cd(1.0, 0.0);
      if (make_z) z->segment(o, r) = ph * wi;
      else b->segment(o, r) = std::conj(ph) * ai;
    }
  }
}

// Complex power iteration (Packard & Doyle 1993, sec. 9); real blocks are treated as complex
// scalars here. Returns the best Delta found (unit blockwise norm).
MatrixXcd PowerIteration(const MatrixXcd& m, const BlockStructure& s, VectorXcd b, VectorXcd w,
                         int iters, double* best_rho) {
  const BlockStructure sc = [&] {
    BlockStructure c = s;
    for (auto& bl : c.blocks)
      if (bl.kind == BlockKind::kRealScalar) bl.kind = BlockKind::kComplexScalar;
    return c;
  }();
  const int n = static_cast<int>(m.rows());
  VectorXcd a(n), z(n);
  MatrixXcd best = MatrixXcd::Identity(n, n);
  *best_rho = -1.0;
  double prev = -1.0;
  for (int k = 0; k < iters; ++k) {
    a = m * b;
    if (a.norm() < 1e-300) break;
    a.normalize();
    PushVectors(a, w, sc, &z, &b, true);
    w = m.adjoint() * z;
    if (w.norm() < 1e-300) break;
    w.normalize();
    PushVectors(a, w, sc, &z, &b, false);
    if (k % 5 == 4 || k == iters - 1) {
      const MatrixXcd d = DeltaFromVectors(a, w, sc);
      const double rho = SpectralRadius(m * d);
      if (rho > *best_rho) {
        *best_rho = rho;
        best = d;
      }
      if (std::abs(rho - prev) <= 1e-12 * std::max(rho, 1e-300)) break;
      prev = rho;
    }
  }
  return best;
}

double MaxRealEig(const MatrixXcd& a, bool allow_rotation, cd* lambda) {
  Eigen::ComplexEigenSolver<MatrixXcd> es(a, false);
  double best = 0.0;
  *lambda = cd(0.0, 0.0);
  for (int i = 0; i < es.eigenvalues().size(); ++i) {
    const cd l = es.eigenvalues()(i);
    const double r = std::abs(l);
    if (!allow_rotation && std::abs(l.imag()) > 1e-9 * std::max(1.0, r)) continue;
    if (r > best) {
      best = r;
      *lambda = l;
    }
  }
  return best;
}

// Real search: Delta(tau, u) = tau * diag(d) with the size-1 real block i replaced by u.
// det(I - M Delta) = p(tau) + u q(tau). Returns the smallest tau in [lo, hi] at which a real
// u with |u| <= tau makes it singular (inf when none), and that u.
double LineScan(const MatrixXcd& m, const std::vector<MatrixXcd>& parts, int i, int offset_i,
                bool real_mode, double lo, double hi, double* u_out) {
  const int n = static_cast<int>(m.rows());
  MatrixXcd rest = MatrixXcd::Zero(n, n);
  for (size_t l = 0; l < parts.size(); ++l)
    if (static_cast<int>(l) != i) rest += parts[l];
  const MatrixXcd mr = m * rest;
  const MatrixXcd me = m.col(offset_i) * Eigen::RowVectorXcd::Unit(n, offset_i);  // M E_i
  const MatrixXcd id = MatrixXcd::Identity(n, n);
  auto eval = [&](double tau, cd* u) {
    const cd p = (id - tau * mr).partialPivLu().determinant();
    const cd q = (id - tau * mr - me).partialPivLu().determinant() - p;
    *u = std::abs(q) > 1e-300 ? -p / q : cd(std::numeric_limits<double>::infinity(), 0.0);
    if (real_mode) return tau - std::abs(u->real());
    return (p * std::conj(q)).imag();
  };
  const int kGrid = 48;
  cd u0;
  double t0 = lo, f0 = eval(t0, &u0);
  if (real_mode && f0 >= 0 && std::isfinite(u0.real())) {
    *u_out = u0.real();
    return t0;
  }
  for (int k = 1; k <= kGrid; ++k) {
    const double t1 = lo * std::pow(hi / lo, static_cast<double>(k) / kGrid);
    cd u1;
    const double f1 = eval(t1, &u1);
    if ((f0 <= 0) != (f1 <= 0)) {
      double a = t0, b = t1, fa = f0;
      cd ub = u1;
      for (int it = 0; it < 40; ++it) {
        const double c = 0.5 * (a + b);
        cd uc;
        const double fc = eval(c, &uc);
        if ((fa <= 0) == (fc <= 0)) {
          a = c;
          fa = fc;
        } else {
          b = c;
          ub = uc;
        }
      }
      cd uf;
      eval(b, &uf);
      const double u = uf.real();
      const bool real_u = real_mode || std::abs(uf.imag()) <= 1e-6 * std::max(1.0, std::abs(u));
      if (real_u && std::isfinite(u) && std::abs(u) <= b * (1.0 + 1e-9)) {
        *u_out = u;
        return b;
      }
    }
    t0 = t1;
    f0 = f1;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double StructuredNorm(const MatrixXcd& delta, const BlockStructure& s) {
  const auto off = s.Offsets();
  double nrm = 0.0;
  for (size_t i = 0; i < s.blocks.size(); ++i) {
    const int o = off[i], r = s.blocks[i].size;
    Eigen::JacobiSVD<MatrixXcd> svd(delta.block(o, o, r, r));
    nrm = std::max(nrm, svd.singularValues()(0));
  }
  return nrm;
}

double CertifiedLowerBound(const MatrixXcd& m, const BlockStructure& s, const MatrixXcd& delta) {
  const double nd = StructuredNorm(delta, s);
  if (!(nd > 0)) return 0.0;
  cd lam;
  return MaxRealEig(m * delta, !s.HasReal(), &lam) / nd;
}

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
    const double t = std::norm(m(0, 0)) + std::norm(m(1, 1)) + 2.0 * ab * ac;
    const double det = std::norm(m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0));
    out.value = std::sqrt(0.5 * (t + std::sqrt(std::max(t * t - 4.0 * det, 0.0))));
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
      Bfgs(obj, t, opt.bfgs_iterations, opt.tolerance, stop_sq, &th, &best, &best_th);
      th = best_th;
    }
    if (stage == 0 && !s.HasReal()) break;
  }
  out.value = std::sqrt(std::max(best, 0.0));
  out.scalings = best_th;
  return out;
}

LowerBound MuLowerBound(const MatrixXcd& m, const BlockStructure& s, const MuOptions& opt,
                        const UpperBound* hint) {
  CheckInput(m, s);
  const int n = static_cast<int>(m.rows());
  LowerBound out;
  out.worst_real.assign(s.blocks.size(), 0.0);
  if (m.cwiseAbs().maxCoeff() == 0.0) return out;
  const auto off = s.Offsets();
  std::mt19937 rng(opt.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  auto randv = [&] {
    VectorXcd v(n);
    for (int i = 0; i < n; ++i) v(i) = cd(nd(rng), nd(rng));
    return v.normalized().eval();
  };
  // Starts: dominant singular vectors of M, then random vectors.
  Eigen::JacobiSVD<MatrixXcd> svd(m, Eigen::ComputeThinU | Eigen::ComputeThinV);
  std::vector<std::pair<VectorXcd, VectorXcd>> starts = {{svd.matrixV().col(0), svd.matrixU().col(0)}};
  for (int k = 0; k < opt.lower_bound_starts; ++k) starts.push_back({randv(), randv()});
  double best_rho = 0.0;
  MatrixXcd best_d = MatrixXcd::Zero(n, n);
  for (const auto& st : starts) {
    double rho = 0.0;
    const MatrixXcd d = PowerIteration(m, s, st.first, st.second, opt.power_iterations, &rho);
    if (rho > best_rho) {
      best_rho = rho;
      best_d = d;
    }
  }
  auto finish = [&](const MatrixXcd& delta_singular) {
    out.worst_delta = delta_singular;
    const double nrm = StructuredNorm(delta_singular, s);
    out.value = nrm > 0 ? 1.0 / nrm : 0.0;
    for (size_t i = 0; i < s.blocks.size(); ++i)
      if (s.blocks[i].kind == BlockKind::kRealScalar) out.worst_real[i] = delta_singular(off[i], off[i]).real();
  };
  if (!s.HasReal()) {
    cd lam;
    const double r = MaxRealEig(m * best_d, true, &lam);
    if (r > 0) finish(best_d / lam);  // rotate and scale: det(I - M Delta/lambda) = 0
    return out;
  }
  // Mixed / real: directions d (real blocks +-1, complex blocks from the power iteration),
  // vertex check, then line scans on each size-1 real block.
  const double ub = hint && hint->value > 0 ? hint->value : svd.singularValues()(0);
  const double tau_lo = (1.0 - 1e-9) / ub;
  double best_tau = std::numeric_limits<double>::infinity();
  MatrixXcd best_delta;
  const bool real_m = m.imag().cwiseAbs().maxCoeff() <= 1e-12 * m.cwiseAbs().maxCoeff();
  bool real_mode_ok = real_m;
  for (const auto& b : s.blocks)
    if (b.kind != BlockKind::kRealScalar) real_mode_ok = false;
  cd rot;
  MaxRealEig(m * best_d, true, &rot);
  const cd phase = std::abs(rot) > 0 ? std::conj(rot) / std::abs(rot) : cd(1.0, 0.0);
  std::vector<std::vector<double>> sign_sets;
  for (int part = 0; part < 2; ++part) {
    std::vector<double> sg;
    for (size_t i = 0; i < s.blocks.size(); ++i) {
      const cd v = best_d(off[i], off[i]) * phase;
      const double x = part == 0 ? v.real() : v.imag();
      sg.push_back(x >= 0 ? 1.0 : -1.0);
    }
    sign_sets.push_back(sg);
  }
  sign_sets.push_back(std::vector<double>(s.blocks.size(), 1.0));
  std::uniform_int_distribution<int> coin(0, 1);
  for (int k = 0; k < opt.lower_bound_starts; ++k) {
    std::vector<double> sg;
    for (size_t i = 0; i < s.blocks.size(); ++i) sg.push_back(coin(rng) ? 1.0 : -1.0);
    sign_sets.push_back(sg);
  }
  auto parts_of = [&](const std::vector<double>& sg) {
    std::vector<MatrixXcd> parts;
    for (size_t i = 0; i < s.blocks.size(); ++i) {
      MatrixXcd p = MatrixXcd::Zero(n, n);
      const int o = off[i], r = s.blocks[i].size;
      if (s.blocks[i].kind == BlockKind::kRealScalar) p.block(o, o, r, r) = sg[i] * MatrixXcd::Identity(r, r);
      else p.block(o, o, r, r) = best_d.block(o, o, r, r) * phase;
      parts.push_back(p);
    }
    return parts;
  };
  auto assemble = [&](const std::vector<MatrixXcd>& parts, double tau, int i, double u) {
    MatrixXcd d = MatrixXcd::Zero(n, n);
    for (size_t l = 0; l < parts.size(); ++l) {
      if (static_cast<int>(l) == i) {
        const int o = off[l];
        d(o, o) = u;
      } else {
        d += tau * parts[l];
      }
    }
    return d;
  };
  // Tries every coordinate of one sign set; returns the best tau and fills coordinate/u.
  auto scan_all = [&](const std::vector<double>& sg, int only, int* bi, double* bu) {
    const auto parts = parts_of(sg);
    double bt = std::numeric_limits<double>::infinity();
    // Vertex check: a real eigenvalue of M Delta(d).
    MatrixXcd dv = MatrixXcd::Zero(n, n);
    for (const auto& p : parts) dv += p;
    cd lam;
    const double r = MaxRealEig(m * dv, false, &lam);
    if (r > 0 && 1.0 / r < bt && 1.0 / r <= 1e3 * tau_lo) {
      bt = 1.0 / r;
      *bi = -1;
      *bu = lam.real();
    }
    const double hi = std::min(std::isfinite(best_tau) ? best_tau : 1e3 * tau_lo, 1e3 * tau_lo);
    for (size_t i = 0; i < s.blocks.size(); ++i) {
      if (only >= 0 && static_cast<int>(i) != only) continue;
      if (s.blocks[i].kind != BlockKind::kRealScalar || s.blocks[i].size != 1) continue;
      double u = 0.0;
      const double t = LineScan(m, parts, static_cast<int>(i), off[i], real_mode_ok, tau_lo,
                                std::min(hi, bt) * (1 + 1e-9), &u);
      if (t < bt) {
        bt = t;
        *bi = static_cast<int>(i);
        *bu = u;
      }
    }
    return bt;
  };
  for (auto sg : sign_sets) {
    int bi = -1;
    double bu = 0.0;
    double t = scan_all(sg, -1, &bi, &bu);
    if (!std::isfinite(t)) continue;
    // Greedy sign flips of the vertex coordinates, keeping the interior coordinate.
    for (size_t l = 0; l < s.blocks.size() && bi >= 0; ++l) {
      if (static_cast<int>(l) == bi || s.blocks[l].kind != BlockKind::kRealScalar) continue;
      auto trial = sg;
      trial[l] = -trial[l];
      int ti = -1;
      double tu = 0.0;
      const double tt = scan_all(trial, bi, &ti, &tu);
      if (tt < t && ti >= 0) {
        t = tt;
        sg = trial;
        bi = ti;
        bu = tu;
      }
    }
    if (t < best_tau) {
      const auto parts = parts_of(sg);
      MatrixXcd d;
      if (bi < 0) {
        d = MatrixXcd::Zero(n, n);
        for (const auto& p : parts) d += p;
        d /= bu;  // real eigenvalue lambda = bu
      } else {
        d = assemble(parts, t, bi, bu);
      }
      best_tau = t;
      best_delta = d;
    }
  }
  if (std::isfinite(best_tau)) finish(best_delta);
  return out;
}

MuResult ComputeMu(const MatrixXcd& m, const BlockStructure& s, const MuOptions& opt,
                   const VectorXd* warm) {
  MuResult r;
  r.upper_detail = MuUpperBound(m, s, opt, warm);
  r.upper = r.upper_detail.value;
  if (opt.compute_lower) {
    r.lower_detail = MuLowerBound(m, s, opt, &r.upper_detail);
    r.lower = std::min(r.lower_detail.value, r.upper);
  }
  return r;
}

}  // namespace clearance::mu
