#pragma once
// Small helpers shared by the LTI unit tests.

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearance::testing {

/// A validated StateSpace from its four matrices.
inline StateSpace Ss(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                     const Eigen::MatrixXd& d) {
  StateSpace g;
  g.a = a;
  g.b = b;
  g.c = c;
  g.d = d;
  g.Validate();
  return g;
}

/// First-order lag k / (s + a) in state-space form.
inline StateSpace Lag(double k, double a) {
  return Ss(Eigen::MatrixXd::Constant(1, 1, -a), Eigen::MatrixXd::Constant(1, 1, k),
            Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Zero(1, 1));
}

/// Second-order system wn^2 * gain / (s^2 + 2 zeta wn s + wn^2) in companion form.
inline StateSpace SecondOrder(double wn, double zeta, double gain = 1.0) {
  Eigen::MatrixXd a(2, 2), b(2, 1), c(1, 2);
  a << 0, 1, -wn * wn, -2 * zeta * wn;
  b << 0, 1;
  c << gain * wn * wn, 0;
  return Ss(a, b, c, Eigen::MatrixXd::Zero(1, 1));
}

/// A random system with a fixed seed (entries uniform in [-1, 1], A shifted to be stable).
inline StateSpace RandomSystem(int n, int m, int p, unsigned seed, bool with_d = true) {
  std::srand(seed);
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n) - 2.0 * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd d = with_d ? Eigen::MatrixXd(Eigen::MatrixXd::Random(p, m)) : Eigen::MatrixXd::Zero(p, m);
  return Ss(a, Eigen::MatrixXd::Random(n, m), Eigen::MatrixXd::Random(p, n), d);
}

}  // namespace clearance::testing
