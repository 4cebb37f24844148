#include "clearance/lti/freq_response.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace clearance {
namespace {
// A pivot below this fraction of max(1, ||A||_1) means sI - A is singular to working precision.
constexpr double kPivotTol = 1e-14;
}  // namespace

FrequencyResponder::FrequencyResponder(const StateSpace& g) {
  const auto n = g.a.rows();
  if (g.a.cols() != n || g.b.rows() != n || g.c.cols() != n || g.d.rows() != g.c.rows() ||
      g.d.cols() != g.b.cols())
    throw std::invalid_argument("FrequencyResponder: inconsistent state-space dimensions");
  d_ = g.d;
  if (n == 0) {
    h_.resize(0, 0);
    qtb_.resize(0, g.b.cols());
    cq_.resize(g.c.rows(), 0);
    return;
  }
  Eigen::HessenbergDecomposition<Eigen::MatrixXd> hess(g.a);
  h_ = hess.matrixH();
  const Eigen::MatrixXd q = hess.matrixQ();
  qtb_ = q.transpose() * g.b;
  cq_ = g.c * q;
  scale_ = std::max(1.0, g.a.cwiseAbs().colwise().sum().maxCoeff());
}

void FrequencyResponder::SolveShiftedHessenberg(std::complex<double> s, Eigen::MatrixXcd* r) const {
  const int n = static_cast<int>(h_.rows());
  Eigen::MatrixXcd m = -h_.cast<std::complex<double>>();
  m.diagonal().array() += s;
  const double tol = kPivotTol * scale_;
  // Forward elimination: only row k+1 has a nonzero below the diagonal in column k.
  for (int k = 0; k + 1 < n; ++k) {
    if (std::abs(m(k + 1, k)) > std::abs(m(k, k))) {
      m.row(k).tail(n - k).swap(m.row(k + 1).tail(n - k));
      r->row(k).swap(r->row(k + 1));
    }
    if (std::abs(m(k, k)) <= tol)
      throw std::domain_error("FreqResponse: s is a pole (sI - A singular)");
    const std::complex<double> l = m(k + 1, k) / m(k, k);
    m.row(k + 1).tail(n - k - 1) -= l * m.row(k).tail(n - k - 1);
    m(k + 1, k) = 0.0;
    r->row(k + 1) -= l * r->row(k);
  }
  if (n > 0 && std::abs(m(n - 1, n - 1)) <= tol)
    throw std::domain_error("FreqResponse: s is a pole (sI - A singular)");
  // Back substitution on the upper-triangular result.
  for (int k = n - 1; k >= 0; --k) {
    if (k + 1 < n) r->row(k) -= m.row(k).tail(n - k - 1) * r->bottomRows(n - k - 1);
    r->row(k) /= m(k, k);
  }
}

Eigen::MatrixXcd FrequencyResponder::Eval(std::complex<double> s) const {
  Eigen::MatrixXcd x = qtb_.cast<std::complex<double>>();
  SolveShiftedHessenberg(s, &x);
  Eigen::MatrixXcd out = cq_.cast<std::complex<double>>() * x;
  out += d_.cast<std::complex<double>>();
  return out;
}

std::complex<double> FrequencyResponder::EvalEntry(std::complex<double> s, int output, int input) const {
  if (output < 0 || output >= num_outputs() || input < 0 || input >= num_inputs())
    throw std::out_of_range("FrequencyResponder::EvalEntry: channel (" + std::to_string(output) + ", " +
                            std::to_string(input) + ") out of range");
  Eigen::MatrixXcd x = qtb_.col(input).cast<std::complex<double>>();
  SolveShiftedHessenberg(s, &x);
  return (cq_.row(output).cast<std::complex<double>>() * x)(0, 0) + d_(output, input);
}

Eigen::MatrixXcd FreqResponse(const StateSpace& g, std::complex<double> s) {
  return FrequencyResponder(g).Eval(s);
}

std::vector<Eigen::MatrixXcd> FreqResponse(const StateSpace& g, const std::vector<double>& w_rad_s) {
  FrequencyResponder fr(g);
  std::vector<Eigen::MatrixXcd> out;
  out.reserve(w_rad_s.size());
  for (double w : w_rad_s) out.push_back(fr.EvalJw(w));
  return out;
}

Eigen::VectorXd SingularValues(const StateSpace& g, double w_rad_s) {
  const Eigen::MatrixXcd h = FrequencyResponder(g).EvalJw(w_rad_s);
  if (h.size() == 0) return Eigen::VectorXd();
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(h).singularValues();
}

double MaxSingularValue(const StateSpace& g, double w_rad_s) {
  const Eigen::VectorXd sv = SingularValues(g, w_rad_s);
  return sv.size() ? sv(0) : 0.0;
}

std::vector<double> LogSpace(double w_min, double w_max, int n) {
  if (!(w_min > 0.0) || !(w_max > w_min) || n < 2 || !std::isfinite(w_max))
    throw std::invalid_argument("LogSpace: need 0 < w_min < w_max (finite) and n >= 2");
  std::vector<double> out(static_cast<size_t>(n));
  const double l0 = std::log10(w_min), l1 = std::log10(w_max);
  for (int i = 0; i < n; ++i) out[static_cast<size_t>(i)] = std::pow(10.0, l0 + (l1 - l0) * i / (n - 1));
  out.front() = w_min;
  out.back() = w_max;
  return out;
}

}  // namespace clearance
