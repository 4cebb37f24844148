#pragma once
// prob's names for the one parameter space, clearance/results/parameter_space.h.

#include "clearance/results/parameter_space.h"

namespace clearance::prob {

using results::Distribution;
using results::ParameterSpace;
using results::UncertainParameter;

}  // namespace clearance::prob
