// Cluster shards without a cluster (docs/cluster.md): `clearance run --shard I/N` into one
// database per shard, `clearance merge`, and the merged database compared row by row with a
// single-process run of the same campaign (every method; the hil stage runs after the merge).
// The Slurm end-to-end test is tests/cluster/cluster_test.sh.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/rows.h"
#include "db/sqlite_util.h"
#include "tests/support/db_dump.h"
#include "tests/cli/cli_test_util.h"

namespace clearance::test {
namespace {

using clearrig::db::Connection;

// Every method the runner has: nominal, grid (split), polynomial (whole), probabilistic with a
// degradation curve (split), parametric mu (whole).
const char* const kMh1000 = R"(campaign: shard-mh1000
seed: 2009
model: {builtin: mh1000}
scas: K4
parameters: all
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - name: s_rgs
    type: modal
    short_period: {wn: [4, 6], zeta: [0.5, 0.9]}
    phugoid: {wn: [1, 1.5], zeta: [0.1, 0.3]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [flight_speed_mps, mass_kg], points: 11, batch: 16}
  - name: map
    method: polynomial
    axes: [flight_speed_mps, mass_kg]
    region: [{half_plane: {sigma: 0.2}}, {sector: {zeta_min: 0.1}}]
  - name: monte-carlo
    method: probabilistic
    samples: 301
    degradation:
      parameters: [flight_speed_mps, mass_kg]
      rho: [0.5, 1.5]
  - {name: mu, method: mu, study: parametric, parameters: [C_Zq, C_mq], frequencies: 20}
)";

// QTW: the seed 002 mu study (whole) and a hil stage flying the grid's worst cases in process:
// it reads an earlier stage, so it runs after the merge.
const char* const kQtw = R"(campaign: shard-qtw
seed: 7
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.1, 3.0], nominal: 1.0}
criteria:
  - {name: damped, type: d_region, region: [{half_plane: {sigma: 0.02}}, {sector: {zeta_min: 0.2}}]}
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 30, dt_s: 0.05, overshoot_pct: 60, settling_time_s: 25}
stages:
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 9, batch: 8}
  - {name: robustness, method: mu, study: qtw_robustness, weights: [WP0], frequencies: 20}
  - {name: hil, method: hil, points: worst, from: grid, count: 2}
  - {name: random, method: probabilistic, samples: 50}
rig:
  mode: inprocess
  plant_rate_hz: 100
  start_s: 0.5
  noise_seed: 7
)";

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

using clearrig::test_support::Dump;
const auto& Load = clearrig::test_support::LoadDump;

// Expects equal dumps and names the first differing rows.
void ExpectSame(const Dump& a, const Dump& b, const std::string& what) {
  EXPECT_EQ(a.rows.size(), b.rows.size()) << what;
  int shown = 0;
  for (const auto& [k, v] : a.rows) {
    const auto it = b.rows.find(k);
    if (it == b.rows.end()) {
      if (shown++ < 5) ADD_FAILURE() << what << ": row " << k << " missing";
    } else if (it->second != v) {
      if (shown++ < 5) ADD_FAILURE() << what << ": row " << k << " differs:\n  " << v << "\n  " << it->second;
    }
  }
  EXPECT_EQ(shown, 0) << what << ": " << shown << " rows differ";
}

class ShardMerge : public ::testing::Test {
 protected:
  TempDir tmp_{"clearrig-shard"};
  std::string Dir() const { return tmp_.path(); }
  CommandResult Run(const std::string& args) { return RunClearance(args, Dir()); }

  // Runs `campaign` in `n` shards and merges them; returns the merged path.
  std::string Sharded(const std::string& campaign, int n, const std::string& tag) {
    std::string list;
    for (int i = 0; i < n; ++i) {
      const std::string db = Dir() + "/" + tag + "-" + std::to_string(i) + ".db";
      const CommandResult r = Run("run " + campaign + " -q -j 2 --shard " + std::to_string(i) + "/" + std::to_string(n) + " --db " + db);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      list = db + " " + list;  // any order
    }
    const std::string out = Dir() + "/" + tag + "-merged.db";
    const CommandResult m = Run("merge " + out + " " + list);
    EXPECT_EQ(m.exit_code, 0) << m.err;
    return out;
  }
};

