#pragma once
// In-memory ResultSink for unit tests of the runner and the methods: keeps every record in
// plain containers, with the same semantics as the SQLite store (ignore duplicate sample and
// box indices, replace probabilities / mu points / HIL runs with the same key).

#include <algorithm>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "clearance/results/records.h"
#include "clearance/results/result_sink.h"

namespace clearance {

/// A ResultSink holding everything in memory. Thread-safe; not copyable.
class MemorySink final : public ResultSink {
 public:
  MemorySink() = default;

  std::int64_t BeginCampaign(const CampaignRecord& campaign) override {
    std::lock_guard<std::mutex> lock(mu_);
    CampaignRecord c = campaign;
    c.id = static_cast<std::int64_t>(campaigns_.size()) + 1;
    c.status = CampaignStatus::kRunning;
    c.created_utc = "1970-01-01T00:00:00Z";
    c.finished_utc.clear();
    campaigns_.push_back(c);
    return c.id;
  }
  std::optional<CampaignRecord> FindCampaign(const std::string& text_hash) override {
    std::lock_guard<std::mutex> lock(mu_);
    for (auto it = campaigns_.rbegin(); it != campaigns_.rend(); ++it)
      if (it->text_hash == text_hash) return *it;
    return std::nullopt;
  }
  void ReopenCampaign(std::int64_t campaign_id) override {
    std::lock_guard<std::mutex> lock(mu_);
    CampaignRecord& c = CampaignRef(campaign_id);
    c.status = CampaignStatus::kRunning;
    c.finished_utc.clear();
  }
  void UpdateProgress(std::int64_t campaign_id, std::int64_t done, std::int64_t total) override {
    std::lock_guard<std::mutex> lock(mu_);
    CampaignRecord& c = CampaignRef(campaign_id);
    c.progress_done = done;
    c.progress_total = total;
  }
  void FinishCampaign(std::int64_t campaign_id, CampaignStatus status) override {
    std::lock_guard<std::mutex> lock(mu_);
    CampaignRecord& c = CampaignRef(campaign_id);
    c.status = status;
    c.finished_utc = "1970-01-01T00:00:01Z";
  }

  std::int64_t BeginStage(const StageRecord& stage) override {
    std::lock_guard<std::mutex> lock(mu_);
    CampaignRef(stage.campaign_id);
    for (auto& s : stages_) {
      if (s.campaign_id == stage.campaign_id && s.index == stage.index) {
        if (s.parameter_names != stage.parameter_names ||
            s.criterion_names != stage.criterion_names || s.method != stage.method)
          throw std::invalid_argument("stage " + std::to_string(stage.index) +
                                      ": stored stage has different method, parameters or criteria");
        s.status = StageStatus::kRunning;
        return s.id;
      }
    }
    StageRecord s = stage;
    s.id = static_cast<std::int64_t>(stages_.size()) + 1;
    s.status = StageStatus::kRunning;
    stages_.push_back(s);
    return s.id;
  }
  std::vector<StageRecord> Stages(std::int64_t campaign_id) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<StageRecord> out;
    for (const auto& s : stages_)
      if (s.campaign_id == campaign_id) out.push_back(s);
    std::sort(out.begin(), out.end(),
              [](const StageRecord& a, const StageRecord& b) { return a.index < b.index; });
    return out;
  }
  using ResultSink::FinishStage;
  void FinishStage(std::int64_t stage_id, StageStatus status, const std::string& summary_json,
                   std::int64_t evaluation_count, const CriteriaPass& criteria_pass) override {
    std::lock_guard<std::mutex> lock(mu_);
    StageRecord& s = StageRef(stage_id);
    s.status = status;
    s.summary_json = summary_json;
    s.evaluation_count = evaluation_count;
    s.criteria_pass = criteria_pass;
  }

  void WriteSamples(std::int64_t stage_id, const std::vector<SampleRecord>& samples) override {
    std::lock_guard<std::mutex> lock(mu_);
    const StageRecord& s = StageRef(stage_id);
    for (const auto& r : samples) {
      if (r.params.size() != s.parameter_names.size() ||
          r.verdicts.size() != s.criterion_names.size())
        throw std::invalid_argument("sample " + std::to_string(r.index) +
                                    ": params/verdicts size does not match the stage");
    }
    auto& m = samples_[stage_id];
    for (const auto& r : samples) m.emplace(r.index, r);
  }
  void WriteBoxes(std::int64_t stage_id, const std::vector<BoxRecord>& boxes) override {
    std::lock_guard<std::mutex> lock(mu_);
    const StageRecord& s = StageRef(stage_id);
    for (const auto& b : boxes)
      if (b.lo.size() != s.parameter_names.size() || b.hi.size() != s.parameter_names.size())
        throw std::invalid_argument("box " + std::to_string(b.index) +
                                    ": bounds size does not match the stage");
    auto& m = boxes_[stage_id];
    for (const auto& b : boxes) m.emplace(b.index, b);
  }
  void WriteProbabilities(std::int64_t stage_id,
                          const std::vector<ProbabilityRecord>& estimates) override {
    std::lock_guard<std::mutex> lock(mu_);
    StageRef(stage_id);
    auto& m = probabilities_[stage_id];
    for (const auto& p : estimates) m[std::make_tuple(p.criterion, p.candidate, p.rho)] = p;
  }
  void WriteMu(std::int64_t stage_id, const std::vector<MuPointRecord>& points) override {
    std::lock_guard<std::mutex> lock(mu_);
    StageRef(stage_id);
    auto& m = mu_points_[stage_id];
    for (const auto& p : points)
      m[std::make_tuple(p.design_point, p.curve, p.frequency_rad_s)] = p;
  }
  std::int64_t WriteHilRun(std::int64_t stage_id, const HilRunRecord& run) override {
    std::lock_guard<std::mutex> lock(mu_);
    StageRef(stage_id);
    HilRunRecord r = run;
    r.id = ++last_hil_id_;
    hil_runs_[stage_id][r.point_index] = r;
    return r.id;
  }

