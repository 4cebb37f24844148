// ShardSpec::Range and ParseShard (clearance/runner/shard.h): the shares tile [0, total) exactly,
// in order, for any N (checked against a direct count), and --shard values parse or are refused.
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "clearance/runner/shard.h"
#include "clearance/util/error.h"

namespace clearance {
namespace {

TEST(ShardRange, SharesTileTheIndicesInOrder) {
  for (std::int64_t total : {0LL, 1LL, 2LL, 7LL, 100LL, 4097LL, 100000000LL}) {
    for (int n : {1, 2, 3, 7, 8, 100, 1000}) {
      std::int64_t next = 0, smallest = total, largest = 0;
      for (int i = 0; i < n; ++i) {
        const auto [lo, hi] = ShardSpec{i, n}.Range(total);
        ASSERT_EQ(lo, next) << total << " " << i << "/" << n;
        ASSERT_LE(lo, hi);
        smallest = std::min(smallest, hi - lo);
        largest = std::max(largest, hi - lo);
        next = hi;
      }
      EXPECT_EQ(next, total) << total << " over " << n;
      EXPECT_LE(largest - smallest, 1) << "balanced: " << total << " over " << n;
    }
  }
  // Values a direct formula gives: 10 items over 3 shards are 0-2, 3-5, 6-9.
  EXPECT_EQ((ShardSpec{0, 3}.Range(10)), (std::pair<std::int64_t, std::int64_t>{0, 3}));
  EXPECT_EQ((ShardSpec{1, 3}.Range(10)), (std::pair<std::int64_t, std::int64_t>{3, 6}));
  EXPECT_EQ((ShardSpec{2, 3}.Range(10)), (std::pair<std::int64_t, std::int64_t>{6, 10}));
  EXPECT_EQ((ShardSpec{}.Range(10)), (std::pair<std::int64_t, std::int64_t>{0, 10}));
}

TEST(ShardRange, NoOverflowAtTheLargestCounts) {
  const std::int64_t total = 4000000000000000000LL;  // near INT64_MAX / 2
  const auto [lo, hi] = ShardSpec{999999, 1000000}.Range(total);
  EXPECT_EQ(hi, total);
  EXPECT_EQ(lo, total - total / 1000000);
}

TEST(ParseShard, ParsesIndexOverCountAndSlurmArrays) {
  const auto none = [](const char*) -> const char* { return nullptr; };
  const ShardSpec s = ParseShard("2/5", none);
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(s.Describe(), "2/5");
  std::map<std::string, std::string> env{{"SLURM_ARRAY_TASK_ID", "13"}, {"SLURM_ARRAY_TASK_MIN", "10"},
                                         {"SLURM_ARRAY_TASK_MAX", "14"}, {"SLURM_ARRAY_TASK_COUNT", "5"}};
  const auto look = [&](const char* n) -> const char* {
    auto it = env.find(n);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  const ShardSpec t = ParseShard("slurm", look);
  EXPECT_EQ(t.index, 3);
  EXPECT_EQ(t.count, 5);
  env["SLURM_ARRAY_TASK_MAX"] = "18";  // --array=10-18:2 has 5 tasks but a step
  EXPECT_THROW(ParseShard("slurm", look), InputError);
  env.erase("SLURM_ARRAY_TASK_ID");
  EXPECT_THROW(ParseShard("slurm", look), InputError);
  for (const char* bad : {"0/0", "5/4", "4/4", "-1/3", "1/-3", "a/3", "1/", "/3", "1/3/4", "", "3", "1.5/3", "99999999999999999999/3"})
    EXPECT_THROW(ParseShard(bad, none), InputError) << bad;
}

}  // namespace
}  // namespace clearance