TEST_F(ShardMerge, MergedShardsEqualASingleRunForEveryMethod) {
  const std::string campaign = Write(Dir(), "mh1000.yaml", kMh1000);
  const std::string single = Dir() + "/single.db";
  ASSERT_EQ(Run("run " + campaign + " -q -j 2 --db " + single).exit_code, 0);
  const Dump want = Load(single);
  // Sanity of the reference: every table has rows, so equality below means something.
  int samples = 0, boxes = 0, probs = 0, mu = 0;
  for (const auto& [k, v] : want.rows) {
    samples += k.find("/sample/") != std::string::npos;
    boxes += k.find("/box/") != std::string::npos;
    probs += k.find("/prob/") != std::string::npos;
    mu += k.find("/mu/") != std::string::npos;
  }
  EXPECT_EQ(samples, 1 + 121 + 301 + [&] {  // + the polynomial stage's stored points
    int poly = 0;
    for (const auto& [k, v] : want.rows) poly += k.rfind("2/sample/", 0) == 0;
    return poly;
  }());
  EXPECT_GT(boxes, 10);
  EXPECT_EQ(probs, 3 * 3);  // (stable, s_rgs, all) x rho (1, 0.5, 1.5)
  EXPECT_GT(mu, 0);
  for (int n : {1, 2, 3, 7}) {
    const std::string merged = Sharded(campaign, n, "n" + std::to_string(n));
    ExpectSame(want, Load(merged), std::to_string(n) + " shards");
    const CommandResult cmp = Run("compare " + single + " " + merged + " --json --fail-on-regression");
    EXPECT_EQ(cmp.exit_code, 0) << cmp.out << cmp.err;
    const auto report = nlohmann::json::parse(cmp.out);
    EXPECT_EQ(report["regressions"].size(), 0u);
    EXPECT_EQ(report["improvements"].size(), 0u);
  }
}

