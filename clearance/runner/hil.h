#pragma once
// The rig side of the `hil` method: something that flies one parameter point on a HIL rig and
// returns the judged run with its trace. Implemented by clearrig::rig::RigFlier (rig/), which
// configures rig-plant, waits for both nodes, flies the manoeuvre over DDS and judges the
// time-domain criteria on the recorded trace. The core never sees DDS.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/records.h"

namespace clearance {

/// Flies points on a rig. Not thread-safe: the runner flies one point at a time.
class PointFlier {
 public:
  PointFlier() = default;
  PointFlier(const PointFlier&) = delete;
  PointFlier& operator=(const PointFlier&) = delete;
  virtual ~PointFlier() = default;

  /// Flies uncertain point `u` (campaign parameter order) with the campaign's time-domain
  /// criteria and returns the run: verdict pass/fail/rig_fault, margin, per-criterion verdicts,
  /// fault text, details_json, channel names and the downsampled trace. model_* fields are
  /// filled by the method, not here. Never throws for a rig fault (returns kRigFault); throws
  /// std::invalid_argument for a point the rig cannot fly.
  virtual HilRunRecord Fly(const Eigen::VectorXd& u) = 0;
};

}  // namespace clearance
