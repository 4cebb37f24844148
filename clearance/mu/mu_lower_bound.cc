// mu lower bounds: complex power iteration (Packard & Doyle 1993, Automatica 29(1), sec. 9) and,
// with real blocks, a vertex / line search rescaled so that det(I - M Delta) = 0.
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "clearance/mu/mu_bounds.h"
#include "clearance/mu/mu_bounds_internal.h"

namespace clearance::mu {
namespace {

using cd = std::complex<double>;
using Eigen::MatrixXcd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using internal::CheckInput;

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

}  // namespace clearance::mu
