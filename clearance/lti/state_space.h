#pragma once
// Continuous-time LTI state-space system  dx/dt = A x + B u,  y = C x + D u.

#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace clearance {

/// A continuous-time state-space system with named states, inputs and outputs.
/// Copyable and movable; a plain value type. Dimensions are checked by Validate().
struct StateSpace {
  Eigen::MatrixXd a;  ///< n x n state matrix
  Eigen::MatrixXd b;  ///< n x m input matrix
  Eigen::MatrixXd c;  ///< p x n output matrix
  Eigen::MatrixXd d;  ///< p x m feedthrough matrix
  std::vector<std::string> state_names;   ///< n names (may be empty: then x0, x1, ...)
  std::vector<std::string> input_names;   ///< m names (may be empty: then u0, u1, ...)
  std::vector<std::string> output_names;  ///< p names (may be empty: then y0, y1, ...)

  /// Number of states n.
  int num_states() const { return static_cast<int>(a.rows()); }
  /// Number of inputs m.
  int num_inputs() const { return static_cast<int>(b.cols()); }
  /// Number of outputs p.
  int num_outputs() const { return static_cast<int>(c.rows()); }

  /// Throws std::invalid_argument when dimensions disagree, a name list has the wrong
  /// length, or any entry is not finite. Fills empty name lists with defaults.
  void Validate();

  /// Index of the named input; throws std::out_of_range when absent.
  int InputIndex(const std::string& name) const;
  /// Index of the named output; throws std::out_of_range when absent.
  int OutputIndex(const std::string& name) const;
  /// Index of the named state; throws std::out_of_range when absent.
  int StateIndex(const std::string& name) const;
};

}  // namespace clearance
