#pragma once
// Exact zero-order-hold discretisation and time-domain simulation.
// ZOH: expm([[A B],[0 0]] dt) = [[Ad Bd],[0 I]] (Van Loan, "Computing integrals involving the
// matrix exponential", IEEE TAC 23(3), 1978), the exponential by scaling and squaring with
// Pade approximants (Higham, SIAM J. Matrix Anal. Appl. 26(4), 2005) from Eigen's
// unsupported MatrixFunctions module. Accurate to a few ulps times the condition of expm.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearance {

/// A discrete-time state-space system x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k],
/// sampled every dt_s seconds. A plain copyable value type.
struct DiscreteStateSpace {
  Eigen::MatrixXd a;  ///< n x n
  Eigen::MatrixXd b;  ///< n x m
  Eigen::MatrixXd c;  ///< p x n
  Eigen::MatrixXd d;  ///< p x m
  double dt_s = 0.0;  ///< sample period (s), > 0
  std::vector<std::string> state_names;   ///< n names
  std::vector<std::string> input_names;   ///< m names
  std::vector<std::string> output_names;  ///< p names

  /// Number of states n.
  int num_states() const { return static_cast<int>(a.rows()); }
  /// Number of inputs m.
  int num_inputs() const { return static_cast<int>(b.cols()); }
  /// Number of outputs p.
  int num_outputs() const { return static_cast<int>(c.rows()); }
};

/// Sampled trajectory; row k is sample k at time t_s(k).
struct Trajectory {
  Eigen::VectorXd t_s;  ///< sample times (s), k * dt
  Eigen::MatrixXd x;    ///< samples x states
  Eigen::MatrixXd y;    ///< samples x outputs
};

/// Exact ZOH equivalent of g with sample period dt_s (s). Names are copied.
/// Throws std::invalid_argument unless dt_s is finite and > 0 and g's dimensions agree.
DiscreteStateSpace DiscretizeZoh(const StateSpace& g, double dt_s);

/// Simulates the discrete system for u.rows() samples (u: samples x inputs) from x0 (empty =
/// zero). Throws std::invalid_argument on size mismatch.
Trajectory Simulate(const DiscreteStateSpace& g, const Eigen::MatrixXd& u,
                    const Eigen::VectorXd& x0 = Eigen::VectorXd());

/// Simulates the continuous system exactly for inputs held constant between samples
/// (ZOH on the samples of u, period dt_s). Throws as DiscretizeZoh and Simulate.
Trajectory Simulate(const StateSpace& g, double dt_s, const Eigen::MatrixXd& u,
                    const Eigen::VectorXd& x0 = Eigen::VectorXd());

/// Unit step on input `input` for num_samples samples (t = 0 .. (num_samples-1) dt), zero state.
/// Throws std::invalid_argument on a bad input index or num_samples < 1.
Trajectory Step(const DiscreteStateSpace& g, int num_samples, int input = 0);
/// Unit step of the continuous system, exact at the samples. Throws as DiscretizeZoh and Step.
Trajectory Step(const StateSpace& g, double dt_s, int num_samples, int input = 0);

}  // namespace clearance