TEST_F(ShardMerge, StagesAfterTheMergeRunOnTheMergedDatabase) {
  const std::string campaign = Write(Dir(), "qtw.yaml", kQtw);
  const std::string single = Dir() + "/single.db";
  ASSERT_EQ(Run("run " + campaign + " -q -j 2 --db " + single).exit_code, 0);
  const std::string merged = Sharded(campaign, 3, "qtw");
  // The merge stores the campaign interrupted at the hil stage and says how to finish it.
  {
    Connection c(merged, true);
    EXPECT_EQ(clearrig::db::ReadCampaigns(c, 1, 0).front().status, "interrupted");
    EXPECT_EQ(clearrig::db::ReadStages(c, 1).size(), 3u);  // grid, robustness, random
  }
  const CommandResult r = Run("run " + campaign + " -q -j 2 --db " + merged + " --resume --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The completed stages were taken from the store, not run again; hil flew the merged worst.
  EXPECT_NE(r.err.find("'grid' (grid): completed before, outcome from the store"), std::string::npos) << r.err;
  ExpectSame(Load(single), Load(merged), "qtw, 3 shards + resume");
}

TEST_F(ShardMerge, BadShardArgumentsExit2) {
  const std::string campaign = Write(Dir(), "mh1000.yaml", kMh1000);
  for (const char* bad : {"0/0", "5/4", "-1/3", "4/4", "a/3", "1/", "/3", "1/3/4", "2"}) {
    const CommandResult r = Run("run " + campaign + " -q '--shard=" + std::string(bad) + "' --db " + Dir() + "/bad.db");
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(bad), std::string::npos) << bad << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(Dir() + "/bad.db"));
  // slurm outside a job array, and an array with a step.
  CommandResult r = Run("run " + campaign + " -q --shard slurm --db " + Dir() + "/bad.db");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << r.err;
  const std::string stepped = "env SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=4 SLURM_ARRAY_TASK_COUNT=3 " +
                              ClearanceExe() + " run " + campaign + " -q --shard slurm --db " + Dir() + "/bad.db 2>" + Dir() + "/e.txt";
  const int status = std::system(stepped.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream e(Dir() + "/e.txt");
  const std::string err((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("contiguous"), std::string::npos) << err;
}

TEST_F(ShardMerge, SlurmTaskIdsMapToShards) {
  const std::string campaign = Write(Dir(), "mh1000.yaml", kMh1000);
  // An array 10-12: task 11 is shard 1/3.
  const std::string cmd = "env SLURM_ARRAY_TASK_ID=11 SLURM_ARRAY_TASK_MIN=10 SLURM_ARRAY_TASK_MAX=12 SLURM_ARRAY_TASK_COUNT=3 " +
                          ClearanceExe() + " run " + campaign + " -q -j 2 --shard slurm --db " + Dir() + "/s.db >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  Connection c(Dir() + "/s.db", true);
  auto& s = c.Use("SELECT shard_index, shard_count FROM campaigns");
  ASSERT_TRUE(s.Step());
  EXPECT_EQ(s.Int(0), 1);
  EXPECT_EQ(s.Int(1), 3);
  s.Reset();
}

TEST_F(ShardMerge, MergeRefusesShardsThatDoNotMakeOneCampaign) {
  const std::string campaign = Write(Dir(), "mh1000.yaml", kMh1000);
  std::string other_text = kMh1000;
  other_text.replace(other_text.find("seed: 2009"), 10, "seed: 2010");
  const std::string other = Write(Dir(), "other.yaml", other_text);
  const std::string d = Dir() + "/";
  for (int i = 0; i < 3; ++i)
    ASSERT_EQ(Run("run " + campaign + " -q -j 2 --shard " + std::to_string(i) + "/3 --db " + d + "s" + std::to_string(i) + ".db").exit_code, 0);
  ASSERT_EQ(Run("run " + other + " -q -j 2 --shard 2/3 --db " + d + "o2.db").exit_code, 0);
  ASSERT_EQ(Run("run " + campaign + " -q -j 2 --shard 1/2 --db " + d + "h1.db").exit_code, 0);
  ASSERT_EQ(Run("run " + campaign + " -q -j 2 --db " + d + "whole.db").exit_code, 0);
  struct Case {
    std::string args, file, words;
  };
  const std::vector<Case> cases = {
      {"s0.db s1.db", "s0.db", "shard 2/3 is missing"},
      {"s0.db s1.db s1.db s2.db", "s1.db", "duplicates shard 1/3"},
      {"s0.db s1.db o2.db", "o2.db", "another campaign text"},
      {"s0.db s1.db h1.db", "h1.db", "one of 3 shards"},
      {"s0.db s1.db whole.db", "whole.db", "holds no shard run"},
      {"s0.db s1.db nosuch.db", "nosuch.db", "no such shard database"},
  };
  for (const auto& c : cases) {
    std::string args;
    for (std::size_t p = 0, q; p < c.args.size(); p = q + 1) {
      q = c.args.find(' ', p);
      if (q == std::string::npos) q = c.args.size();
      args += " " + d + c.args.substr(p, q - p);
    }
    const CommandResult r = Run("merge " + d + "out.db" + args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(d + c.file), std::string::npos) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(d + "out.db")) << c.args;
  }
  // An incomplete shard: a stage left interrupted (as a stopped run leaves it) is named.
  std::filesystem::copy_file(d + "s1.db", d + "cut1.db");
  {
    Connection c(d + "cut1.db", false);
    c.Exec("UPDATE stages SET status = 'interrupted' WHERE name = 'monte-carlo'");
  }
  CommandResult r = Run("merge " + d + "out.db " + d + "s0.db " + d + "cut1.db " + d + "s2.db");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d + "cut1.db: is incomplete: stage 'monte-carlo' is interrupted"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--shard 1/3"), std::string::npos) << r.err;
  // A corrupt sample chunk (a truncated blob): refused while merging, nothing left behind.
  std::filesystem::copy_file(d + "s2.db", d + "bad2.db");
  {
    Connection c(d + "bad2.db", false);
    c.Exec("UPDATE sample_chunks SET data = substr(data, 1, 10) WHERE id = (SELECT min(id) FROM sample_chunks)");
  }
  r = Run("merge " + d + "out.db " + d + "s0.db " + d + "s1.db " + d + "bad2.db");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(d + "bad2.db"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d + "out.db"));
  EXPECT_FALSE(std::filesystem::exists(d + "out.db.partial"));
  // OUT exists: refused, and left as it was.
  std::filesystem::copy_file(d + "whole.db", d + "keep.db");
  const Dump before = Load(d + "keep.db");
  r = Run("merge " + d + "keep.db " + d + "s0.db " + d + "s1.db " + d + "s2.db");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists"), std::string::npos) << r.err;
  ExpectSame(before, Load(d + "keep.db"), "untouched OUT");
  // A shard resumed as another shard is refused.
  r = Run("run " + campaign + " -q --shard 0/3 --resume --db " + d + "s1.db");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("holds shard 1/3"), std::string::npos) << r.err;
}

