#include "clearance/poly/zero_exclusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "clearance/poly/polynomial_roots.h"

namespace clearance::poly {
namespace {

using Complex = std::complex<double>;
constexpr double kTTol = 1e-9;          // slack on t in [0, 1]
constexpr double kResidualTol = 1e-6;   // relative residual of P0 + t P1 at a candidate root
constexpr double kImagTol = 1e-6;       // near-real eigenvalues accepted as real roots
constexpr double kDegenerateTol = 1e-12;

Eigen::VectorXcd MulLinear(const Eigen::VectorXcd& a, Complex c0, Complex c1) {
  Eigen::VectorXcd out = Eigen::VectorXcd::Zero(a.size() + 1);
  out.head(a.size()) += c0 * a;
  out.tail(a.size()) += c1 * a;
  return out;
}

Eigen::VectorXcd AddAt(Eigen::VectorXcd a, const Eigen::VectorXcd& b) {
  if (b.size() > a.size()) {
    Eigen::VectorXcd g = Eigen::VectorXcd::Zero(b.size());
    g.head(a.size()) = a;
    a = g;
  }
  a.head(b.size()) += b;
  return a;
}

Complex EvalAscending(const Eigen::VectorXcd& p, double w) {
  Complex v(0.0, 0.0);
  for (Eigen::Index i = p.size() - 1; i >= 0; --i) v = v * w + p[i];
  return v;
}

double AbsScale(const Eigen::VectorXcd& p, double w) {
  double v = 0.0;
  const double aw = std::abs(w);
  for (Eigen::Index i = p.size() - 1; i >= 0; --i) v = v * aw + std::abs(p[i]);
  return v;
}

double MaxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }
double MaxAbs(const Eigen::VectorXcd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

Eigen::VectorXd Convolve(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    for (Eigen::Index j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  }
  return out;
}

// Real roots of an ascending real polynomial (tiny leading coefficients dropped).
std::vector<double> RealRootsAscending(const Eigen::VectorXd& asc) {
  const double scale = MaxAbs(asc);
  if (scale == 0.0) return {};
  Eigen::Index top = asc.size() - 1;
  while (top > 0 && std::abs(asc[top]) <= 1e-14 * scale) --top;
  Eigen::VectorXd desc(top + 1);
  for (Eigen::Index i = 0; i <= top; ++i) desc[i] = asc[top - i] / scale;
  return RealRoots(desc, kImagTol);
}

bool InRange(const BoundaryPiece& piece, double w) {
  if (piece.kind != BoundaryPiece::Kind::kLine) return true;
  return w >= piece.w_min - 1e-12 * (1.0 + std::abs(w));
}

// Anchor test on a real point of the piece: f_a + t (f_b - f_a) = 0 for t in [0,1]?
SegmentCrossing AnchorCrossing(double f_a, double f_b, double x) {
  SegmentCrossing out;
  if (f_a * f_b <= 0.0) {
    out.found = true;
    out.t = (f_a == f_b) ? 0.0 : f_a / (f_a - f_b);
    out.s = {x, 0.0};
  }
  return out;
}

// Core of the edge test on already composed polynomials P0 (at t = 0) and P1 (the increment).
SegmentCrossing CrossComposed(const Eigen::VectorXcd& p0, const Eigen::VectorXcd& p1,
                              const BoundaryPiece& piece) {
  SegmentCrossing out;
  const double n0 = MaxAbs(p0);
  const double n1 = MaxAbs(p1);
  const Eigen::VectorXd re0 = p0.real(), im0 = p0.imag(), re1 = p1.real(), im1 = p1.imag();
  auto check_constant = [&]() {
    // The segment is one polynomial: does it vanish somewhere on the piece?
    std::vector<double> cand;
    if (MaxAbs(re0) > 0.0) cand = RealRootsAscending(re0);
    if (MaxAbs(im0) > 0.0) {
      auto more = RealRootsAscending(im0);
      cand.insert(cand.end(), more.begin(), more.end());
    }
    for (double w : cand) {
      if (!InRange(piece, w)) continue;
      if (std::abs(EvalAscending(p0, w)) <= 1e-8 * AbsScale(p0, w)) {
        out.found = true;
        out.t = 0.0;
        out.s = piece.At(w);
        return;
      }
    }
  };
  if (n1 <= 1e-14 * n0) {
    check_constant();
    return out;
  }
  Eigen::VectorXd cross = Convolve(re0, im1) - Convolve(im0, re1);
  if (MaxAbs(cross) <= kDegenerateTol * n0 * n1) {
    out.found = true;
    out.degenerate = true;
    return out;
  }
  for (double w : RealRootsAscending(cross)) {
    if (!InRange(piece, w)) continue;
    const Complex a = EvalAscending(p0, w);
    const Complex b = EvalAscending(p1, w);
    const double bb = std::norm(b);
    double t;
    if (bb <= 1e-28 * std::max(std::norm(a), 1e-300)) {
      if (std::abs(a) > 1e-8 * AbsScale(p0, w)) continue;
      t = 0.0;
    } else {
      t = -(a * std::conj(b)).real() / bb;
    }
    if (t < -kTTol || t > 1.0 + kTTol) continue;
    const double residual = std::abs(a + t * b);
    if (residual > kResidualTol * (std::abs(a) + std::abs(t) * std::abs(b)) + 1e-300) continue;
    out.found = true;
    out.t = std::clamp(t, 0.0, 1.0);
    out.s = piece.At(w);
    return out;
  }
  return out;
}

void CheckPair(const Eigen::VectorXd& p_a, const Eigen::VectorXd& p_b) {
  if (p_a.size() != p_b.size() || p_a.size() < 1) {
    throw std::invalid_argument("zero exclusion: polynomials must have the same nonzero length");
  }
  if (p_a[0] == 0.0 || p_a[0] != p_b[0]) {
    throw std::invalid_argument("zero exclusion: leading coefficients must be equal and nonzero");
  }
}

}  // namespace

Eigen::VectorXcd ComposeOnPiece(const Eigen::VectorXd& p, int degree, const BoundaryPiece& piece) {
  if (p.size() != degree + 1) {
    throw std::invalid_argument("ComposeOnPiece: p must have degree + 1 coefficients");
  }
  Eigen::VectorXcd r(1);
  r[0] = p[0];
  switch (piece.kind) {
    case BoundaryPiece::Kind::kLine:
      for (int i = 1; i <= degree; ++i) {
        r = MulLinear(r, piece.origin, piece.direction);
        r[0] += p[i];
      }
      return r;
    case BoundaryPiece::Kind::kCircle: {
      const Complex j(0.0, 1.0);
      const Complex x0(piece.centre + piece.radius, 0.0);
      const Complex x1 = j * (piece.radius - piece.centre);
      Eigen::VectorXcd ypow(1);
      ypow[0] = 1.0;
      for (int i = 1; i <= degree; ++i) {
        ypow = MulLinear(ypow, 1.0, -j);
        r = AddAt(MulLinear(r, x0, x1), p[i] * ypow);
      }
      return r;
    }
    case BoundaryPiece::Kind::kPoint:
      break;
  }
  r[0] = EvaluatePolynomial(p, piece.centre);
  return r;
}

SegmentCrossing SegmentCrossesPiece(const Eigen::VectorXd& p_a, const Eigen::VectorXd& p_b,
                                    const BoundaryPiece& piece) {
  CheckPair(p_a, p_b);
  if (piece.kind != BoundaryPiece::Kind::kLine) {
    const double x = piece.Anchor();
    SegmentCrossing anchor = AnchorCrossing(EvaluatePolynomial(p_a, x).real(),
                                            EvaluatePolynomial(p_b, x).real(), x);
    if (anchor.found || piece.kind == BoundaryPiece::Kind::kPoint) return anchor;
  }
  const int degree = static_cast<int>(p_a.size()) - 1;
  const Eigen::VectorXcd c_a = ComposeOnPiece(p_a, degree, piece);
  const Eigen::VectorXcd c_b = ComposeOnPiece(p_b, degree, piece);
  return CrossComposed(c_a, c_b - c_a, piece);
}

SegmentCrossing SegmentCrossesBoundary(const Eigen::VectorXd& p_a, const Eigen::VectorXd& p_b,
                                       const DPrimitive& d) {
  for (const auto& piece : d.Boundary()) {
    SegmentCrossing c = SegmentCrossesPiece(p_a, p_b, piece);
    if (c.found) return c;
  }
  return {};
}

std::vector<bool> BoxZeroExclusion(const std::vector<Eigen::VectorXd>& vertex_polys, int k,
                                   const DRegion& region) {
  if (k < 0 || k > 20 || vertex_polys.size() != (size_t{1} << k)) {
    throw std::invalid_argument("BoxZeroExclusion: need 2^k vertex polynomials");
  }
  for (const auto& p : vertex_polys) CheckPair(vertex_polys[0], p);
  const int degree = static_cast<int>(vertex_polys[0].size()) - 1;
  const size_t nv = vertex_polys.size();
  std::vector<bool> clear;
  for (const auto& prim : region.primitives()) {
    bool ok = true;
    for (const auto& piece : prim.Boundary()) {
      if (!ok) break;
      if (piece.kind != BoundaryPiece::Kind::kLine) {
        // Value set at a real point is the interval spanned by the vertex values.
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const auto& p : vertex_polys) {
          const double f = EvaluatePolynomial(p, piece.Anchor()).real();
          lo = std::min(lo, f);
          hi = std::max(hi, f);
        }
        if (lo <= 0.0 && hi >= 0.0) {
          ok = false;
          break;
        }
        if (piece.kind == BoundaryPiece::Kind::kPoint) continue;
      }
      std::vector<Eigen::VectorXcd> composed(nv);
      for (size_t v = 0; v < nv; ++v) composed[v] = ComposeOnPiece(vertex_polys[v], degree, piece);
      for (size_t v = 0; v < nv && ok; ++v) {
        for (int i = 0; i < k && ok; ++i) {
          if (v & (size_t{1} << i)) continue;
          const size_t u = v | (size_t{1} << i);
          if (CrossComposed(composed[v], composed[u] - composed[v], piece).found) ok = false;
        }
      }
    }
    clear.push_back(ok);
  }
  return clear;
}

