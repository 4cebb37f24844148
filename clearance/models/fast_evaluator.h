#pragma once
// Hot-path closed-loop evaluators: parameters -> closed-loop A (fixed-size Eigen) -> eigenvalues
// -> modal classification, with no heap allocation per evaluation. Used by Monte Carlo methods;
// results equal model.Linearize + Close + clearance::Modes up to rounding.

#include <array>
#include <memory>

#include <Eigen/Dense>

#include "clearance/lti/modal.h"
#include "clearance/models/mh1000_model.h"
#include "clearance/models/modal_summary.h"
#include "clearance/models/pi_rate_law.h"
#include "clearance/models/qtw_model.h"

namespace clearance::models {

/// Modal result of one fast evaluation. Plain value type.
template <int N>
struct ModalEvaluation {
  std::array<std::complex<double>, N> poles;  ///< closed-loop eigenvalues (Eigen real Schur order), rad/s
  LongitudinalModes summary;                  ///< stability, short period, phugoid (ClassifyLongitudinal)
};

/// Summary of modes classified by clearance::ClassifyModes (short period / phugoid from their kinds).
LongitudinalModes SummarizeModes(const Mode* modes, int n) noexcept;

/// MH1000 with full-state feedback u = -K x. Immutable, thread-safe (Evaluate is const).
class Mh1000FastEvaluator {
 public:
  /// K is 1x4 over [V alpha q theta]. Throws std::invalid_argument when model is null or K not finite.
  Mh1000FastEvaluator(std::shared_ptr<const Mh1000Model> model, const Eigen::RowVector4d& k);
  /// Closed-loop A - B K at p (16 SI parameters in Mh1000Model order; not validated).
  Eigen::Matrix4d ClosedLoopA(const double* p) const noexcept;
  /// Closed loop, eigenvalues and modes at p (not validated). No heap allocation.
  /// Throws std::runtime_error only if the QR iteration fails to converge.
  ModalEvaluation<4> Evaluate(const double* p) const;

 private:
  std::shared_ptr<const Mh1000Model> model_;
  Eigen::RowVector4d k_;
};

/// QTW with a PI+rate law (closed-loop state: 7 plant states + integrator). Immutable, thread-safe.
class QtwFastEvaluator {
 public:
  /// Throws std::invalid_argument when model is null or the law names channels the QTW lacks.
  QtwFastEvaluator(std::shared_ptr<const QtwModel> model, const PiRateScasConfig& scas);
  /// Closed-loop A at p (QtwModel parameter order; not validated). Real-time safe.
  Eigen::Matrix<double, 8, 8> ClosedLoopA(const double* p) const noexcept;
  /// Closed loop, eigenvalues and modes at p (not validated). No heap allocation.
  ModalEvaluation<8> Evaluate(const double* p) const;

 private:
  std::shared_ptr<const QtwModel> model_;
  PiRateSchedule schedule_;
  int attitude_ = 3;  ///< state index of theta (C = I)
  int rate_ = 2;      ///< state index of q
  std::array<int, kMaxEffectors> effectors_{};
  int num_effectors_ = 0;
};

}  // namespace clearance::models
