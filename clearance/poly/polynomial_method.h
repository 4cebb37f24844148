#pragma once
// The polynomial clearance method of seed 001 (Corraro, De Lellis, Giovannini, Marrone): Procedure 1
// (adaptive partition of the normalised box with affine least-squares fits of the characteristic
// polynomial coefficients) and Procedure 2 (per box, exact zero exclusion of the affine family on
// the boundary of D, then one root check at the centre), plus validation of every cleared box
// against the true coefficient function: no evaluated point of the run that lies in a cleared
// (closed) box is outside D or undefined.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/poly/zero_exclusion.h"
#include "clearance/results/parameter_space.h"
#include "clearance/results/records.h"  // D regions (geometry::, re-exported in poly::)

namespace clearance::poly {

/// Characteristic-polynomial coefficients at a parameter vector (original units), descending
/// powers, length n + 1, same n at every point; a leading coefficient other than 1 is divided out.
/// A point where the model is undefined (e.g. no trim) throws std::domain_error or returns
/// non-finite values; any other exception propagates out of RunPolynomialMethod.
using CoefficientFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd& params)>;

// The uncertain parameters are the shared results::ParameterSpace (results/parameter_space.h);
// the method maps its box [BoxLower(), BoxUpper()] in original units.

/// Throws std::invalid_argument (naming the field) unless 1 <= k <= 10 and every parameter's box
/// [BoxLo, BoxHi] is finite with lower < upper.
void ValidateBox(const results::ParameterSpace& space);

/// Tuning of the method. Sizes are fractions of the unit (normalised) range. Plain config struct.
struct PolynomialOptions {
  double eps1 = 0.0313;   ///< Procedure 1 stops splitting boxes of this size (seed: 1/32)
  double d_eps = 0.04;    ///< Procedure 1 splits boxes whose relative fit error exceeds this
  double eps2 = 0.0156;   ///< Procedure 2 resolution: smaller undecided boxes are undetermined
  double boundary_shift = 0.25;   ///< beyond seed: a box that straddles the D boundary and is
                                  ///< not smaller than eps1 is refitted from its own vertices and
                                  ///< centre while its fit's estimated boundary shift (D margin
                                  ///< error over margin slope at the fit points) exceeds this
                                  ///< many eps2
  int undetermined_levels = 2;    ///< beyond seed: undetermined boxes are split this many more
                                  ///< levels on the affine fit alone (no evaluations), so the
                                  ///< centre margins give a finer map verdict; they stay
                                  ///< undetermined. Applied for k <= 2; at most 1 for k = 3; 0 above
  double rouche_ratio = 0.5;      ///< beyond seed: Procedure 1 also keeps a box whose fit error
                                  ///< exceeds d_eps when, at each of its evaluated fit points,
                                  ///< |fit - true| <= this times |true| on the D boundary
                                  ///< (Rouche: the fit cannot move a root across it there);
                                  ///< 0: off (the seed's d_eps test alone)
  bool anisotropic = true;        ///< beyond seed: Procedure 1 splits only the axes along which
                                  ///< the coefficients' second difference at the edge midpoints
                                  ///< exceeds d_eps / 2 (all axes when none does); false: the
                                  ///< seed's bisection of every axis
  bool boundary_slicing = true;   ///< beyond seed: Procedure 2 cuts a box that straddles the
                                  ///< D boundary (on a fit within boundary_shift) at the fitted
                                  ///< boundary, into slabs that cond() decides (cut at
                                  ///< multiples of eps2 / 2) and the undecided rest, instead
                                  ///< of bisecting
  bool local_map_refit = true;    ///< beyond seed: undetermined boxes take their map margin
                                  ///< from a local least-squares fit to the evaluated points
                                  ///< within eps1 of them (no evaluations)
  bool validate_cleared = true;   ///< check cleared boxes on the true model (beyond seed)
  double min_cleared_side = 1.0;  ///< beyond seed, in units of eps1: a cleared candidate (after
                                  ///< uniting) whose longest side is at most this is reported
                                  ///< undetermined with its fit margin instead of being
                                  ///< validated (such boxes only occur along the D boundary);
                                  ///< 0: every candidate is validated
  bool merge_cleared = true;      ///< unite cleared candidates that share a whole face
                                  ///< (repeatedly) before validating them
  int validation_interior_points = 1;  ///< interior points per cleared box larger than eps1,
                                       ///< 0 .. 2^k; points of the run already strictly inside
                                       ///< the box count, the rest are quarter points
  double validation_affine_error = 0.005;  ///< no interior points for a box whose own fit
                                           ///< (its vertices, centre and evaluated edge
                                           ///< midpoints) has at most this relative error
  int max_evaluations = 1000000;       ///< evaluation budget; beyond it points count as undefined
};

