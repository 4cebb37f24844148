#pragma once
// Internal to clearance_mu: what the upper- and lower-bound files of mu_bounds.h share.

#include <Eigen/Dense>

#include "clearance/mu/block_structure.h"

namespace clearance::mu::internal {

/// Throws std::invalid_argument unless m is square of s.Dimension() and finite (the message
/// gives both sizes).
void CheckInput(const Eigen::MatrixXcd& m, const BlockStructure& s);

}  // namespace clearance::mu::internal
