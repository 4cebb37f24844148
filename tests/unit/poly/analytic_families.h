#pragma once
// Two-parameter (and higher) polynomial families whose D-stability region is known in closed form,
// shared by the poly unit tests and bench_poly. Truth functions never compute polynomial roots
// numerically: Routh-Hurwitz inequalities or explicit quadratic-formula roots.

#include <cmath>
#include <complex>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "clearance/geometry/d_region.h"
#include "clearance/poly/polynomial_method.h"

namespace clearance::poly::testing {

/// A family: coefficient function, box, region and closed-form truth.
struct AnalyticFamily {
  std::string name;
  results::ParameterSpace space;
  DRegion region;
  CoefficientFunction coefficients;
  std::function<bool(const Eigen::VectorXd&)> truth;  ///< all roots in D, closed form
};

/// Roots of s^2 + a1 s + a2 by the quadratic formula.
inline std::pair<std::complex<double>, std::complex<double>> QuadraticRoots(double a1, double a2) {
  const std::complex<double> disc = std::sqrt(std::complex<double>(a1 * a1 - 4.0 * a2, 0.0));
  return {(-a1 + disc) / 2.0, (-a1 - disc) / 2.0};
}

/// s (s^2 + a1 s + a2)(s + c) expanded: descending coefficients of (s^2 + a1 s + a2)(s + c).
inline Eigen::VectorXd QuadTimesLinear(double a1, double a2, double c) {
  Eigen::VectorXd p(4);
  p << 1.0, a1 + c, a1 * c + a2, a2 * c;
  return p;
}

/// The box [lo, hi] as uniform parameters named `names`, nominal at the midpoint.
inline results::ParameterSpace BoxSpace(const std::vector<std::string>& names, const Eigen::VectorXd& lo,
                                        const Eigen::VectorXd& hi) {
  std::vector<results::UncertainParameter> params;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Eigen::Index j = static_cast<Eigen::Index>(i);
    params.push_back({names[i], results::Distribution::Uniform(lo[j], hi[j], 0.5 * (lo[j] + hi[j]))});
  }
  return results::ParameterSpace(std::move(params));
}

/// The box [x0, x1] x [y0, y1] of parameters x, y.
inline results::ParameterSpace Box2(const char* x, double x0, double x1, const char* y, double y0, double y1) {
  return BoxSpace({x, y}, Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1));
}

/// Cubic s^3 + a1 s^2 + a2 s + a3 with a1 = 0.3 + p, a2 = 0.5 + q^2,
/// a3 = 1 + 0.5 sin(3p) + 0.3 q; Hurwitz iff a1, a2, a3 > 0 and a1 a2 > a3 (Routh-Hurwitz).
inline AnalyticFamily Hurwitz3() {
  AnalyticFamily f;
  f.name = "hurwitz3";
  f.space = Box2("p", 0.0, 2.0, "q", 0.0, 2.0);
  f.region = DRegion::HalfPlane(0.0);
  auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector3d(0.3 + x[0], 0.5 + x[1] * x[1], 1.0 + 0.5 * std::sin(3.0 * x[0]) + 0.3 * x[1]);
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector3d c = a(x);
    Eigen::VectorXd p(4);
    p << 1.0, c[0], c[1], c[2];
    return p;
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector3d c = a(x);
    return c[0] > 0 && c[1] > 0 && c[2] > 0 && c[0] * c[1] > c[2];
  };
  return f;
}