namespace {

Complex EvalDescending(const Eigen::VectorXd& p, Complex s) {
  Complex v(0.0, 0.0);
  for (Eigen::Index i = 0; i < p.size(); ++i) v = v * s + p[i];
  return v;
}

}  // namespace

double RoucheRatio(const Eigen::VectorXd& p, const Eigen::VectorXd& dp, const DRegion& region) {
  if (p.size() != dp.size() || p.size() < 2) {
    throw std::invalid_argument("RoucheRatio: p and dp must have the same length >= 2");
  }
  const Eigen::VectorXcd roots = PolynomialRoots(p);
  const double rmax = std::max(MaxAbs(roots), 1e-6);
  double worst = 0.0;
  auto at = [&](Complex s) {
    const double den = std::abs(EvalDescending(p, s));
    const double num = std::abs(EvalDescending(dp, s));
    worst = std::max(worst, den > 0.0 ? num / den : std::numeric_limits<double>::infinity());
  };
  constexpr int kLogSamples = 48;   // per decade sign, from 1e-4 rmax to 1e2 rmax
  constexpr int kArcSamples = 96;   // over the upper half circle
  constexpr double kPi = 3.14159265358979323846;
  for (const auto& prim : region.primitives()) {
    for (const BoundaryPiece& piece : prim.Boundary()) {
      switch (piece.kind) {
        case BoundaryPiece::Kind::kPoint:
          at(Complex(piece.centre, 0.0));
          break;
        case BoundaryPiece::Kind::kCircle:
          for (int i = 0; i <= kArcSamples; ++i) {
            at(piece.centre + piece.radius * std::polar(1.0, kPi * i / kArcSamples));
          }
          for (Eigen::Index r = 0; r < roots.size(); ++r) {  // nearest boundary point to each root
            const Complex d = roots[r] - piece.centre;
            at(piece.centre + piece.radius * (std::abs(d) > 0.0 ? d / std::abs(d) : Complex(1.0, 0.0)));
          }
          break;
        case BoundaryPiece::Kind::kLine: {
          auto line = [&](double w) {
            if (w >= piece.w_min) at(piece.origin + piece.direction * w);
          };
          line(std::isfinite(piece.w_min) ? piece.w_min : 0.0);
          line(0.0);
          for (int i = 0; i <= 6 * kLogSamples; ++i) {
            const double w = rmax * std::pow(10.0, -4.0 + static_cast<double>(i) / kLogSamples);
            line(w);
            line(-w);
          }
          const double dir2 = std::norm(piece.direction);
          for (Eigen::Index r = 0; r < roots.size(); ++r) {
            line(std::real((roots[r] - piece.origin) * std::conj(piece.direction)) / dir2);
          }
          break;
        }
      }
    }
  }
  return worst;
}

}  // namespace clearance::poly
