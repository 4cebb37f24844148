#include "clearance/models/fast_evaluator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearance::models {
namespace {

// Eigenvalues of a fixed-size matrix (Eigen real Schur, no heap allocation) and their summary.
template <int N>
ModalEvaluation<N> Analyse(const Eigen::Matrix<double, N, N>& a) {
  Eigen::EigenSolver<Eigen::Matrix<double, N, N>> es(a, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) throw std::runtime_error("fast evaluator: QR iteration did not converge");
  const Eigen::Matrix<std::complex<double>, N, 1> lambda = es.eigenvalues();
  ModalEvaluation<N> r;
  for (int i = 0; i < N; ++i) r.poles[static_cast<std::size_t>(i)] = lambda(i);
  r.summary = ClassifyLongitudinal(lambda);
  return r;
}

}  // namespace

LongitudinalModes SummarizeModes(const Mode* modes, int n) noexcept {
  LongitudinalModes s;
  s.max_real = -std::numeric_limits<double>::infinity();
  bool sp = false, ph = false;
  for (int i = 0; i < n; ++i) {
    const Mode& m = modes[i];
    const double re = m.eigenvalue.real();
    if (re >= 0.0) ++s.num_unstable;
    if (re > s.max_real) s.max_real = re;
    if (m.zeta < s.min_zeta) s.min_zeta = m.zeta;
    if (m.eigenvalue.imag() > 0.0 && m.kind == ModeKind::kShortPeriod) {
      s.wn_sp = m.wn_rad_s;
      s.zeta_sp = m.zeta;
      sp = true;
    }
    if (m.eigenvalue.imag() > 0.0 && m.kind == ModeKind::kPhugoid) {
      s.wn_ph = m.wn_rad_s;
      s.zeta_ph = m.zeta;
      ph = true;
    }
  }
  s.classical = sp && ph;
  return s;
}

Mh1000FastEvaluator::Mh1000FastEvaluator(std::shared_ptr<const Mh1000Model> model, const Eigen::RowVector4d& k)
    : model_(std::move(model)), k_(k) {
  if (!model_) throw std::invalid_argument("Mh1000FastEvaluator: model is null");
  if (!k_.allFinite()) throw std::invalid_argument("Mh1000FastEvaluator: gain K is not finite");
}

Eigen::Matrix4d Mh1000FastEvaluator::ClosedLoopA(const double* p) const noexcept {
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  model_->Matrices(p, &a, &b);
  a.noalias() -= b * k_;
  return a;
}

ModalEvaluation<4> Mh1000FastEvaluator::Evaluate(const double* p) const {
  return Analyse<4>(ClosedLoopA(p));
}

QtwFastEvaluator::QtwFastEvaluator(std::shared_ptr<const QtwModel> model, const PiRateScasConfig& scas)
    : model_(std::move(model)), schedule_(scas) {
  if (!model_) throw std::invalid_argument("QtwFastEvaluator: model is null");
  const auto find = [](const std::vector<std::string>& names, const std::string& n, const char* what) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == n) return static_cast<int>(i);
    }
    throw std::invalid_argument(std::string("QtwFastEvaluator: QTW has no ") + what + " '" + n + "'");
  };
  attitude_ = find(model_->data().state_names, scas.attitude_output, "state");
  rate_ = find(model_->data().state_names, scas.rate_output, "state");
  num_effectors_ = static_cast<int>(scas.effectors.size());
  for (int j = 0; j < num_effectors_; ++j) {
    effectors_[static_cast<std::size_t>(j)] = find(model_->data().input_names, scas.effectors[static_cast<std::size_t>(j)], "input");
  }
  if ((!scas.schedule_parameter.empty() && scas.schedule_parameter != "tilt_deg") ||
      (!scas.flag_parameter.empty() && scas.flag_parameter != "clean")) {
    throw std::invalid_argument("QtwFastEvaluator: the law must be scheduled on tilt_deg / clean");
  }
}

Eigen::Matrix<double, 8, 8> QtwFastEvaluator::ClosedLoopA(const double* p) const noexcept {
  Eigen::Matrix<double, 7, 7> a;
  Eigen::Matrix<double, 7, 3> b;
  model_->Matrices(p, &a, &b);
  const PiRateGains g = schedule_.At(p[QtwModel::kTilt], p[QtwModel::kClean] > 0.5);
  // Same algebra as PiRateScas::Close with C = I: u_j = k_p (cmd - theta) + k_i xi + k_rate_j q.
  Eigen::Matrix<double, 7, 1> b_sum = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 7, 1> b_rate = Eigen::Matrix<double, 7, 1>::Zero();
  for (int j = 0; j < num_effectors_; ++j) {
    const auto col = b.col(effectors_[static_cast<std::size_t>(j)]);
    b_sum += col;
    b_rate += PiRateEffector(g, j, 0.0, 1.0) * col;
  }
  Eigen::Matrix<double, 8, 8> acl;
  acl.topLeftCorner<7, 7>() = a;
  acl.block<7, 1>(0, rate_) += b_rate;
  acl.block<7, 1>(0, attitude_) -= PiRateUcas(g, 1.0, 0.0, 0.0) * b_sum;
  acl.block<7, 1>(0, 7) = PiRateUcas(g, 0.0, 1.0, 0.0) * b_sum;
  acl.row(7).setZero();
  acl(7, attitude_) = -1.0;
  return acl;
}

ModalEvaluation<8> QtwFastEvaluator::Evaluate(const double* p) const {
  return Analyse<8>(ClosedLoopA(p));
}

}  // namespace clearance::models