/// Quartic with a1 = 1 + q, a2 = 1.5 + p q, a3 = 0.5 + 2 p^2, a4 = 0.2 + 0.6 q exp(-p); Hurwitz iff
/// all a_i > 0 and a1 a2 a3 - a3^2 - a1^2 a4 > 0 (Routh-Hurwitz / Lienard-Chipart, n = 4).
inline AnalyticFamily Hurwitz4() {
  AnalyticFamily f;
  f.name = "hurwitz4";
  f.space = Box2("p", 0.0, 2.0, "q", 0.0, 3.0);
  f.region = DRegion::HalfPlane(0.0);
  auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector4d(1.0 + x[1], 1.5 + x[0] * x[1], 0.5 + 2.0 * x[0] * x[0],
                           0.2 + 0.6 * x[1] * std::exp(-x[0]));
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector4d c = a(x);
    Eigen::VectorXd p(5);
    p << 1.0, c[0], c[1], c[2], c[3];
    return p;
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector4d c = a(x);
    return (c.array() > 0).all() && c[0] * c[1] * c[2] - c[2] * c[2] - c[0] * c[0] * c[3] > 0;
  };
  return f;
}

/// Quartic with a1 = 1.2 + q, a2 = 1.5 + p q + 0.5 p, a3 = 0.5 + 2 p^2, a4 = 0.2 + 0.6 q exp(-p) in
/// the shifted half-plane Re s < -0.1: true iff the Taylor-shifted polynomial p(z - 0.1)
/// (binomial expansion) is Hurwitz by the n = 4 Routh-Hurwitz conditions. Two boundaries cross
/// the box (a stable band).
inline AnalyticFamily Hurwitz4Shifted() {
  constexpr double kSigma = 0.1;
  AnalyticFamily f;
  f.name = "hurwitz4_shift";
  f.space = Box2("p", 0.0, 2.0, "q", 0.0, 3.0);
  f.region = DRegion::HalfPlane(kSigma);
  auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector4d(1.2 + x[1], 1.5 + x[0] * x[1] + 0.5 * x[0], 0.5 + 2.0 * x[0] * x[0],
                           0.2 + 0.6 * x[1] * std::exp(-x[0]));
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector4d c = a(x);
    Eigen::VectorXd p(5);
    p << 1.0, c[0], c[1], c[2], c[3];
    return p;
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector4d c = a(x);
    const double coef[5] = {1.0, c[0], c[1], c[2], c[3]};
    // b = coefficients of p(z - sigma): sum_i coef_i (z - sigma)^(4 - i), descending in z.
    double b[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i <= 4; ++i) {
      const int d = 4 - i;
      for (int k = 0; k <= d; ++k) {
        double binom = 1.0;
        for (int m = 0; m < k; ++m) binom = binom * (d - m) / (m + 1);
        b[4 - k] += coef[i] * binom * std::pow(-kSigma, d - k);
      }
    }
    return b[1] > 0 && b[2] > 0 && b[3] > 0 && b[4] > 0 &&
           b[1] * b[2] * b[3] - b[3] * b[3] - b[1] * b[1] * b[4] > 0;
  };
  return f;
}

/// (s^2 + a1 s + a2)(s + 2) with a1 = 0.1 + 2p (1 + 0.2 sin 2q), a2 = q^2 in the damping sector
/// zeta > 0.35: true iff a2 > 0 and a1 > 2 zeta_min sqrt(a2) (the real root -2 has zeta = 1).
inline AnalyticFamily SectorCubic() {
  constexpr double kZeta = 0.35;
  AnalyticFamily f;
  f.name = "sector";
  f.space = Box2("p", 0.0, 1.0, "q", 0.5, 4.0);
  f.region = DRegion::Sector(kZeta);
  auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector2d(0.1 + 2.0 * x[0] * (1.0 + 0.2 * std::sin(2.0 * x[1])), x[1] * x[1]);
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector2d c = a(x);
    return QuadTimesLinear(c[0], c[1], 2.0);
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector2d c = a(x);
    return c[1] > 0 && c[0] > 2.0 * kZeta * std::sqrt(c[1]);
  };
  return f;
}

