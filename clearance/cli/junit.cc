#include "clearance/cli/junit.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace clearance::cli {

StageClock::StageClock() : start_(Clock::now()), started_utc_(compare::UtcNow()) {}

ProgressFn StageClock::Wrap(ProgressFn inner) {
  return [this, inner](const std::string& stage, std::int64_t done, std::int64_t total) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      last_report_[stage] = Clock::now();
    }
    if (inner) inner(stage, done, total);
  };
}

JUnitTimings StageClock::Finish(const RunResult& result) const {
  std::lock_guard<std::mutex> lock(mu_);
  const Clock::time_point now = Clock::now();
  JUnitTimings t;
  t.started_utc = started_utc_;
  t.total_seconds = std::chrono::duration<double>(now - start_).count();
  Clock::time_point prev = start_;
  for (std::size_t i = 0; i < result.stages.size(); ++i) {
    const auto& s = result.stages[i];
    Clock::time_point end = prev;
    const auto it = last_report_.find(s.name);
    if (i + 1 == result.stages.size()) end = now;
    else if (it != last_report_.end() && it->second > prev) end = it->second;
    t.stage_seconds[s.name] = std::chrono::duration<double>(end - prev).count();
    prev = end;
  }
  return t;
}

compare::JUnitRun JUnitRunOf(const CampaignSpec& spec, const RunResult& result) {
  compare::JUnitRun run;
  run.name = spec.name;
  run.hash = spec.hash;
  run.campaign_id = result.campaign_id;
  run.status = result.status;
  run.parameter_names = spec.ParameterNames();
  run.units = spec.units;
  for (const StageOutcome& o : result.stages)
    run.stages.push_back({o.name, o.stage_id, o.kind, o.status, o.evaluations, o.summary_json,
                          o.criteria_pass});
  for (std::size_t i = result.stages.size(); i < spec.stages.size(); ++i)
    run.unreached.emplace_back(spec.stages[i].name, spec.stages[i].kind);
  return run;
}

void WriteJUnit(const std::string& path, const CampaignSpec& spec, const RunResult& result,
                const JUnitTimings& timings, const std::string& db_path) {
  const std::string xml = compare::JUnitXml(JUnitRunOf(spec, result), timings, db_path);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write the JUnit report '" + tmp + "'");
    out << xml;
    out.flush();
    if (!out) throw std::runtime_error("cannot write the JUnit report '" + tmp + "'");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot write the JUnit report '" + path + "': " + ec.message());
}

}  // namespace clearance::cli
