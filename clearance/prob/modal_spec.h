#pragma once
// The modal specification S_RGS / S_RSRA of seed 000 Eq. 19 for a longitudinal model with
// two oscillatory modes (short period and phugoid), and its check over critical vertices.

#include <vector>

#include <Eigen/Dense>

#include "clearance/results/records.h"

namespace clearance::prob {

/// A closed interval [lo, hi].
struct Range {
  double lo = 0.0;  ///< lower end
  double hi = 0.0;  ///< upper end
  /// Normalised margin min(x - lo, hi - x) / ((hi - lo) / 2): 1 at the centre, 0 on the
  /// boundary, negative outside (NaN maps to -inf).
  double Margin(double x) const;
};

/// Seed 000 Eq. 19. Frequencies in rad/s. Plain data; defaults are the paper's values.
struct ModalSpec {
  Range wn_sp{4.0, 6.0};       ///< short-period natural frequency (rad/s)
  Range zeta_sp{0.5, 0.9};     ///< short-period damping ratio
  Range wn_ph{1.0, 1.5};       ///< phugoid natural frequency (rad/s)
  Range zeta_ph{0.1, 0.3};     ///< phugoid damping ratio
  /// Largest spread of the short-period frequency over the critical vertices (RGS only;
  /// 0.45 = "+/-45 %"), see FrequencySpread, and of the phugoid frequency (0.20).
  double max_spread_sp = 0.45;
  double max_spread_ph = 0.20;
};

/// The "+/-" spread of Eq. 19 read as half the range relative to the mid-range frequency:
/// (w_hi - w_lo) / (w_hi + w_lo), i.e. every vertex lies within +/-spread of (w_hi + w_lo) / 2.
double FrequencySpread(double w_lo, double w_hi);

/// The two second-order factors of a quartic characteristic polynomial.
/// For a real pair {r1, r2} the factor s^2 - (r1 + r2) s + r1 r2 gives wn = sqrt(r1 r2) and
/// zeta = -(r1 + r2) / (2 wn) > 1 (stable) so margins stay continuous; when r1 r2 <= 0 (one
/// root unstable) wn = sqrt|r1 r2| and zeta = -1.
struct TwoModes {
  double wn_sp = 0.0;    ///< short-period (higher-frequency factor) natural frequency, rad/s
  double zeta_sp = 0.0;  ///< its damping ratio
  double wn_ph = 0.0;    ///< phugoid (lower-frequency factor) natural frequency, rad/s
  double zeta_ph = 0.0;  ///< its damping ratio
};

/// Eigenvalues of a 4x4 real matrix (Eigen's real Schur form, fixed size, no allocation).
Eigen::Vector4cd Eigenvalues4(const Eigen::Matrix4d& a);

/// Pairs four eigenvalues into two second-order modes: two complex pairs as they are; one
/// complex pair plus the two real roots; four real roots by ascending |lambda| (two smallest =
/// phugoid). The factor with the higher wn is the short period.
TwoModes PairModes(const Eigen::Vector4cd& lambda);

/// Verdict of Eq. 19 without the spread terms: pass when all four ranges hold; margin is the
/// smallest normalised range margin.
CriterionVerdict EvaluateModes(const ModalSpec& spec, const TwoModes& modes);

/// Verdict over a set of critical vertices: every vertex passes EvaluateModes and the
/// frequency spreads stay below the spec's limits; margin is the minimum of all margins
/// (spread margin = (limit - spread) / limit). Throws std::invalid_argument for an empty set.
CriterionVerdict EvaluateModesOverVertices(const ModalSpec& spec, const std::vector<TwoModes>& modes);

/// S_RGS for state feedback u = -K x on critical vertex models (A_i, b_i), 4 states and one
/// input. Copyable; operator() is const, allocation-free and thread-safe.
class ModalVertexCriterion {
 public:
  /// Throws std::invalid_argument unless every A is 4x4 and every b 4x1, and the list is non-empty.
  ModalVertexCriterion(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b,
                       ModalSpec spec);
  /// Verdict for the 1x4 gain k. Stops at the first failing vertex (its margin is returned,
  /// so for failing gains the margin is an upper bound of the all-vertex margin). Throws
  /// std::invalid_argument when k does not have 4 entries.
  CriterionVerdict operator()(const Eigen::MatrixXd& k) const;
  /// Number of vertices.
  int size() const { return static_cast<int>(a_.size()); }

 private:
  std::vector<Eigen::Matrix4d> a_;
  std::vector<Eigen::Vector4d> b_;
  ModalSpec spec_;
};

}  // namespace clearance::prob
