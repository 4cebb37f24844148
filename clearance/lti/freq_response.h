#pragma once
// Frequency response G(s) = C (sI - A)^-1 B + D of a state-space system.
// Method: one Hessenberg reduction A = Q H Q^T (Householder), then per frequency an O(n^2)
// Gaussian elimination with partial pivoting on the Hessenberg matrix (sI - H) — Laub,
// "Efficient multivariable frequency response computations", IEEE TAC 26(2), 1981.
// Never forms an inverse.

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearance {

/// Evaluates G(s) of one system at many points. Construction costs O(n^3) once; each Eval costs
/// O(n^2 (m + p)). Copyable and movable; holds its own copy of the reduced matrices.
class FrequencyResponder {
 public:
  /// Reduces g.a to Hessenberg form. Throws std::invalid_argument when g's dimensions disagree.
  explicit FrequencyResponder(const StateSpace& g);

  /// G(s) (outputs x inputs, complex). Throws std::domain_error when sI - A is singular to
  /// working precision (s is a pole).
  Eigen::MatrixXcd Eval(std::complex<double> s) const;
  /// G(j w) with w in rad/s. Throws as Eval.
  Eigen::MatrixXcd EvalJw(double w_rad_s) const { return Eval({0.0, w_rad_s}); }
  /// Entry (output i, input j) of G(s) only. Throws std::out_of_range on bad indices,
  /// std::domain_error as Eval.
  std::complex<double> EvalEntry(std::complex<double> s, int output, int input) const;

  /// Number of outputs p.
  int num_outputs() const { return static_cast<int>(cq_.rows()); }
  /// Number of inputs m.
  int num_inputs() const { return static_cast<int>(qtb_.cols()); }

 private:
  // Solves (sI - H) X = R in place (R overwritten by X). Throws std::domain_error if singular.
  void SolveShiftedHessenberg(std::complex<double> s, Eigen::MatrixXcd* r) const;

  Eigen::MatrixXd h_;    ///< Hessenberg form of A
  Eigen::MatrixXd qtb_;  ///< Q^T B
  Eigen::MatrixXd cq_;   ///< C Q
  Eigen::MatrixXd d_;    ///< D
  double scale_ = 1.0;   ///< max(1, ||A||_1), for the singularity test
};

/// G(s) at one complex point. Throws std::domain_error when s is a pole.
Eigen::MatrixXcd FreqResponse(const StateSpace& g, std::complex<double> s);
/// G(j w) for every w (rad/s) in w_rad_s. Throws std::domain_error when some j w is a pole.
std::vector<Eigen::MatrixXcd> FreqResponse(const StateSpace& g, const std::vector<double>& w_rad_s);
/// Singular values of G(j w), descending. Throws std::domain_error when j w is a pole.
Eigen::VectorXd SingularValues(const StateSpace& g, double w_rad_s);
/// Largest singular value of G(j w). Throws std::domain_error when j w is a pole.
double MaxSingularValue(const StateSpace& g, double w_rad_s);
/// n logarithmically spaced frequencies from w_min to w_max inclusive (rad/s).
/// Throws std::invalid_argument unless 0 < w_min < w_max and n >= 2.
std::vector<double> LogSpace(double w_min, double w_max, int n);

}  // namespace clearance
