#pragma once
// A stored campaign run, read whole for the clearance regression gate (compare) and the JUnit
// report: every stage with its samples, boxes, probability estimates, mu peaks and HIL runs, as
// typed values read through db/rows.h (no JSON parsed back, no SQL here).

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clearance/results/records.h"
#include "db/rows.h"
#include "db/sqlite_util.h"

namespace clearance::compare {

/// A stored run named on the command line or in a URL: "DB[:CAMPAIGN]".
struct RunRef {
  std::string db;        ///< database path
  std::string campaign;  ///< campaign id or name; "" = the newest campaign in the file
};

/// Splits "DB[:CAMPAIGN]" at the last ':' unless the whole text names an existing file. Throws
/// std::invalid_argument for an empty database path.
RunRef ParseRunRef(const std::string& text);

/// The path to read the database `path` through: itself when it is at the current schema, else
/// an upgraded copy in a temporary directory (removed with this object); the original is never
/// written. Throws std::invalid_argument when `path` does not exist, clearrig::db::DbError when
/// it cannot be read or upgraded.
class ReadablePath {
 public:
  explicit ReadablePath(const std::string& path);
  ~ReadablePath();
  ReadablePath(const ReadablePath&) = delete;
  ReadablePath& operator=(const ReadablePath&) = delete;
  /// The file to open read-only.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;
};

using StoredMuPeak = clearrig::db::MuPeak;
using StoredHilRun = clearrig::db::HilRunRow;

/// Everything stored for one stage that the comparison and the JUnit report read.
struct StoredStage {
  std::int64_t id = 0;                    ///< stage id in the database
  int index = 0;                          ///< position in the campaign
  std::string name;                       ///< stage name
  std::string method;                     ///< method family (records.h spelling)
  std::string status;                     ///< stage status (records.h spelling)
  nlohmann::json settings;                ///< method settings as stored
  nlohmann::json summary;                 ///< method summary as stored
  std::vector<std::string> parameters;    ///< parameter names, in vector order
  std::vector<double> nominal, lo, hi;    ///< stage parameter box
  std::vector<std::string> criteria;      ///< criterion names, in verdict order
  std::vector<SampleRecord> samples;      ///< every stored sample, ascending index
  std::vector<BoxRecord> boxes;           ///< every stored map box, ascending index
  std::vector<ProbabilityRecord> probabilities;  ///< probability estimates
  std::vector<StoredMuPeak> mu_peaks;     ///< one per (design point, curve), storage order
  std::vector<StoredHilRun> hil_runs;     ///< ascending point index
};

/// One stored campaign run with its stages.
struct StoredRun {
  std::string db;           ///< database path (or label) it was read from
  std::int64_t id = 0;      ///< campaign id
  std::string name;         ///< campaign name
  std::string text_hash;    ///< hash of the campaign text (campaign/campaign_hash.h)
  std::string text;         ///< full campaign text
  std::string status;       ///< campaign status
  std::string created_utc;  ///< when it was started
  std::vector<StoredStage> stages;  ///< ordered by index
};

/// Loads the campaign `ref` names with every stage's results. A database at an older schema
/// version is read through an upgraded temporary copy (the file itself is never written).
/// Throws std::invalid_argument when the file does not exist or holds no such campaign (the
/// message names the file and the campaigns it holds), clearrig::db::DbError when it cannot
/// be read.
StoredRun LoadRun(const RunRef& ref);

/// Loads campaign `campaign_id` from an open connection at the current schema, inside the
/// caller's read transaction; `label` goes into StoredRun::db. Throws std::invalid_argument
/// when there is no such campaign.
StoredRun LoadRun(clearrig::db::Connection& c, std::int64_t campaign_id, const std::string& label);

/// Loads one stage of campaign `campaign_id` from `db` (as LoadRun does); throws
/// std::invalid_argument when the stage is not part of that campaign.
StoredStage LoadStage(const std::string& db, std::int64_t campaign_id, std::int64_t stage_id);

}  // namespace clearance::compare
