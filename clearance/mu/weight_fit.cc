#include "clearance/mu/weight_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "clearance/mu/bfgs.h"

namespace clearance::mu {

namespace {

// |section(j w)|^2 numerator or denominator factor: (wn^2 - w^2)^2 + (2 zeta wn w)^2.
double QuadSq(double wn, double zeta, double w2) {
  const double wn2 = wn * wn, d = wn2 - w2;
  return d * d + 4.0 * zeta * zeta * wn2 * w2;
}

// Series connection `second` after `first` (SISO): x = [x1; x2].
void Cascade(const Eigen::MatrixXd& a2, const Eigen::MatrixXd& b2, const Eigen::MatrixXd& c2, double d2,
             StateSpace* g) {
  const Eigen::Index n1 = g->a.rows(), n2 = a2.rows();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2), b(n1 + n2, 1), c(1, n1 + n2);
  a.topLeftCorner(n1, n1) = g->a;
  a.bottomLeftCorner(n2, n1) = b2 * g->c;
  a.bottomRightCorner(n2, n2) = a2;
  b << g->b, b2 * g->d(0, 0);
  c << d2 * g->c, c2;
  g->a = a;
  g->b = b;
  g->c = c;
  g->d(0, 0) *= d2;
}

}  // namespace

double ZpkWeight::Magnitude(double w) const {
  double m = std::abs(gain);
  for (size_t i = 0; i < zeros.size(); ++i) m *= std::hypot(w, zeros[i]) / std::hypot(w, poles[i]);
  const double w2 = w * w;
  for (const auto& q : sections) m *= std::sqrt(QuadSq(q.wn_zero, q.zeta_zero, w2) / QuadSq(q.wn_pole, q.zeta_pole, w2));
  return m;
}

StateSpace ZpkWeight::ToStateSpace() const {
  if (zeros.size() != poles.size()) throw std::invalid_argument("ZpkWeight: zeros and poles differ in number");
  StateSpace g;
  g.a = Eigen::MatrixXd::Zero(0, 0);
  g.b = Eigen::MatrixXd::Zero(0, 1);
  g.c = Eigen::MatrixXd::Zero(1, 0);
  g.d = Eigen::MatrixXd::Ones(1, 1);
  // First-order section: x' = -p x + v, y = (z - p) x + v.
  for (size_t i = 0; i < poles.size(); ++i)
    Cascade(Eigen::MatrixXd::Constant(1, 1, -poles[i]), Eigen::MatrixXd::Ones(1, 1),
            Eigen::MatrixXd::Constant(1, 1, zeros[i] - poles[i]), 1.0, &g);
  // Second-order section, controllable form: x1' = x2, x2' = -wp^2 x1 - 2 zp wp x2 + v,
  // y = (wz^2 - wp^2) x1 + 2 (zz wz - zp wp) x2 + v.
  for (const auto& q : sections) {
    Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2);
    a << 0.0, 1.0, -q.wn_pole * q.wn_pole, -2.0 * q.zeta_pole * q.wn_pole;
    b << 0.0, 1.0;
    c << q.wn_zero * q.wn_zero - q.wn_pole * q.wn_pole, 2.0 * (q.zeta_zero * q.wn_zero - q.zeta_pole * q.wn_pole);
    Cascade(a, b, c, 1.0, &g);
  }
  g.c *= gain;
  g.d *= gain;
  g.input_names = {"y"};
  g.output_names = {"w_u"};
  g.Validate();
  return g;
}