// A shard killed with SIGKILL mid-stage and resumed gives the same merged database.
TEST_F(ShardMerge, KilledShardResumesToTheSameResult) {
  std::string text = kMh1000;
  text.replace(text.find("points: 11, batch: 16"), 21, "points: 61, batch: 16");
  const std::string campaign = Write(Dir(), "big.yaml", text);
  const std::string d = Dir() + "/";
  ASSERT_EQ(Run("run " + campaign + " -q -j 2 --db " + d + "single.db").exit_code, 0);
  ASSERT_EQ(Run("run " + campaign + " -q -j 2 --shard 0/2 --db " + d + "k0.db").exit_code, 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string exe = ClearanceExe();
    const std::string db = d + "k1.db";
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 2);
    execl(exe.c_str(), exe.c_str(), "run", campaign.c_str(), "-q", "-j", "1", "--shard", "1/2", "--db", db.c_str(), nullptr);
    _exit(127);
  }
  // Kill it once some grid batches are stored (bounded wait).
  bool stored = false;
  for (int i = 0; i < 400 && !stored; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    try {
      Connection c(d + "k1.db", true);
      auto& s = c.Use("SELECT count(*) FROM sample_chunks");
      stored = s.Step() && s.Int(0) >= 3;
      s.Reset();
    } catch (const std::exception&) {
    }
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(stored) << "no batch stored before the kill";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the shard finished before it was killed; make its grid larger";
  EXPECT_NE(Run("merge " + d + "early.db " + d + "k0.db " + d + "k1.db").exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(d + "early.db"));
  const CommandResult r = Run("run " + campaign + " -q -j 2 --shard 1/2 --resume --db " + d + "k1.db");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(Run("merge " + d + "m.db " + d + "k0.db " + d + "k1.db").exit_code, 0);
  ExpectSame(Load(d + "single.db"), Load(d + "m.db"), "killed and resumed shard");
}

TEST_F(ShardMerge, SubmitDryRunPrintsTheArrayAndTheDependentMerge) {
  const std::string mh = Write(Dir(), "mh1000.yaml", kMh1000), qtw = Write(Dir(), "qtw.yaml", kQtw);
  const std::string out = Dir() + "/out.db";
  CommandResult r = Run("submit " + mh + " --slurm --shards 3 --partition rig -j 2 --dry-run --db " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string& want : std::vector<std::string>{"#SBATCH --array=0-2\n", "#SBATCH --requeue\n", "#SBATCH --partition=rig\n",
                                  "#SBATCH --cpus-per-task=2\n", "--shard slurm --resume", out + ".shards'/shard-\"${SLURM_ARRAY_TASK_ID}\".db",
                                  "scontrol requeue", " merge '" + out + "'", out + ".shards/shard-2.db'",
                                  "--dependency=afterok:ARRAY_JOB_ID"})
    EXPECT_NE(r.out.find(want), std::string::npos) << want << "\n" << r.out;
  EXPECT_EQ(r.out.find("shard-3.db"), std::string::npos);
  EXPECT_EQ(r.out.find("--db '" + out + "' --resume"), std::string::npos) << "no stage runs after the merge";
  EXPECT_FALSE(std::filesystem::exists(out + ".shards")) << "a dry run writes nothing";
  // A campaign with a hil stage: the merge job finishes it on the merged database.
  r = Run("submit " + qtw + " --slurm --shards 2 --dry-run --db " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(" run '" + qtw + "' --db '" + out + "' --resume"), std::string::npos) << r.out;
  // Refusals: no scheduler, no shards, an existing database, a bad campaign (before any sbatch).
  EXPECT_EQ(Run("submit " + mh + " --dry-run --db " + out).exit_code, 2);
  EXPECT_EQ(Run("submit " + mh + " --slurm --shards 0 --dry-run --db " + out).exit_code, 2);
  std::ofstream(out) << "x";
  r = Run("submit " + mh + " --slurm --dry-run --db " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists"), std::string::npos) << r.err;
  const std::string bad = Write(Dir(), "bad.yaml", std::string(kMh1000) + "  - {name: g2, method: grid, points: 1}\n");
  r = Run("submit " + bad + " --slurm --sbatch false --db " + Dir() + "/new.db");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace clearance::test
