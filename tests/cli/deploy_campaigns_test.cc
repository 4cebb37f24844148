// Every example campaign in deploy/campaigns/ runs through the real `clearance` executable into
// a fresh SQLite file: exit code 0, the campaign and every one of its stages stored as completed.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "web/json_reader.h"
#include "tests/cli/cli_test_util.h"

namespace clearance::test {
namespace {

std::vector<std::filesystem::path> DeployCampaigns() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(std::string(CLEARRIG_SOURCE) + "/deploy/campaigns"))
    if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(DeployCampaigns, EveryExampleRunsToCompletion) {
  const auto files = DeployCampaigns();
  // The examples the docs promise (and this test's own subject) are there.
  for (const char* must : {"qtw-grid.yaml", "mh1000-demo.yaml", "user-model-expression.yaml", "user-model-tabulated.yaml"})
    EXPECT_TRUE(std::any_of(files.begin(), files.end(), [&](const auto& f) { return f.filename() == must; })) << must;
  TempDir t;
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    const std::string db = t.path() + "/" + file.stem().string() + ".sqlite";
    const auto start = std::chrono::steady_clock::now();
    const CommandResult r = RunClearance("run " + file.string() + " --db " + db + " --quiet --jobs 2", t.path());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%-36s exit %d in %6.1f s\n", file.filename().c_str(), r.exit_code, seconds);
    ASSERT_EQ(r.exit_code, 0) << r.err;

    const std::size_t stages_in_file = YAML::LoadFile(file.string())["stages"].size();
    clearrig::web::JsonReader reader(db);
    const auto list = reader.ListCampaigns(10, 0);
    ASSERT_EQ(list["items"].size(), 1u);
    const auto campaign = reader.Campaign(list["items"][0]["id"].get<std::int64_t>());
    ASSERT_TRUE(campaign);
    EXPECT_EQ((*campaign)["status"], "completed");
    ASSERT_EQ((*campaign)["stages"].size(), stages_in_file);
    for (const auto& s : (*campaign)["stages"]) {
      EXPECT_EQ(s["status"], "completed") << s["name"];
      EXPECT_GT(s["evaluation_count"].get<std::int64_t>(), 0) << s["name"];
    }
  }
}

}  // namespace
}  // namespace clearance::test