ZpkWeight FitCoveringWeight(const std::vector<double>& w, const std::vector<double>& l, int order) {
  if (w.size() != l.size() || w.empty()) throw std::invalid_argument("FitCoveringWeight: w and l sizes differ or are empty");
  if (order < 1) throw std::invalid_argument("FitCoveringWeight: order < 1");
  double lmax = 0.0;
  for (double v : l) lmax = std::max(lmax, v);
  if (!(lmax > 0)) throw std::invalid_argument("FitCoveringWeight: l has no positive value");
  const int k = static_cast<int>(w.size());
  Eigen::VectorXd target(k);
  for (int i = 0; i < k; ++i) target(i) = std::log(std::max(l[static_cast<size_t>(i)], 1e-8 * lmax));
  // Parameters: [log gain, log z_1..n, log p_1..n]; start flat at the median level with the
  // zeros and poles spread over the grid.
  const int np = 1 + 2 * order;
  Eigen::VectorXd th(np);
  std::vector<double> sorted(target.data(), target.data() + k);
  std::nth_element(sorted.begin(), sorted.begin() + k / 2, sorted.end());
  th(0) = sorted[static_cast<size_t>(k / 2)];
  const double a = std::log(w.front()), b = std::log(w.back());
  for (int i = 0; i < order; ++i) {
    const double c = a + (b - a) * (i + 0.5) / order;
    th(1 + i) = c;
    th(1 + order + i) = c;
  }
  // Residual and its analytic Jacobian (d/d log z of 0.5 log(w^2 + z^2) is z^2 / (w^2 + z^2));
  // the corner values are exponentiated once per evaluation, not once per grid point.
  std::vector<double> w2(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) w2[static_cast<size_t>(i)] = w[static_cast<size_t>(i)] * w[static_cast<size_t>(i)];
  std::vector<double> c2(static_cast<size_t>(2 * order));
  auto residual = [&](const Eigen::VectorXd& t, Eigen::MatrixXd* jac_out) {
    for (int j = 0; j < 2 * order; ++j) c2[static_cast<size_t>(j)] = std::exp(2 * t(1 + j));
    Eigen::VectorXd r(k);
    if (jac_out) jac_out->resize(k, np);
    for (int i = 0; i < k; ++i) {
      const double wi2 = w2[static_cast<size_t>(i)];
      double lm = t(0);
      for (int j = 0; j < order; ++j) {
        lm += 0.5 * std::log(wi2 + c2[static_cast<size_t>(j)]) - 0.5 * std::log(wi2 + c2[static_cast<size_t>(order + j)]);
      }
      const double e = lm - target(i);
      const double slope = e < 0 ? 10.0 : 1.0;  // under-coverage weighted 10x
      r(i) = slope * e;
      if (jac_out) {
        (*jac_out)(i, 0) = slope;
        for (int j = 0; j < 2 * order; ++j) {
          const double cj = c2[static_cast<size_t>(j)];
          (*jac_out)(i, 1 + j) = (j < order ? slope : -slope) * cj / (wi2 + cj);
        }
      }
    }
    return r;
  };
  double lambda = 1e-2;
  Eigen::MatrixXd jac(k, np);
  Eigen::VectorXd r = residual(th, &jac);
  double cost = r.squaredNorm();
  for (int it = 0; it < 200; ++it) {
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd jtr = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10; ++tries) {
      Eigen::MatrixXd lhs = jtj;
      lhs.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
      Eigen::VectorXd step = -lhs.ldlt().solve(jtr);
      Eigen::VectorXd tn = th + step;
      for (int p = 1; p < np; ++p) tn(p) = std::clamp(tn(p), a - 4.0, b + 4.0);  // keep corners near the grid
      Eigen::MatrixXd jn;
      const Eigen::VectorXd rn = residual(tn, &jn);
      const double cn = rn.squaredNorm();
      if (cn < cost) {
        const double rel = (cost - cn) / std::max(cost, 1e-300);
        th = tn; r = rn; cost = cn; jac = jn;
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
        if (rel < 1e-10) it = 1000;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) break;
  }
  ZpkWeight out;
  out.gain = std::exp(th(0));
  for (int j = 0; j < order; ++j) {
    out.zeros.push_back(std::exp(th(1 + j)));
    out.poles.push_back(std::exp(th(1 + order + j)));
  }
  // Enforce coverage on the grid exactly.
  double ratio = 0.0;
  for (int i = 0; i < k; ++i) ratio = std::max(ratio, l[static_cast<size_t>(i)] / out.Magnitude(w[static_cast<size_t>(i)]));
  out.gain *= ratio * (1.0 + 1e-9);
  return out;
}

