// Concurrent readers over HTTP while a writer thread stores batches through SqliteStore (WAL):
// every response is 200 and sees whole batches only, never a partial one, and totals only grow.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "db/sqlite_store.h"
#include "tests/web/http_client.h"
#include "tests/web/web_fixture.h"
#include "web/server.h"

namespace clearrig::web {
namespace {

using nlohmann::json;

TEST(WebConcurrencyTest, ReadersSeeWholeBatchesWhileACampaignWrites) {
  constexpr int kBatches = 40;
  constexpr int kBatchSize = 50;
  testing::TempDir dir;
  const std::string path = dir.File("live.db");
  db::SqliteStore store(path);
  testing::FillDemo(store);
  clearance::CampaignRecord c;
  c.name = "live";
  c.text = "name: live\n";
  c.text_hash = clearance::HashCampaignText(c.text);
  const std::int64_t cid = store.BeginCampaign(c);
  const std::int64_t sid = store.BeginStage(
      testing::DemoStage(cid, 0, "grid", clearance::MethodKind::kGrid, {"a", "b"}));

  ServerOptions o;
  o.listen = "127.0.0.1:0";
  o.db_path = path;
  o.threads = 4;
  Server server(o);
  server.Start();
  const std::string samples = "/api/v1/campaigns/" + std::to_string(cid) + "/methods/" +
                              std::to_string(sid) + "/samples?verdict=all&limit=1";
  const std::string map = "/api/v1/campaigns/" + std::to_string(cid) + "/methods/" +
                          std::to_string(sid) + "/map?x=a&y=b&limit=1";

  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int b = 0; b < kBatches; ++b) {
      std::vector<clearance::SampleRecord> batch;
      for (int k = 0; k < kBatchSize; ++k) {
        const int i = b * kBatchSize + k;
        clearance::SampleRecord s;
        s.index = i;
        s.params = {double(i % 50), double(i / 50)};
        s.min_margin = 1.0 - 0.01 * (i % 200);
        s.pass = s.min_margin > 0;
        s.verdicts = {{s.pass, s.min_margin}};
        batch.push_back(s);
      }
      store.WriteSamples(sid, batch);
      store.UpdateProgress(cid, (b + 1) * kBatchSize, kBatches * kBatchSize);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    done = true;
  });

  std::atomic<int> failures{0}, reads{0}, partial{0}, shrink{0};
  std::vector<std::thread> readers;
  for (int t = 0; t < 3; ++t) {
    readers.emplace_back([&, t] {
      std::int64_t last = 0;
      for (int n = 0; n < 400 && !(done && n > 20); ++n) {
        const auto r = testing::Get(server.port(), t == 2 ? map : samples);
        if (r.status != 200) {
          ++failures;
          continue;
        }
        const std::int64_t total = json::parse(r.body)["total"];
        if (total % kBatchSize != 0) ++partial;
        if (total < last) ++shrink;
        last = total;
        ++reads;
      }
    });
  }
  writer.join();
  for (auto& r : readers) r.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(partial, 0);
  EXPECT_EQ(shrink, 0);
  EXPECT_GT(reads, 60);
  const auto final_page = json::parse(testing::Get(server.port(), samples).body);
  EXPECT_EQ(final_page["total"], kBatches * kBatchSize);
  const auto list = json::parse(testing::Get(server.port(), "/api/v1/campaigns?limit=1").body);
  EXPECT_EQ(list["items"][0]["progress"]["done"], kBatches * kBatchSize);
}

}  // namespace
}  // namespace clearrig::web
