#pragma once
// Helpers for the db tests: a temporary directory removed at the end of the test, and a small
// campaign with one stage of each method.

#include <cstdlib>
#include <filesystem>
#include <string>

#include "clearance/campaign/campaign_hash.h"
#include "clearance/results/records.h"
#include "tests/support/temp_dir.h"

namespace clearrig::db::testing {

using TempDir = clearrig::test_support::TempDir;

inline clearance::CampaignRecord MakeCampaign(const std::string& text = "name: demo\nseed: 7\n") {
  clearance::CampaignRecord c;
  c.name = "demo";
  c.text = text;
  c.text_hash = clearance::HashCampaignText(text);
  c.source_path = "deploy/campaigns/demo.yaml";
  c.seed = 7;
  c.progress_total = 100;
  return c;
}

inline clearance::StageRecord MakeStage(std::int64_t campaign_id, int index,
                                        clearance::MethodKind method) {
  clearance::StageRecord s;
  s.campaign_id = campaign_id;
  s.index = index;
  s.name = std::string("stage_") + clearance::ToString(method);
  s.method = method;
  s.settings_json = R"({"resolution":3})";
  s.parameter_names = {"V", "m", "h"};
  s.parameter_nominal = {20.0, 4.0, 100.0};
  s.parameter_lo = {10.0, 3.0, 0.0};
  s.parameter_hi = {30.0, 5.0, 200.0};
  s.criterion_names = {"stability", "damping"};
  return s;
}

}  // namespace clearrig::db::testing
