// `clearance submit FILE --slurm`: runs a campaign on a Slurm cluster (docs/cluster.md) as a job
// array of shards (`clearance run --shard slurm`, requeued when a node fails or a shard is
// killed) and a merge job that depends on it (afterok) and then runs the stages that come after
// the merge (hil). Slurm is the scheduler; ClearRig only writes and submits the two scripts.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "clearance/campaign/campaign.h"
#include "clearance/cli/command.h"
#include "clearance/runner/runner.h"
#include "clearance/util/error.h"
#include "clearance/util/log.h"

namespace clearance::cli {
namespace {

namespace fs = std::filesystem;

struct SubmitArgs {
  std::string campaign;
  bool slurm = false;
  int shards = 4;
  std::string partition;
  std::string db;
  std::string work_dir;
  int jobs = 1;
  bool dry_run = false;
  std::string sbatch = "sbatch";
  std::string clearance;  // "" = this executable
  std::string rig_licence;  // Slurm licence of the rig stations ("" = none asked)
};

// Single-quoted for sh: safe for any path.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("clearance") : p.string();
}

// The job array: one task per shard, each into its own database, resumed when requeued.
std::string ArrayScript(const SubmitArgs& a, const CampaignSpec& spec, const std::string& exe, const fs::path& file,
                        const fs::path& dir) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=clearrig-shards\n"
    << "#SBATCH --array=0-" << a.shards - 1 << "\n"
    << "#SBATCH --requeue\n"
    << "#SBATCH --cpus-per-task=" << a.jobs << "\n"
    << "#SBATCH --output=" << (dir / "shard-%a.log").string() << "\n"
    << "#SBATCH --open-mode=append\n";
  if (!a.partition.empty()) s << "#SBATCH --partition=" << a.partition << "\n";
  s << "# ClearRig: shard ${SLURM_ARRAY_TASK_ID} of " << a.shards << " of campaign '" << spec.name << "' (text hash "
    << spec.hash.substr(0, 16) << "), written by clearance submit.\n"
    << "# The shard runs as an srun step in the background, so that this script outlives a SIGKILL of it\n"
    << "# (scancel --signal=KILL JOB_TASK.0, the OOM killer, a crashed process): it then requeues its own\n"
    << "# task and --resume continues from the stored batches. (scancel --signal=KILL JOB_TASK without a\n"
    << "# step is a cancel in Slurm: nothing requeues a cancelled task.)\n"
    << "set -u\n"
    << "srun --ntasks=1 --cpus-per-task=\"${SLURM_CPUS_PER_TASK:-1}\" \\\n"
    << "  " << Quote(exe) << " run " << Quote(file.string()) << " --shard slurm --resume --quiet --jobs \"${SLURM_CPUS_PER_TASK:-1}\" \\\n"
    << "  --db " << Quote(dir.string()) << "/shard-\"${SLURM_ARRAY_TASK_ID}\".db &\n"
    << "child=$!\n"
    << "trap 'kill -TERM \"$child\" 2>/dev/null' TERM INT\n"
    << "wait \"$child\"; rc=$?\n"
    << "if [ \"$rc\" -eq 137 ]; then\n"
    << "  echo \"clearrig: shard ${SLURM_ARRAY_TASK_ID} was killed (SIGKILL); requeueing it\" >&2\n"
    << "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n"
    << "  sleep 300  # the requeue ends this attempt; exiting 137 first would fail afterok of the array\n"
    << "  exit 1\n"
    << "fi\n"
    << "exit \"$rc\"\n";
  return s.str();
}

// The merge: every shard database into OUT, then the stages that run after the merge.
// `stations`: the rig stations the stages after the merge fly on (0: none fly).
std::string MergeScript(const SubmitArgs& a, const std::string& exe, const fs::path& file, const fs::path& dir,
                        const fs::path& out, bool after_merge, std::size_t stations) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=clearrig-merge\n"
    << "#SBATCH --cpus-per-task=" << a.jobs << "\n"
    << "#SBATCH --output=" << (dir / "merge.log").string() << "\n";
  if (!a.partition.empty()) s << "#SBATCH --partition=" << a.partition << "\n";
  // The rig stations are a cluster licence (slurm.conf Licenses=rig:N): a job flying on k
  // stations holds k of them, so jobs never fly more at once than the lab has stations.
  if (!a.rig_licence.empty() && stations > 0) s << "#SBATCH --licenses=" << a.rig_licence << ":" << stations << "\n";
  s << "# ClearRig: merges the " << a.shards << " shard databases (runs after the array, afterok).\n"
    << "set -eu\n"
    << Quote(exe) << " merge " << Quote(out.string());
  for (int i = 0; i < a.shards; ++i) s << " \\\n  " << Quote((dir / ("shard-" + std::to_string(i) + ".db")).string());
  s << "\n";
  if (after_merge)
    s << "# Stages that read earlier results or fly the rig run here, on the merged database.\n"
      << Quote(exe) << " run " << Quote(file.string()) << " --db " << Quote(out.string())
      << " --resume --quiet --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n";
  return s.str();
}

