// Crash safety: a child process writing sample batches is killed with SIGKILL at random moments;
// after each kill the file opens, passes integrity_check, and holds whole batches only, with no
// duplicates and no gaps; the next child resumes from the stored indices until the stage is done.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "db/sqlite_store.h"
#include "tests/unit/db/db_test_util.h"

namespace clearrig::db {
namespace {

using clearance::SampleRecord;

constexpr std::int64_t kTotal = 200000;
constexpr std::int64_t kBatch = 250;
const char* const kText = "name: crash\nseed: 1\n";

SampleRecord Expected(std::int64_t i) {
  SampleRecord s;
  s.index = i;
  const double x = static_cast<double>(i);
  s.params = {x, 0.5 * x, -x};
  s.verdicts = {{i % 3 != 0, 1.0 - static_cast<double>(i % 3)}, {true, x}};
  s.pass = i % 3 != 0;
  s.min_margin = std::min(1.0 - static_cast<double>(i % 3), x);
  return s;
}

// Runs in the child: resume or start the campaign, write the remaining batches, finish.
[[noreturn]] void WriterChild(const std::string& path) {
  try {
    SqliteStore store(path);
    std::int64_t cid;
    if (auto c = store.FindCampaign(clearance::HashCampaignText(kText))) {
      cid = c->id;
      store.ReopenCampaign(cid);
    } else {
      auto rec = testing::MakeCampaign(kText);
      cid = store.BeginCampaign(rec);
    }
    auto stage = testing::MakeStage(cid, 0, clearance::MethodKind::kProbabilistic);
    const auto sid = store.BeginStage(stage);
    const auto stored = store.StoredSampleIndices(sid);
    for (std::int64_t next = static_cast<std::int64_t>(stored.size()); next < kTotal;
         next += kBatch) {
      std::vector<SampleRecord> batch;
      for (std::int64_t i = next; i < next + kBatch; ++i) batch.push_back(Expected(i));
      store.WriteSamples(sid, batch);
      store.UpdateProgress(cid, next + kBatch, kTotal);
    }
    store.FinishStage(sid, clearance::StageStatus::kCompleted, "{}", kTotal);
    store.FinishCampaign(cid, clearance::CampaignStatus::kCompleted);
    _exit(0);
  } catch (...) {
    _exit(3);
  }
}

// Checks the invariants in the parent; returns the number of stored samples.
std::int64_t CheckFile(const std::string& path) {
  SqliteStore store(path);
  EXPECT_EQ(store.IntegrityCheck(), "ok");
  auto c = store.FindCampaign(clearance::HashCampaignText(kText));
  if (!c) return 0;
  auto stages = store.Stages(c->id);
  if (stages.empty()) return 0;
  const auto idx = store.StoredSampleIndices(stages[0].id);
  const auto n = static_cast<std::int64_t>(idx.size());
  EXPECT_EQ(n % kBatch, 0) << "a partial batch was stored";
  for (std::int64_t i = 0; i < n; ++i) {
    if (idx[static_cast<std::size_t>(i)] != i) {
      ADD_FAILURE() << "gap or duplicate at position " << i;
      break;
    }
  }
  // the worst stored samples are the ones written, intact
  for (const auto& s : store.WorstSamples(stages[0].id, 5)) {
    const auto e = Expected(s.index);
    EXPECT_EQ(s.params, e.params);
    EXPECT_EQ(s.verdicts[0].margin, e.verdicts[0].margin);
  }
  return n;
}

TEST(CrashTest, sigkill_at_random_moments_loses_at_most_the_batch_in_flight) {
  testing::TempDir dir;
  const std::string path = dir.File("crash.db");
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(2000, 150000);
  std::int64_t previous = 0;
  int killed_mid_run = 0;
  for (int round = 0; round < 12; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) WriterChild(path);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) ++killed_mid_run;
    else EXPECT_EQ(WEXITSTATUS(status), 0);
    const std::int64_t n = CheckFile(path);
    EXPECT_GE(n, previous) << "stored samples were lost";
    std::printf("round %d: %s, %lld samples stored\n", round,
                WIFSIGNALED(status) ? "killed" : "finished", static_cast<long long>(n));
    previous = n;
  }
  EXPECT_GT(killed_mid_run, 0);
  // A last child runs to completion from wherever the kills left the file.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) WriterChild(path);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(CheckFile(path), kTotal);
  SqliteStore store(path);
  auto c = store.FindCampaign(clearance::HashCampaignText(kText));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->status, clearance::CampaignStatus::kCompleted);
  EXPECT_EQ(c->progress_done, kTotal);
}

}  // namespace
}  // namespace clearrig::db
