#include "clearance/lti/discretize.h"

#include <cmath>
#include <stdexcept>

#include <unsupported/Eigen/MatrixFunctions>

namespace clearance {

DiscreteStateSpace DiscretizeZoh(const StateSpace& g, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0))
    throw std::invalid_argument("DiscretizeZoh: dt_s must be finite and > 0");
  const Eigen::Index n = g.a.rows(), m = g.b.cols();
  if (g.a.cols() != n || g.b.rows() != n || g.c.cols() != n || g.d.rows() != g.c.rows() || g.d.cols() != m)
    throw std::invalid_argument("DiscretizeZoh: inconsistent state-space dimensions");
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = g.a * dt_s;
  aug.topRightCorner(n, m) = g.b * dt_s;
  DiscreteStateSpace out;
  if (n > 0) {
    const Eigen::MatrixXd e = aug.exp();
    out.a = e.topLeftCorner(n, n);
    out.b = e.topRightCorner(n, m);
  } else {
    out.a.resize(0, 0);
    out.b.resize(0, m);
  }
  out.c = g.c;
  out.d = g.d;
  out.dt_s = dt_s;
  out.state_names = g.state_names;
  out.input_names = g.input_names;
  out.output_names = g.output_names;
  return out;
}

Trajectory Simulate(const DiscreteStateSpace& g, const Eigen::MatrixXd& u, const Eigen::VectorXd& x0) {
  const Eigen::Index n = g.a.rows(), samples = u.rows();
  if (u.cols() != g.b.cols())
    throw std::invalid_argument("Simulate: u has " + std::to_string(u.cols()) + " columns, system has " +
                                std::to_string(g.b.cols()) + " inputs");
  if (x0.size() != 0 && x0.size() != n)
    throw std::invalid_argument("Simulate: x0 has " + std::to_string(x0.size()) + " entries, system has " +
                                std::to_string(n) + " states");
  Trajectory tr;
  tr.t_s.resize(samples);
  tr.x.resize(samples, n);
  tr.y.resize(samples, g.c.rows());
  Eigen::VectorXd x = x0.size() ? x0 : Eigen::VectorXd::Zero(n);
  Eigen::VectorXd xn(n);
  for (Eigen::Index k = 0; k < samples; ++k) {
    tr.t_s(k) = static_cast<double>(k) * g.dt_s;
    tr.x.row(k) = x.transpose();
    tr.y.row(k).noalias() = (g.c * x + g.d * u.row(k).transpose()).transpose();
    xn.noalias() = g.a * x;
    xn.noalias() += g.b * u.row(k).transpose();
    x.swap(xn);
  }
  return tr;
}

Trajectory Simulate(const StateSpace& g, double dt_s, const Eigen::MatrixXd& u, const Eigen::VectorXd& x0) {
  return Simulate(DiscretizeZoh(g, dt_s), u, x0);
}

Trajectory Step(const DiscreteStateSpace& g, int num_samples, int input) {
  if (num_samples < 1) throw std::invalid_argument("Step: num_samples must be >= 1");
  if (input < 0 || input >= g.num_inputs())
    throw std::invalid_argument("Step: input index " + std::to_string(input) + " out of range");
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(num_samples, g.num_inputs());
  u.col(input).setOnes();
  return Simulate(g, u);
}

Trajectory Step(const StateSpace& g, double dt_s, int num_samples, int input) {
  return Step(DiscretizeZoh(g, dt_s), num_samples, input);
}

}  // namespace clearance
