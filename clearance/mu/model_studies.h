#pragma once
// The mu workflows run on the built-in models: seed 002 on the QTW (per design point, schedule
// and weight set) and seed 004 on the MH1000 (aerodynamic coefficients uncertain).

#include <string>
#include <vector>

#include "clearance/mu/parametric_lft.h"
#include "clearance/mu/qtw_robustness.h"

namespace clearance::mu {

/// Design points of seed 002 with their perturbed neighbours (Table 3).
struct QtwDesignPoint {
  std::string nominal;                 ///< e.g. "70"
  std::vector<std::string> perturbed;  ///< e.g. {"80", "60"}
};

/// The seven design points of seed 002 Table 3 (k = 1..7).
const std::vector<QtwDesignPoint>& QtwDesignPoints();

/// Seed 002 workflow at one design point for schedule ("baseline", "A", "B", "C") and weight set
/// ("WP0", "WP1"). Throws std::invalid_argument for an unknown point, schedule or weight set
/// (the weight sets have no entry for "90").
QtwRobustnessResult QtwRobustnessAt(const std::string& schedule, const std::string& weights,
                                    const std::string& point, const SweepOptions& opt = {});

/// The workflow input of one design point (plant channels, gains, W_S) without running it.
/// Throws as QtwRobustnessAt.
QtwPointInput QtwPointInputAt(const std::string& schedule, const std::string& weights, const std::string& point,
                              const SweepOptions& opt = {});

/// Every design point that has a weight (70 .. CLEAN) for one schedule and weight set.
std::vector<QtwRobustnessResult> QtwRobustnessStudy(const std::string& schedule, const std::string& weights,
                                                    const SweepOptions& opt = {});

/// MH1000 closed with u = -K x (gain "K1".."K5", "KPP"): LFT in the named parameters, each
/// normalised over its box [lo, hi] (Gaussians: mean +- 3 sigma). Default names: the nine
/// aerodynamic coefficients, in which A and B are affine (affinity_error ~ 0).
/// Throws std::invalid_argument for an unknown gain or parameter.
ParametricLft Mh1000Lft(const std::string& gain = "K1", const std::vector<std::string>& names = {});

/// The nine aerodynamic coefficient names of the MH1000 (C_X .. C_mdelta).
std::vector<std::string> Mh1000AeroParameters();

/// The 14 MH1000 parameters other than the two critical ones (flight speed, mass).
std::vector<std::string> Mh1000NonCriticalParameters();

}  // namespace clearance::mu