// Runs `command` through sh; returns its stdout (trimmed). Throws on a non-zero exit.
std::string Capture(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(command.c_str(), "r"), pclose);
  if (!p) throw std::runtime_error("cannot run: " + command);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p.get())) out += buf;
  const int status = pclose(p.release());
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r' || out.back() == ' ')) out.pop_back();
  if (status != 0) throw std::runtime_error("'" + command + "' failed (status " + std::to_string(status) + "): " + out);
  return out;
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
std::string JobId(const std::string& parsable) { return parsable.substr(0, parsable.find(';')); }

int SubmitCommand(const SubmitArgs& a) {
  if (!a.slurm) throw InputError("", 0, 0, "--slurm", "the only scheduler is Slurm: give --slurm");
  const CampaignSpec spec = LoadCampaign(a.campaign);
  const std::vector<MethodPtr> methods = BuildMethods(spec);  // a bad campaign fails before anything is submitted
  bool after_merge = false;
  for (const auto& p : PlanShards(methods, a.shards)) after_merge = after_merge || p.role == ShardRole::kAfterMerge;
  const fs::path file = fs::absolute(a.campaign);
  const fs::path out = fs::absolute(a.db.empty() ? fs::path(a.campaign).stem().string() + ".db" : a.db);
  const fs::path dir = fs::absolute(a.work_dir.empty() ? out.string() + ".shards" : a.work_dir);
  if (fs::exists(out)) throw InputError(out.string(), 0, 0, "--db", "exists; the merge writes a new database (remove it or choose another --db)");
  const std::string exe = a.clearance.empty() ? SelfPath() : a.clearance;
  bool flies = false;
  for (const auto& m : methods) flies = flies || m->needs_rig();
  const std::size_t stations = flies ? std::max<std::size_t>(1, spec.rig.stations.size()) : 0;
  const std::string array = ArrayScript(a, spec, exe, file, dir),
                    merge = MergeScript(a, exe, file, dir, out, after_merge, stations);
  const fs::path array_path = dir / "shards.sbatch", merge_path = dir / "merge.sbatch";
  const std::string submit_array = a.sbatch + " --parsable " + Quote(array_path.string());
  const std::string submit_merge = a.sbatch + " --parsable --dependency=afterok:ARRAY_JOB_ID --kill-on-invalid-dep=yes " + Quote(merge_path.string());
  if (a.dry_run) {
    std::cout << "# " << array_path.string() << "\n" << array << "\n# " << merge_path.string() << "\n" << merge
              << "\n# would run:\n" << submit_array << "\n" << submit_merge << "\n";
    return kExitOk;
  }
  fs::create_directories(dir);
  for (const auto& [path, text] : {std::pair{array_path, array}, std::pair{merge_path, merge}}) {
    std::ofstream f(path);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path.string());
  }
  const std::string array_id = JobId(Capture(submit_array));
  std::string merge_cmd = submit_merge;
  merge_cmd.replace(merge_cmd.find("ARRAY_JOB_ID"), 12, array_id);
  const std::string merge_id = JobId(Capture(merge_cmd));
  std::cout << "array job " << array_id << " (" << a.shards << " shards, databases in " << dir.string() << ")\n"
            << "merge job " << merge_id << " (afterok:" << array_id << ")\n"
            << "merged database: " << out.string() << "\n";
  log::Info("submitted campaign '" + spec.name + "': array job " + array_id + ", merge job " + merge_id);
  return kExitOk;
}

}  // namespace

void RegisterSubmitCommand(CLI::App& app) {
  AddCommand(app, "submit", "Run a campaign on a Slurm cluster: a job array of shards and a merge job", [](CLI::App* cmd) {
    auto a = std::make_shared<SubmitArgs>();
    cmd->add_option("campaign", a->campaign, "Campaign file (YAML, see docs/campaign.md)")->required();
    cmd->add_flag("--slurm", a->slurm, "Submit to Slurm (sbatch)");
    cmd->add_option("--shards", a->shards, "Number of shards (array tasks)")->check(CLI::Range(1, 100000))->capture_default_str();
    cmd->add_option("--partition", a->partition, "Slurm partition of both jobs (default: the cluster's)");
    cmd->add_option("--db", a->db, "Merged database (default: CAMPAIGN.db in this directory; must not exist)");
    cmd->add_option("--work-dir", a->work_dir, "Shard databases, scripts and logs (default: DB.shards)");
    cmd->add_option("--jobs,-j", a->jobs, "CPUs per shard (--cpus-per-task, clearance --jobs)")->check(CLI::Range(1, 1024))->capture_default_str();
    cmd->add_flag("--dry-run", a->dry_run, "Print the scripts and the sbatch commands; submit nothing");
    cmd->add_option("--sbatch", a->sbatch, "sbatch command")->capture_default_str();
    cmd->add_option("--clearance", a->clearance, "clearance executable the jobs run (default: this one)");
    cmd->add_option("--rig-licence", a->rig_licence,
                    "Slurm licence of the rig stations (slurm.conf Licenses=NAME:N): the job that flies hil stages "
                    "asks for one per station the campaign flies on (sbatch --licenses=NAME:k)");
    return [a] { return SubmitCommand(*a); };
  });
}

}  // namespace clearance::cli