/// (s^2 + a1 s + a2)(s + 1), a1 = 0.5 + 2p, a2 = 0.2 + 3 p q^2, in the disk |s + 1| < 1.5
/// intersected with Re s < -0.2; truth from the explicit quadratic roots.
inline AnalyticFamily DiskCubic() {
  AnalyticFamily f;
  f.name = "disk";
  f.space = Box2("p", 0.0, 1.5, "q", 0.0, 1.5);
  f.region = DRegion::Disk(1.5, -1.0).Intersect(DRegion::HalfPlane(0.2));
  auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector2d(0.5 + 2.0 * x[0], 0.2 + 3.0 * x[0] * x[1] * x[1]);
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector2d c = a(x);
    return QuadTimesLinear(c[0], c[1], 1.0);
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector2d c = a(x);
    const auto r = QuadraticRoots(c[0], c[1]);
    auto in = [](std::complex<double> s) { return std::abs(s + 1.0) < 1.5 && s.real() < -0.2; };
    return in(r.first) && in(r.second);
  };
  return f;
}

/// (s^2 + a1 s + a2)(s + 2), a1 = 0.2 + 1.6 p + 0.4 q, a2 = 0.4 + 6 q^2 (1 - 0.3 p), in the
/// handling-qualities region zeta > 0.3 and 1 < wn < 3; truth from the explicit quadratic roots.
inline AnalyticFamily BandSector() {
  AnalyticFamily f;
  f.name = "band";
  f.space = Box2("p", 0.0, 1.0, "q", 0.0, 1.5);
  f.region = DRegion::Sector(0.3).Intersect(DRegion::Band(1.0, 3.0));
  auto a = [](const Eigen::VectorXd& x) {
    return Eigen::Vector2d(0.2 + 1.6 * x[0] + 0.4 * x[1], 0.4 + 6.0 * x[1] * x[1] * (1.0 - 0.3 * x[0]));
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector2d c = a(x);
    return QuadTimesLinear(c[0], c[1], 2.0);
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector2d c = a(x);
    auto in = [](std::complex<double> s) {
      const double wn = std::abs(s);
      return wn > 1.0 && wn < 3.0 && -s.real() > 0.3 * wn;
    };
    const auto r = QuadraticRoots(c[0], c[1]);
    return in(r.first) && in(r.second);
  };
  return f;
}

/// Cubic Hurwitz family in k >= 2 parameters: a1 = 0.3 + x0, a2 = 0.5 + x1^2,
/// a3 = 1 + 0.5 sin(3 x0) + 0.3 x1 + 0.4 sum_{i>=2} x_i^2, box [0,2]^2 x [0,1]^(k-2).
inline AnalyticFamily Hurwitz3K(int k) {
  AnalyticFamily f;
  f.name = "hurwitz3_k" + std::to_string(k);
  std::vector<std::string> names;
  for (int i = 0; i < k; ++i) names.push_back("p" + std::to_string(i));
  Eigen::VectorXd upper = Eigen::VectorXd::Ones(k);
  upper[0] = 2.0;
  upper[1] = 2.0;
  f.space = BoxSpace(names, Eigen::VectorXd::Zero(k), upper);
  f.region = DRegion::HalfPlane(0.0);
  auto a = [](const Eigen::VectorXd& x) {
    double extra = 0.0;
    for (Eigen::Index i = 2; i < x.size(); ++i) extra += x[i] * x[i];
    return Eigen::Vector3d(0.3 + x[0], 0.5 + x[1] * x[1],
                           1.0 + 0.5 * std::sin(3.0 * x[0]) + 0.3 * x[1] + 0.4 * extra);
  };
  f.coefficients = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector3d c = a(x);
    Eigen::VectorXd p(4);
    p << 1.0, c[0], c[1], c[2];
    return p;
  };
  f.truth = [a](const Eigen::VectorXd& x) {
    const Eigen::Vector3d c = a(x);
    return c[0] > 0 && c[1] > 0 && c[2] > 0 && c[0] * c[1] > c[2];
  };
  return f;
}

/// The two-parameter families used by the tests and the benchmark.
inline std::vector<AnalyticFamily> AllFamilies2D() {
  return {Hurwitz3(), Hurwitz4(), SectorCubic(), DiskCubic(), BandSector(), Hurwitz4Shifted()};
}

}  // namespace clearance::poly::testing