// A box's verdict is the results vocabulary's BoxLabel (clearance/results/records.h).

/// One final box. Plain value type.
struct ResultBox {
  Eigen::VectorXd lower;      ///< k, original units
  Eigen::VectorXd upper;      ///< k, original units
  BoxLabel label = BoxLabel::kUndetermined;
  double centre_margin = 0.0;      ///< D margin of the worst root at the centre (region units)
  bool centre_margin_true = false; ///< margin from the true model (else from the affine fit)
  double fit_error = 0.0;          ///< relative error of the affine fit used for the box [-]
                                   ///< (the largest of its parts' for a united cleared box)
  std::vector<int> levels;         ///< k, side of axis i is in (2^-(levels[i]+1), 2^-levels[i]]
                                   ///< of its normalised range (= 2^-levels[i] for a dyadic side;
                                   ///< boundary slices and united boxes need not be dyadic)
  int depth = 0;                   ///< the largest of levels (the shortest side <= 2^-depth)
  double volume_fraction = 0.0;    ///< volume as a fraction of the parameter box [-]
  bool validated = false;          ///< cleared and checked on the true model

  /// Volume as a fraction of the parameter box (the product of the normalised sides).
  double VolumeFraction() const { return volume_fraction; }
};

/// One evaluation of the coefficient function. Plain value type.
struct EvaluatedPoint {
  Eigen::VectorXd params;        ///< k, original units
  Eigen::VectorXd coefficients;  ///< n + 1, monic, descending; empty when undefined
  bool defined = false;          ///< the model could be evaluated
  bool in_d = false;             ///< every root of the true polynomial inside D
  double margin = 0.0;           ///< D margin of the worst root (-inf when undefined)
  bool for_validation = false;   ///< first requested by the validation of a cleared box
};

/// Everything the method produced. Plain value type.
struct PolynomialResult {
  results::ParameterSpace space;        ///< the parameters whose box was analysed
  std::vector<ResultBox> boxes;         ///< disjoint boxes covering the space
  std::vector<EvaluatedPoint> points;   ///< every model evaluation, in order
  int evaluations = 0;                  ///< calls of the coefficient function (= points.size())
  int fit_evaluations = 0;              ///< of which for Procedure 1 / refits
  int refit_evaluations = 0;            ///< of fit_evaluations: boundary / validation refits
  int validation_evaluations = 0;       ///< of which first asked for by validation
  int validation_interior_evaluations = 0;  ///< of validation_evaluations: interior points
  int partition_boxes = 0;              ///< leaves of Procedure 1
  int validation_failures = 0;          ///< cleared candidates rejected by the true model
  bool budget_exhausted = false;        ///< max_evaluations was reached

  /// Normalised volume fraction of boxes with this label.
  double Fraction(BoxLabel label) const;
  /// The box containing params (original units; half-open except at the upper bound), or
  /// nullptr when params is outside the space.
  const ResultBox* Find(const Eigen::VectorXd& params) const;
  /// Boxes meeting the 2-D slice through `at` spanned by axes axis_x, axis_y (other coordinates
  /// fixed at at[i]). Throws std::out_of_range for a bad axis or std::invalid_argument for size.
  std::vector<ResultBox> Slice(int axis_x, int axis_y, const Eigen::VectorXd& at) const;
};

/// Runs Procedures 1 and 2 and the validation. Throws std::invalid_argument for a bad space or
/// options (naming the field) and std::runtime_error when the polynomial degree changes.
PolynomialResult RunPolynomialMethod(const CoefficientFunction& coefficients,
                                     const results::ParameterSpace& space, const DRegion& region,
                                     const PolynomialOptions& options = {});

}  // namespace clearance::poly
