#pragma once
// The work queue of a hil stage over its rig stations (docs/hil.md, "Several rig stations"):
// one worker thread per station takes the next point, flies it and hands the record back; a
// station whose run ends as a rig fault is down until its nodes are back (PointFlier::WaitUp)
// and the point is retried once, on another station when one is up; with every station down
// for `down_timeout` the points left are stored as rig faults naming the stations. Each point
// is stored once (the store callback runs under the queue's lock, one record at a time).

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "clearance/runner/hil.h"

namespace clearance {

/// What one station did in a stage. Plain struct.
struct StationTally {
  std::string name;         ///< station name
  std::int64_t points = 0;  ///< points it flew whose record was stored
  std::int64_t rig_faults = 0;  ///< its runs that ended as a rig fault (stored or retried)
};

/// Outcome of FlyOnStations. Plain struct.
struct StationsOutcome {
  std::vector<StationTally> stations;  ///< one per station, in order
  /// Non-empty when every station stayed down for the timeout: the points left were stored as
  /// rig faults with this text (it names each station and why it is down).
  std::string all_down;
};

/// Flies `points` (index into the stage's point list, and the point) on `stations`, one point
/// per station at a time, and calls `store(index, record)` once per point with the record to
/// store (verdict, fault, station filled in; under the queue's lock). A point whose first
/// attempt is a rig fault is flown once more, on another station when one is up; its second
/// record is stored whatever it is. Points in flight when `stop` is set are not stored.
/// Exceptions of a flier or of `store` end the stage: rethrown here once every worker stopped.
StationsOutcome FlyOnStations(const std::vector<RigStation>& stations,
                              const std::vector<std::pair<std::size_t, Eigen::VectorXd>>& points, const HilPlan& plan,
                              std::chrono::milliseconds down_timeout, const std::atomic<bool>& stop,
                              const std::function<void(std::size_t index, HilRunRecord& record)>& store);

}  // namespace clearance
