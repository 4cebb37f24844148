#include "web/reader_pool.h"

#include <condition_variable>
#include <mutex>
#include <vector>

#include "clearance/compare/compare.h"
#include "db/rows.h"
#include "db/sqlite_util.h"
#include "web/http_error.h"
#include "web/json_reader.h"

namespace clearrig::web {
namespace {

using nlohmann::json;

// Readers are checked out one per call, so concurrent requests never share a connection (each
// Reader serializes its own calls). New Readers are opened lazily up to max_readers; beyond that
// a call waits for a free one.
class ReaderPool final : public DataSource {
 public:
  ReaderPool(std::string path, std::size_t max_readers)
      : path_(std::move(path)), max_readers_(max_readers < 1 ? 1 : max_readers) {
    idle_.push_back(std::make_unique<JsonReader>(path_));
    opened_ = 1;
  }

  json Health() override {
    json page = With([&](JsonReader& r) { return r.ListCampaigns(1, 0); });
    return {{"status", "ok"}, {"campaigns", page.value("total", 0)}};
  }
  json ListCampaigns(std::int64_t limit, std::int64_t offset) override {
    return With([&](JsonReader& r) { return r.ListCampaigns(limit, offset); });
  }
  std::optional<json> Campaign(std::int64_t id) override {
    return With([&](JsonReader& r) { return r.Campaign(id); });
  }
  std::optional<json> MapSlice(std::int64_t campaign, std::int64_t stage, const std::string& x,
                               const std::string& y, const std::map<std::string, double>& at,
                               std::int64_t limit, std::int64_t offset, const std::string& criterion) override {
    return With([&](JsonReader& r) { return r.MapSlice(campaign, stage, x, y, at, limit, offset, criterion); });
  }
  std::optional<std::string> MapSliceText(std::int64_t campaign, std::int64_t stage,
                                          const std::string& x, const std::string& y,
                                          const std::map<std::string, double>& at,
                                          std::int64_t limit, std::int64_t offset,
                                          const std::string& criterion) override {
    return With(
        [&](JsonReader& r) { return r.MapSliceText(campaign, stage, x, y, at, limit, offset, criterion); });
  }
  std::optional<std::string> CompletedStageTag(std::int64_t campaign, std::int64_t stage) override {
    return With([&](JsonReader& r) { return r.CompletedStageTag(campaign, stage); });
  }
  std::optional<json> Probabilities(std::int64_t campaign, std::int64_t stage) override {
    return With([&](JsonReader& r) { return r.Probabilities(campaign, stage); });
  }
  std::optional<json> Samples(std::int64_t campaign, std::int64_t stage, const std::string& verdict,
                              std::int64_t limit, std::int64_t offset) override {
    const VerdictFilter filter = ParseVerdictFilter(verdict);
    return With([&](JsonReader& r) { return r.Samples(campaign, stage, filter, limit, offset); });
  }
  std::optional<json> Mu(std::int64_t campaign, std::int64_t stage) override {
    return With([&](JsonReader& r) { return r.Mu(campaign, stage); });
  }
  std::optional<json> HilRuns(std::int64_t campaign, std::int64_t stage, std::int64_t limit,
                              std::int64_t offset) override {
    return With([&](JsonReader& r) { return r.HilRuns(campaign, stage, limit, offset); });
  }
  std::optional<json> HilRun(std::int64_t id) override {
    return With([&](JsonReader& r) { return r.HilRun(id); });
  }
  json Compare(std::int64_t baseline, std::int64_t candidate,
               const CompareSettings& settings) override {
    return With([&](JsonReader& r) {
      return r.Snapshot([&](db::Connection& c) {
        for (const std::int64_t id : {baseline, candidate})
          if (!db::ReadCampaign(c, id))
            throw HttpError(404, "not_found", "campaign " + std::to_string(id) + " not found");
        clearance::compare::CompareOptions o;
        o.tolerance_area = settings.tolerance_area;
        o.tolerance_probability = settings.tolerance_probability;
        o.allow_different = settings.allow_different;
        o.max_listed = settings.max_listed;
        return clearance::compare::CompareRuns(clearance::compare::LoadRun(c, baseline, path_),
                                               clearance::compare::LoadRun(c, candidate, path_), o);
      });
    });
  }

 private:
  template <typename F>
  auto With(F&& f) -> decltype(f(std::declval<JsonReader&>())) {
    try {
      std::unique_ptr<JsonReader> reader = Acquire();  // a reader opened now runs the quick check
      struct Return {
        ReaderPool* pool;
        std::unique_ptr<JsonReader>& r;
        ~Return() { pool->Release(std::move(r)); }
      } give_back{this, reader};
      return f(*reader);
    } catch (const db::CorruptError& e) {  // damaged after it was opened: say so, by name
      throw HttpError(500, "damaged_database", e.what());
    }
  }

  std::unique_ptr<JsonReader> Acquire() {
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      if (!idle_.empty()) {
        std::unique_ptr<JsonReader> r = std::move(idle_.back());
        idle_.pop_back();
        return r;
      }
      if (opened_ < max_readers_) {
        ++opened_;
        lock.unlock();
        try {
          return std::make_unique<JsonReader>(path_);
        } catch (...) {
          lock.lock();
          --opened_;
          throw;
        }
      }
      cv_.wait(lock);
    }
  }

  void Release(std::unique_ptr<JsonReader> r) {
    if (!r) return;
    {
      std::lock_guard<std::mutex> lock(mu_);
      idle_.push_back(std::move(r));
    }
    cv_.notify_one();
  }

  const std::string path_;
  const std::size_t max_readers_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<JsonReader>> idle_;
  std::size_t opened_ = 0;
};

// The source of a database that failed its check on open: every call answers HTTP 500 with
// code "damaged_database" and SQLite's finding, so the dashboard and API clients are told why
// instead of getting nothing (the server still starts, and exits cleanly).
class DamagedSource final : public DataSource {
 public:
  explicit DamagedSource(std::string why) : why_(std::move(why)) {}
  json Health() override { Fail(); }
  json ListCampaigns(std::int64_t, std::int64_t) override { Fail(); }
  std::optional<json> Campaign(std::int64_t) override { Fail(); }
  std::optional<json> MapSlice(std::int64_t, std::int64_t, const std::string&, const std::string&,
                               const std::map<std::string, double>&, std::int64_t, std::int64_t,
                               const std::string&) override {
    Fail();
  }
  std::optional<json> Probabilities(std::int64_t, std::int64_t) override { Fail(); }
  std::optional<json> Samples(std::int64_t, std::int64_t, const std::string&, std::int64_t, std::int64_t) override { Fail(); }
  std::optional<json> Mu(std::int64_t, std::int64_t) override { Fail(); }
  std::optional<json> HilRuns(std::int64_t, std::int64_t, std::int64_t, std::int64_t) override { Fail(); }
  std::optional<json> HilRun(std::int64_t) override { Fail(); }
  json Compare(std::int64_t, std::int64_t, const CompareSettings&) override { Fail(); }

 private:
  [[noreturn]] void Fail() const { throw HttpError(500, "damaged_database", why_); }
  std::string why_;
};

}  // namespace

std::shared_ptr<DataSource> MakeDamagedSource(const std::string& why) { return std::make_shared<DamagedSource>(why); }

std::shared_ptr<DataSource> MakeReaderPool(const std::string& db_path, std::size_t max_readers) {
  return std::make_shared<ReaderPool>(db_path, max_readers);
}

}  // namespace clearrig::web
