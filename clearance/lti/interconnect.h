#pragma once
// Interconnections of state-space systems: series, parallel, feedback, linear fractional
// transformations and block-diagonal append. All results are new StateSpace values with
// names carried over (states of the first operand first).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/lti/state_space.h"

namespace clearance {

/// Sign of the feedback path: u = r - K y (kNegative) or u = r + K y (kPositive).
enum class FeedbackSign { kNegative = -1, kPositive = 1 };

/// A static gain y = D u as a state-space system with no states. Names optional.
/// Throws std::invalid_argument when a name list has the wrong length or D is not finite.
StateSpace StaticGain(const Eigen::MatrixXd& d, std::vector<std::string> input_names = {},
                      std::vector<std::string> output_names = {});

/// Series connection y = G2 (G1 u): g1's outputs drive g2's inputs. Inputs of g1, outputs of g2,
/// states [x1; x2]. Throws std::invalid_argument when g1 outputs != g2 inputs.
StateSpace Series(const StateSpace& g1, const StateSpace& g2);

/// Parallel connection y = G1 u + sign * G2 u (sign +1 or -1). Inputs/outputs named as g1.
/// Throws std::invalid_argument on dimension mismatch or a sign other than +-1.
StateSpace Parallel(const StateSpace& g1, const StateSpace& g2, int sign = 1);

/// Block-diagonal append: inputs [u1; u2], outputs [y1; y2], states [x1; x2].
StateSpace Append(const StateSpace& g1, const StateSpace& g2);
/// Block-diagonal append of any number of systems (empty list gives an empty system).
StateSpace Append(const std::vector<StateSpace>& systems);

/// Feedback around all channels: u = r + sign * K y, where K maps g's outputs to g's inputs.
/// The closed loop has g's inputs (now r), g's outputs, states [x; xk].
/// Throws std::invalid_argument on dimension mismatch, std::domain_error when the loop is
/// not well posed (I - sign * D Dk singular).
StateSpace Feedback(const StateSpace& g, const StateSpace& k,
                    FeedbackSign sign = FeedbackSign::kNegative);

/// Feedback on chosen channels: K reads g's outputs `feedout` and adds sign * K y to g's inputs
/// `feedin` (indices). All of g's inputs and outputs remain external, as in MATLAB feedback().
/// Throws std::invalid_argument (sizes, out-of-range or repeated index), std::domain_error
/// (not well posed).
StateSpace Feedback(const StateSpace& g, const StateSpace& k, const std::vector<int>& feedin,
                    const std::vector<int>& feedout, FeedbackSign sign = FeedbackSign::kNegative);

/// Feedback on channels chosen by name (input names of g for feedin, output names for feedout).
/// Throws std::out_of_range on an unknown name, otherwise as the index form.
StateSpace Feedback(const StateSpace& g, const StateSpace& k, const std::vector<std::string>& feedin,
                    const std::vector<std::string>& feedout,
                    FeedbackSign sign = FeedbackSign::kNegative);

/// Lower LFT  Fl(P, K) = P11 + P12 K (I - P22 K)^-1 P21. P's inputs are [w; u], outputs [z; y]
/// where u (the last K.num_outputs() inputs) and y (the last K.num_inputs() outputs) connect to
/// K: u = K y. Result: inputs w, outputs z, states [xp; xk].
/// Throws std::invalid_argument (dimensions), std::domain_error when I - D22 Dk is singular.
StateSpace LowerLft(const StateSpace& p, const StateSpace& k);

/// Upper LFT  Fu(M, Delta) = M22 + M21 Delta (I - M11 Delta)^-1 M12. M's inputs are [w_d; w],
/// outputs [z_d; z]; the first Delta.num_outputs() inputs and first Delta.num_inputs() outputs
/// connect to Delta: w_d = Delta z_d. Result: inputs w, outputs z, states [xm; xdelta].
/// Throws std::invalid_argument (dimensions), std::domain_error when I - D11 D_delta is singular.
StateSpace UpperLft(const StateSpace& m, const StateSpace& delta);

/// The subsystem from the chosen inputs to the chosen outputs (indices, order kept).
/// Throws std::invalid_argument on an out-of-range index.
StateSpace SelectChannels(const StateSpace& g, const std::vector<int>& inputs,
                          const std::vector<int>& outputs);

}  // namespace clearance