BandFit FitBandWeight(const std::vector<double>& w, const std::vector<double>& l, const std::vector<double>& u,
                      int sections, double corner_lo_rad_s, double corner_hi_rad_s) {
  if (w.empty() || w.size() != l.size() || w.size() != u.size())
    throw std::invalid_argument("FitBandWeight: w, l and u sizes differ or are empty");
  if (sections < 1 || sections > 8) throw std::invalid_argument("FitBandWeight: sections must be 1 .. 8");
  const int k = static_cast<int>(w.size()), np = 4 * sections;
  std::vector<double> w2(static_cast<size_t>(k)), lam(static_cast<size_t>(k)), ib(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) {
    const size_t ui = static_cast<size_t>(i);
    if (!(l[ui] > 0) || !std::isfinite(l[ui])) throw std::invalid_argument("FitBandWeight: l must be positive and finite");
    w2[ui] = w[ui] * w[ui];
    lam[ui] = std::log(l[ui]);
    ib[ui] = 1.0 / std::max(std::log(u[ui] / l[ui]), 1e-6);  // NaN or u <= l: the narrowest band
    if (!std::isfinite(ib[ui])) ib[ui] = 1e6;
  }
  // Parameters per section: log wn_z, log(zeta_z - kZetaMin), log wn_p, log(zeta_p - kZetaMin);
  // wn clamped to the corner range and zeta to the largest value whose real roots
  // wn (zeta +- sqrt(zeta^2 - 1)) stay inside it (roots r1 r2 = wn^2, r1 + r2 = 2 zeta wn).
  constexpr double kZetaMin = 0.05;
  const double c_lo = corner_lo_rad_s > 0 ? corner_lo_rad_s : w.front();
  const double c_hi = corner_hi_rad_s > 0 ? corner_hi_rad_s : w.back();
  if (!(c_hi > c_lo)) throw std::invalid_argument("FitBandWeight: corner range is empty");
  const double lo = std::log(c_lo), hi = std::log(c_hi);
  auto decode = [&](const Eigen::VectorXd& t, int j, int side, double* wn, double* zeta) {
    *wn = std::exp(std::clamp(t(4 * j + 2 * side), lo, hi));
    const double big = std::min(c_hi, *wn * *wn / c_lo);
    const double zeta_max = std::max(1.0, 0.5 * (big / *wn + *wn / big));
    *zeta = std::min(kZetaMin + std::exp(std::clamp(t(4 * j + 2 * side + 1), -12.0, 6.0)), zeta_max);
  };
  // The points the objective looks at: every stride-th (and the last), coarser while screening.
  std::vector<int> pts;
  auto use_stride = [&](int stride) {
    pts.clear();
    for (int i = 0; i < k; i += stride) pts.push_back(i);
    if (pts.back() != k - 1) pts.push_back(k - 1);
  };
  Eigen::VectorXd v, e;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> dv;
  double alpha = 10.0;
  int evaluations = 0;
  // Smoothed objective: soft gain g = softmax_alpha(lam - v) >= the covering gain, band positions
  // r = (v + g - lam) / b, f = softmax_alpha(r); score = the exact max band position.
  auto objective = [&](const Eigen::VectorXd& t, double* score, Eigen::VectorXd* grad) {
    ++evaluations;
    const int m = static_cast<int>(pts.size());
    v.resize(m);
    e.resize(m);
    dv.resize(m, np);
    // Per section and side: wn^2, 4 zeta^2 wn^2, and whether zeta sits at its clamp.
    double wn2[8][2], cz[8][2], dz[8][2];
    for (int j = 0; j < sections && j < 8; ++j) {
      for (int side = 0; side < 2; ++side) {
        double wn = 0.0, zeta = 0.0;
        decode(t, j, side, &wn, &zeta);
        const double raw = kZetaMin + std::exp(std::clamp(t(4 * j + 2 * side + 1), -12.0, 6.0));
        wn2[j][side] = wn * wn;
        cz[j][side] = 4.0 * zeta * zeta * wn * wn;
        dz[j][side] = raw > zeta ? 0.0 : (zeta - kZetaMin) / zeta;
      }
    }
    double gmax = -std::numeric_limits<double>::infinity();
    for (int q = 0; q < m; ++q) {
      const size_t ui = static_cast<size_t>(pts[static_cast<size_t>(q)]);
      const double x2 = w2[ui];
      double ratio = 1.0;
      for (int j = 0; j < sections; ++j) {
        for (int side = 0; side < 2; ++side) {
          const double d = wn2[j][side] - x2, c = cz[j][side] * x2, r = d * d + c, sign = side == 0 ? 1.0 : -1.0;
          ratio *= side == 0 ? r : 1.0 / r;
          dv(q, 4 * j + 2 * side) = sign * (2.0 * wn2[j][side] * d + c) / r;
          dv(q, 4 * j + 2 * side + 1) = sign * c * dz[j][side] / r;
        }
      }
      v(q) = 0.5 * std::log(ratio);
      gmax = std::max(gmax, lam[ui] - v(q));
    }
    for (int q = 0; q < m; ++q) e(q) = std::exp(alpha * (lam[static_cast<size_t>(pts[static_cast<size_t>(q)])] - v(q) - gmax));
    const double zs = e.sum();
    const double g = gmax + std::log(zs) / alpha;
    const Eigen::VectorXd dg = -(dv.transpose() * e) / zs;
    double rmax = -std::numeric_limits<double>::infinity(), exact = rmax;
    for (int q = 0; q < m; ++q) {
      const size_t ui = static_cast<size_t>(pts[static_cast<size_t>(q)]);
      const double r = (v(q) + g - lam[ui]) * ib[ui];
      e(q) = r;
      rmax = std::max(rmax, r);
      exact = std::max(exact, (v(q) + gmax - lam[ui]) * ib[ui]);
    }
    for (int q = 0; q < m; ++q) e(q) = std::exp(alpha * (e(q) - rmax));
    const double zr = e.sum();
    for (int q = 0; q < m; ++q) e(q) *= ib[static_cast<size_t>(pts[static_cast<size_t>(q)])] / zr;
    *grad = dv.transpose() * e + e.sum() * dg;
    *score = exact;
    return rmax + std::log(zr) / alpha;
  };
  // Starts: flat weights (zero = pole) with the sections' corners spread over the grid in log
  // frequency, two pole dampings each; screened by a short coarse stage, the best three continued.
  std::vector<Eigen::VectorXd> starts;
  const std::vector<double> fa = {0.12, 0.37, 0.5, 0.62}, fb = {0.5, 0.62, 0.75, 0.87};
  for (double zp : {0.2, 0.7}) {
    for (double f1 : fa) {
      for (double f2 : fb) {
        if (f2 <= f1) continue;
        Eigen::VectorXd t(np);
        for (int j = 0; j < sections; ++j) {
          const double f = sections == 2 ? (j == 0 ? f1 : f2) : f1 + (f2 - f1) * j / std::max(1, sections - 1);
          const double c = lo + (hi - lo) * f;
          t.segment(4 * j, 4) << c, std::log(0.7 - kZetaMin), c, std::log(zp - kZetaMin);
        }
        starts.push_back(t);
      }
    }
  }
  // One run: BFGS through the given smoothing stages on every stride-th point; returns the best
  // iterate by its exact score on those points.
  auto run = [&](const Eigen::VectorXd& x0, int stride, std::initializer_list<double> alphas, int iterations,
                 double* score) {
    use_stride(stride);
    BfgsOptions o;
    o.iterations = iterations;
    o.max_step = 1.0;
    double sb = std::numeric_limits<double>::infinity();
    Eigen::VectorXd sx = x0;
    for (double a : alphas) {
      alpha = a;
      Eigen::VectorXd x = sx;
      MinimiseBfgs(objective, o, &x, &sb, &sx);
    }
    *score = sb;
    return sx;
  };
  struct Candidate {
    double score;
    Eigen::VectorXd x;
  };
  std::vector<Candidate> screened;
  for (const auto& t0 : starts) {
    Candidate c{0.0, {}};
    c.x = run(t0, 4, {10.0}, 20, &c.score);
    screened.push_back(c);
  }
  std::sort(screened.begin(), screened.end(), [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  // The best three continued; when the best is still past half the band, the next five too
  // (hard shapes: a sharp drop of l where the loop's gain is high), and the winner polished.
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd bx = screened.front().x;
  for (size_t c = 0; c < screened.size() && (c < 3 || (c < 8 && best > 0.5)); ++c) {
    double cb = 0.0;
    Eigen::VectorXd cx = run(screened[c].x, 2, {40.0, 160.0}, 40, &cb);
    cx = run(cx, 1, {640.0}, 40, &cb);
    if (cb < best) {
      best = cb;
      bx = cx;
    }
  }
  if (best > 0.5) bx = run(bx, 1, {640.0, 2560.0}, 80, &best);
  BandFit out;
  out.weight.gain = 1.0;
  for (int j = 0; j < sections; ++j) {
    SecondOrderSection q;
    decode(bx, j, 0, &q.wn_zero, &q.zeta_zero);
    decode(bx, j, 1, &q.wn_pole, &q.zeta_pole);
    out.weight.sections.push_back(q);
  }
  double ratio = 0.0;
  for (int i = 0; i < k; ++i) ratio = std::max(ratio, l[static_cast<size_t>(i)] / out.weight.Magnitude(w[static_cast<size_t>(i)]));
  out.weight.gain = ratio * (1.0 + 1e-12);
  out.band_position = 0.0;
  for (int i = 0; i < k; ++i) {
    const size_t ui = static_cast<size_t>(i);
    out.band_position = std::max(out.band_position, std::log(out.weight.Magnitude(w[ui]) / l[ui]) * ib[ui]);
  }
  out.evaluations = evaluations;
  return out;
}

}  // namespace clearance::mu
