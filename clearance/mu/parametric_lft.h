#pragma once
// Real parametric uncertainty as an LFT with repeated real scalars (seed 004 sec. II):
// A_cl(delta) = A_cl0 + sum_i delta_i N_i with N_i = L_i R_i (rank r_i) gives
// M(s) = R (sI - A_cl0)^-1 L and Delta = diag(delta_i I_{r_i}). N_i are central differences of
// A(p) - B(p) K over the half-width of parameter i: exact where A, B are affine in p, a
// linearisation otherwise (affinity_error reports which).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"
#include "clearance/mu/band_certificate.h"
#include "clearance/mu/block_structure.h"
#include "clearance/mu/skewed_mu.h"
#include "clearance/mu/sweep.h"

namespace clearance::mu {

/// Fills A(p), B(p) for a full parameter vector p.
using PlantMatrices = std::function<void(const std::vector<double>& p, Eigen::MatrixXd* a, Eigen::MatrixXd* b)>;

/// The LFT of a state-feedback loop u = -K x with normalised parameters p_i = p0_i + h_i delta_i.
struct ParametricLft {
  StateSpace m;                       ///< M(s): inputs w (Delta outputs), outputs z (Delta inputs)
  BlockStructure structure;           ///< one real scalar block per uncertain parameter, size r_i
  std::vector<std::string> names;     ///< uncertain parameter names
  std::vector<int> index;             ///< their indices in the full parameter vector
  std::vector<double> nominal;        ///< p0 of the uncertain parameters
  std::vector<double> half_width;     ///< h_i
  std::vector<double> affinity_error; ///< ||A_cl(p0 + h e_i) - A_cl0 - N_i|| / ||N_i|| (0: exactly affine)
  Eigen::MatrixXd a_cl_nominal;       ///< A_cl0
  std::vector<Eigen::MatrixXd> directions;  ///< N_i
};

/// Builds the LFT. `p0` is the full nominal vector, `index`/`half_width`/`names` select the
/// uncertain parameters. Throws std::invalid_argument on size mismatches or h_i <= 0.
ParametricLft BuildStateFeedbackLft(const PlantMatrices& ab, const std::vector<double>& p0,
                                    const std::vector<int>& index, const std::vector<double>& half_width,
                                    const std::vector<std::string>& names, const Eigen::MatrixXd& k_gain);

/// A_cl at normalised parameters delta (affine model).
Eigen::MatrixXd ClosedLoopAt(const ParametricLft& lft, const std::vector<double>& delta);

/// Robust-stability mu analysis of a parametric LFT. Plain value type.
struct ParametricMuReport {
  std::vector<std::string> names;    ///< parameter names
  std::vector<double> sensitivity;   ///< mu-sensitivity of each parameter (seed 004 eq. 4)
  double mu_upper = 0.0;             ///< peak upper bound over frequency
  double mu_lower = 0.0;             ///< lower bound at the peak frequency
  double peak_w_rad_s = 0.0;         ///< peak frequency, rad/s
  /// mu(M(j w)) <= mu_upper_certified at EVERY w of [w_min, w_max], not only on the grid
  /// (CertifyMuOnBand from the sweep's scalings; +inf when an interval could not be covered).
  double mu_upper_certified = 0.0;
  int certificate_splits = 0;        ///< grid intervals bisected by the certificate (anchors added)
  int certificate_reoptimised = 0;   ///< anchors the certificate re-optimised
  double stability_margin = 0.0;     ///< 1 / mu_upper_certified: guaranteed box scaling (0: none)
  std::vector<double> worst_delta;   ///< normalised worst-case parameters (det(I - M Delta) = 0)
};

/// Skewed-mu analysis with a fixed/free split (seed 004 Table I/II). Plain value type.
struct SkewedMuReport {
  std::vector<std::string> fixed;    ///< parameters kept at |delta| <= 1
  std::vector<std::string> free;     ///< parameters whose range is scaled
  double nu_upper = 0.0;             ///< peak over frequency of the nu upper bound
  double nu_lower = 0.0;             ///< nu lower bound at that frequency
  double w_rad_s = 0.0;              ///< frequency of the peak, rad/s
  double allowable_scaling = 0.0;    ///< 1 / nu_upper: free ranges may grow by this factor (certified)
  double destabilising_scaling = 0.0;  ///< 1 / nu_lower: a destabilising combination exists at this scaling
  std::vector<double> worst_delta;   ///< normalised worst-case combination (Table II row), all parameters
};

/// mu sweep, peak bounds, worst case and mu-sensitivities (perturbation eps, seed 004 uses 0.1).
/// Throws as MuSweep.
ParametricMuReport AnalyseParametricLft(const ParametricLft& lft, const SweepOptions& opt, double eps = 0.1);

/// Skewed mu over frequency: nu upper bound on the grid (golden refinement of the peak), then the
/// lower bound and worst-case combination at the peak. free_names names the free parameters.
/// Throws std::invalid_argument on an unknown name or when no parameter is free.
SkewedMuReport SkewedParametricLft(const ParametricLft& lft, const std::vector<std::string>& free_names,
                                   const SweepOptions& opt);

}  // namespace clearance::mu
