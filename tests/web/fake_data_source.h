#pragma once
// A DataSource with fixed answers, to test routing and error paths without a database.

#include <stdexcept>
#include <string>

#include "web/data_source.h"

namespace clearrig::web::testing {

/// Campaign 1 with stage 2 exist; hil run 3 exists; everything else is unknown. A campaign id of
/// 666 throws a std::runtime_error (to check the 500 path). Records the last map request.
class FakeDataSource : public DataSource {
 public:
  nlohmann::json Health() override { return {{"status", "ok"}}; }
  nlohmann::json ListCampaigns(std::int64_t limit, std::int64_t offset) override {
    return {{"limit", limit}, {"offset", offset}, {"items", nlohmann::json::array()}};
  }
  std::optional<nlohmann::json> Campaign(std::int64_t id) override {
    if (id == 666) throw std::runtime_error("disk on fire");
    if (id != 1) return std::nullopt;
    return nlohmann::json{{"id", 1}};
  }
  std::optional<nlohmann::json> MapSlice(std::int64_t c, std::int64_t s, const std::string& x,
                                         const std::string& y,
                                         const std::map<std::string, double>& at,
                                         std::int64_t limit, std::int64_t offset,
                                         const std::string& /*criterion*/) override {
    if (c != 1 || s != 2) return std::nullopt;
    if (x == "nope") throw std::invalid_argument("unknown parameter 'nope'");
    return nlohmann::json{{"x", x}, {"y", y}, {"at", at}, {"limit", limit}, {"offset", offset}};
  }
  std::optional<nlohmann::json> Probabilities(std::int64_t c, std::int64_t s) override {
    if (c != 1 || s != 2) return std::nullopt;
    return nlohmann::json{{"estimates", nlohmann::json::array()}};
  }
  std::optional<nlohmann::json> Samples(std::int64_t c, std::int64_t s, const std::string& verdict,
                                        std::int64_t limit, std::int64_t offset) override {
    if (c != 1 || s != 2) return std::nullopt;
    return nlohmann::json{{"verdict", verdict}, {"limit", limit}, {"offset", offset}};
  }
  std::optional<nlohmann::json> Mu(std::int64_t c, std::int64_t s) override {
    if (c != 1 || s != 2) return std::nullopt;
    return nlohmann::json{{"curves", nlohmann::json::array()}};
  }
  std::optional<nlohmann::json> HilRuns(std::int64_t c, std::int64_t s, std::int64_t limit,
                                        std::int64_t offset) override {
    if (c != 1 || s != 2) return std::nullopt;
    return nlohmann::json{{"limit", limit}, {"offset", offset}, {"items", nlohmann::json::array()}};
  }
  std::optional<nlohmann::json> HilRun(std::int64_t id) override {
    if (id != 3) return std::nullopt;
    return nlohmann::json{{"id", 3}};
  }
};

}  // namespace clearrig::web::testing
