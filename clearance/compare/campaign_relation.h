#pragma once
// How two stored campaign texts relate: the same text, the same campaign with another control
// law (only `scas` / `description` differ), or different campaigns.

#include <nlohmann/json.hpp>

#include "clearance/compare/stored_run.h"

namespace clearance::compare {

/// How two campaign texts relate.
struct CampaignRelation {
  bool same_text = false;    ///< identical hashes
  bool comparable = false;   ///< same text, or only the law under clearance differs
  nlohmann::json differences = nlohmann::json::array();  ///< [{key, baseline, candidate}]
};

/// Top-level keys whose values differ between two campaign texts (YAML compared by value,
/// numbers numerically). Only `scas` and `description` may differ for the runs to count as
/// the same campaign with a different control law; any other key makes them not comparable,
/// except the rig's stations and domain (`rig.stations`, `rig.stations_down_timeout_s`,
/// `rig.domain`): where the points flew is provenance, listed with `provenance: true`.
CampaignRelation RelateCampaigns(const StoredRun& baseline, const StoredRun& candidate);

}  // namespace clearance::compare
