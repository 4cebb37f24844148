#pragma once
// The rig behind hil stages (rig::CampaignRig) on the build's rig-plant / rig-scas, for the rig
// tests that fly campaign points.

#include <memory>
#include <string>

#include "clearance/campaign/campaign.h"
#include "rig/rig_flier.h"
#include "tests/dds/test_domain.h"

namespace clearrig::test {

/// The build's rig-plant and rig-scas on a DDS domain of their own (leased until exit).
inline rig::RigStartOptions TestRigNodes() {
  rig::RigStartOptions o;
  o.plant_exe = CLEARRIG_RIG_PLANT;
  o.scas_exe = CLEARRIG_RIG_SCAS;
  o.domain = ExtraTestDomain();
  return o;
}

/// A campaign and its local CampaignRig shared by the tests of one suite: Start() in
/// SetUpTestSuite, Reset() in TearDownTestSuite (stops the nodes).
struct SuiteRig {
  std::unique_ptr<clearance::CampaignSpec> spec;  ///< the parsed campaign
  std::unique_ptr<rig::CampaignRig> rig;          ///< its rig (nodes up)

  /// Parses `text` (named `file` in errors) and starts its rig; throws as ParseCampaign / CampaignRig.
  void Start(const std::string& text, const std::string& file) {
    spec = std::make_unique<clearance::CampaignSpec>(clearance::ParseCampaign(text, file));
    rig = std::make_unique<rig::CampaignRig>(*spec, spec->rig, TestRigNodes());
  }
  void Reset() {
    rig.reset();
    spec.reset();
  }
};

}  // namespace clearrig::test