  std::vector<std::int64_t> StoredSampleIndices(std::int64_t stage_id) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<std::int64_t> out;
    for (const auto& kv : samples_[stage_id]) out.push_back(kv.first);
    return out;
  }
  std::vector<ProbabilityRecord> StoredProbabilities(std::int64_t stage_id) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<ProbabilityRecord> out;
    for (const auto& kv : probabilities_[stage_id]) out.push_back(kv.second);
    std::sort(out.begin(), out.end(), [](const ProbabilityRecord& a, const ProbabilityRecord& b) {
      return std::tie(a.candidate, a.criterion, a.rho) < std::tie(b.candidate, b.criterion, b.rho);
    });
    return out;
  }
  std::vector<HilRunRecord> StoredHilRuns(std::int64_t stage_id) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<HilRunRecord> out;
    for (const auto& kv : hil_runs_[stage_id]) out.push_back(kv.second);
    return out;
  }
  std::vector<SampleRecord> WorstSamples(std::int64_t stage_id, std::int64_t limit) override {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<SampleRecord> out;
    for (const auto& kv : samples_[stage_id])
      if (!kv.second.pass) out.push_back(kv.second);
    std::stable_sort(out.begin(), out.end(), [](const SampleRecord& a, const SampleRecord& b) {
      return a.min_margin < b.min_margin;
    });
    if (limit >= 0 && static_cast<std::int64_t>(out.size()) > limit)
      out.resize(static_cast<std::size_t>(limit));
    return out;
  }

  // ---- inspection for tests ----
  /// All campaigns in creation order.
  std::vector<CampaignRecord> campaigns() const {
    std::lock_guard<std::mutex> lock(mu_);
    return campaigns_;
  }
  /// Samples of a stage by index (empty map for an unknown stage).
  std::map<std::int64_t, SampleRecord> samples(std::int64_t stage_id) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = samples_.find(stage_id);
    return it == samples_.end() ? std::map<std::int64_t, SampleRecord>{} : it->second;
  }
  /// Boxes of a stage by index.
  std::map<std::int64_t, BoxRecord> boxes(std::int64_t stage_id) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = boxes_.find(stage_id);
    return it == boxes_.end() ? std::map<std::int64_t, BoxRecord>{} : it->second;
  }
  /// Probability estimates of a stage, ordered by (criterion, candidate, rho).
  std::vector<ProbabilityRecord> probabilities(std::int64_t stage_id) const {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<ProbabilityRecord> out;
    auto it = probabilities_.find(stage_id);
    if (it != probabilities_.end())
      for (const auto& kv : it->second) out.push_back(kv.second);
    return out;
  }
  /// Mu points of a stage, ordered by (design point, curve, frequency).
  std::vector<MuPointRecord> mu_points(std::int64_t stage_id) const {
    std::lock_guard<std::mutex> lock(mu_);
    std::vector<MuPointRecord> out;
    auto it = mu_points_.find(stage_id);
    if (it != mu_points_.end())
      for (const auto& kv : it->second) out.push_back(kv.second);
    return out;
  }
  /// HIL runs of a stage by point index.
  std::map<std::int64_t, HilRunRecord> hil_runs(std::int64_t stage_id) const {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = hil_runs_.find(stage_id);
    return it == hil_runs_.end() ? std::map<std::int64_t, HilRunRecord>{} : it->second;
  }

 private:
  CampaignRecord& CampaignRef(std::int64_t id) {
    if (id < 1 || id > static_cast<std::int64_t>(campaigns_.size()))
      throw std::invalid_argument("unknown campaign id " + std::to_string(id));
    return campaigns_[static_cast<std::size_t>(id - 1)];
  }
  StageRecord& StageRef(std::int64_t id) {
    if (id < 1 || id > static_cast<std::int64_t>(stages_.size()))
      throw std::invalid_argument("unknown stage id " + std::to_string(id));
    return stages_[static_cast<std::size_t>(id - 1)];
  }

  mutable std::mutex mu_;
  std::vector<CampaignRecord> campaigns_;
  std::vector<StageRecord> stages_;
  std::map<std::int64_t, std::map<std::int64_t, SampleRecord>> samples_;
  std::map<std::int64_t, std::map<std::int64_t, BoxRecord>> boxes_;
  std::map<std::int64_t, std::map<std::tuple<std::string, std::string, double>, ProbabilityRecord>>
      probabilities_;
  std::map<std::int64_t, std::map<std::tuple<std::string, std::string, double>, MuPointRecord>>
      mu_points_;
  std::map<std::int64_t, std::map<std::int64_t, HilRunRecord>> hil_runs_;
  std::int64_t last_hil_id_ = 0;
};

}  // namespace clearance
