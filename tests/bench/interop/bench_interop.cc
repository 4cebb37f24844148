// bench_interop (issue 21): lockstep throughput of a third-party SCAS (C on Cyclone DDS 0.10,
// tests/interop/cyclone_scas) against the reference rig-scas (Fast DDS 2.9), each flying the
// same QTW run on a fresh rig-plant, alternating A B C / C B A in this one process so that the
// machine's drift cancels in the ratio. C is rig-scas on a UDP-only profile (no shared-memory
// transport): the Cyclone SCAS talks UDP to the plant, so C separates the transport from the
// implementation. Figures: steps/s in the loop (sensor timestamps of the trace) and per Fly
// (wall, with set-up); the runs' frames must be bit-identical.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <fstream>
#include <iterator>
#include <sstream>

#include <CLI/CLI.hpp>

#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "rig/child_process.h"
#include "rig/rig_client.h"
#include "rig/test_point.h"

namespace rig = clearrig::rig;
using Clock = std::chrono::steady_clock;

namespace {

rig::RunConfig QtwRun(uint64_t steps) {
  auto model = clearance::models::MakeBuiltinModel("qtw");
  auto scas = clearance::models::MakeBuiltinScas("qtw", "A");
  const auto* pi = dynamic_cast<const clearance::models::PiRateScas*>(scas.get());
  rig::RunConfig c = rig::PointConfig(*model, *pi, model->OperatingPoint("15"), "15");
  c.mode = rig::StepMode::kLockstep;
  c.plant_rate_hz = 1000.0;
  c.num_steps = steps;
  c.manoeuvre.amplitude_rad = 0.05;
  c.manoeuvre.start_s = 0.1;
  return c;
}

// CPU time (user + system) of process `pid` so far, s (/proc/PID/stat fields 14 and 15).
double ProcessCpuS(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  double ticks = 0.0;
  for (int i = 3; i <= 15 && rest >> field; ++i)
    if (i >= 14) ticks += std::stod(field);
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

struct Figures {
  bool ok = false;
  double scas_cpu_ms_per_kstep = 0.0;   // the SCAS process's CPU per 1000 steps
  double plant_cpu_ms_per_kstep = 0.0;
  double loop_steps_per_s = 0.0;  // in the loop: (N - 1) / (last - first sensor timestamp)
  double fly_steps_per_s = 0.0;   // N / Fly wall (configuration, READY wait, trace collection)
  rig::Recording rec;
};

// A fresh plant and SCAS `exe` (name `name`) on `domain`; a warm-up run, then the measured one.
Figures Measure(const std::string& exe, const std::string& name, int domain, uint64_t steps,
                const std::vector<std::string>& extra = {}) {
  const std::string d = std::to_string(domain);
  rig::ChildProcess plant = rig::ChildProcess::Spawn({CLEARRIG_RIG_PLANT, "--domain", d, "--exit-with-parent"}, {}, true);
  std::vector<std::string> argv = {exe, "--domain", d, "--name", name};
  argv.insert(argv.end(), extra.begin(), extra.end());
  rig::ChildProcess scas = rig::ChildProcess::Spawn(argv, {}, true);
  rig::RigClientOptions o;
  o.dds.domain = domain;
  Figures f;
  {
    rig::RigClient client(o);
    if (!client.WaitForNodes(std::chrono::seconds(15))) {
      std::fprintf(stderr, "bench_interop: %s: nodes not up\n", name.c_str());
      return f;
    }
    (void)client.Fly(QtwRun(2000));  // warm-up: discovery, first-run allocations
    const double scas0 = ProcessCpuS(scas.pid()), plant0 = ProcessCpuS(plant.pid());
    const auto t0 = Clock::now();
    f.rec = client.Fly(QtwRun(steps));
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    f.scas_cpu_ms_per_kstep = (ProcessCpuS(scas.pid()) - scas0) * 1e6 / static_cast<double>(steps);
    f.plant_cpu_ms_per_kstep = (ProcessCpuS(plant.pid()) - plant0) * 1e6 / static_cast<double>(steps);
    f.ok = f.rec.outcome == rig::RunOutcome::kCompleted && f.rec.sensors.size() == steps;
    if (f.ok) {
      const double span = static_cast<double>(f.rec.sensors.back().timestamp_ns - f.rec.sensors.front().timestamp_ns) / 1e9;
      f.loop_steps_per_s = static_cast<double>(steps - 1) / span;
      f.fly_steps_per_s = static_cast<double>(steps) / wall;
    } else {
      std::fprintf(stderr, "bench_interop: %s: %s\n", name.c_str(), f.rec.message.c_str());
    }
    client.ShutdownNodes();
  }
  scas.Stop();
  plant.Stop();
  return f;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_interop: lockstep steps/s of the Cyclone DDS SCAS vs rig-scas on the same plant (issue 21)"};
  uint64_t steps = 20000;
  int pairs = 5, domain = 227;
  std::string cyclone = CLEARRIG_CYCLONE_SCAS;
  app.add_option("--steps", steps, "lockstep steps per measured run")->check(CLI::Range(1000, 1000000));
  app.add_option("--pairs", pairs, "alternating pairs (A B, then B A, ...)")->check(CLI::Range(1, 20));
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  app.add_option("--cyclone-scas", cyclone, "the Cyclone DDS SCAS executable");
  CLI11_PARSE(app, argc, argv);
  // The loopback profile without its shared-memory transport, for configuration C.
  const char* profile_env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  std::ifstream in(profile_env != nullptr ? profile_env : CLEARRIG_DDS_PROFILE_FILE);
  std::stringstream xml;
  xml << in.rdbuf();
  std::string text = xml.str();
  const std::string shm = "<transport_id>clearrig_shm</transport_id>";
  const auto at = text.find(shm, text.find("<userTransports>"));
  if (at == std::string::npos) {
    std::fprintf(stderr, "bench_interop: no shared-memory transport in the profile\n");
    return 1;
  }
  text.erase(at, shm.size());
  const std::string udp_profile = "/tmp/bench_interop_udp_profile_" + std::to_string(::getpid()) + ".xml";
  std::ofstream(udp_profile) << text;

  struct Config {
    const char* label;
    std::string exe, name;
    std::vector<std::string> extra;
    std::vector<double> loop, fly, scas_cpu, plant_cpu;
  };
  std::vector<Config> configs = {{"rig-scas (Fast DDS, SHM)", CLEARRIG_RIG_SCAS, "rig-scas", {}, {}, {}, {}, {}},
                                 {"cyclone-scas (Cyclone DDS, UDP)", cyclone, "cyclone-scas", {}, {}, {}, {}, {}},
                                 {"rig-scas (Fast DDS, UDP only)", CLEARRIG_RIG_SCAS, "rig-scas", {"--dds-profile", udp_profile}, {}, {}, {}, {}}};
  std::vector<double> ratio_loop, ratio_udp;
  bool identical = true;
  std::printf("| pair | order | rig-scas SHM steps/s | cyclone-scas steps/s | rig-scas UDP steps/s | cyclone / rig-scas SHM | cyclone / rig-scas UDP |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int p = 0; p < pairs; ++p) {
    std::vector<Figures> f(configs.size());
    for (size_t i = 0; i < configs.size(); ++i) {
      const size_t c = p % 2 == 0 ? i : configs.size() - 1 - i;
      f[c] = Measure(configs[c].exe, configs[c].name, domain, steps, configs[c].extra);
      if (!f[c].ok) return 1;
      configs[c].loop.push_back(f[c].loop_steps_per_s);
      configs[c].fly.push_back(f[c].fly_steps_per_s);
      configs[c].scas_cpu.push_back(f[c].scas_cpu_ms_per_kstep);
      configs[c].plant_cpu.push_back(f[c].plant_cpu_ms_per_kstep);
    }
    identical = identical && rig::BitIdentical(f[0].rec, f[1].rec) && rig::BitIdentical(f[0].rec, f[2].rec);
    ratio_loop.push_back(f[1].loop_steps_per_s / f[0].loop_steps_per_s);
    ratio_udp.push_back(f[1].loop_steps_per_s / f[2].loop_steps_per_s);
    std::printf("| %d | %s | %.0f | %.0f | %.0f | %.2f | %.2f |\n", p + 1, p % 2 == 0 ? "A B C" : "C B A", f[0].loop_steps_per_s,
                f[1].loop_steps_per_s, f[2].loop_steps_per_s, ratio_loop.back(), ratio_udp.back());
    std::fflush(stdout);
  }
  std::remove(udp_profile.c_str());
  std::printf("\nsteps/s in the loop (per Fly, with set-up), median of %d: ", pairs);
  for (const auto& c : configs) std::printf("%s %.0f (%.0f); ", c.label, Median(c.loop), Median(c.fly));
  std::printf("\nCPU ms per 1000 steps, median (SCAS process / plant process): ");
  for (const auto& c : configs) std::printf("%s %.1f / %.1f; ", c.label, Median(c.scas_cpu), Median(c.plant_cpu));
  std::printf("\nmedian ratio cyclone-scas / rig-scas: %.2f (rig-scas on SHM), %.2f (rig-scas on UDP only); %llu steps, QTW tilt 15 "
              "schedule A, 1 kHz lockstep; frames bit-identical across the three: %s\n",
              Median(ratio_loop), Median(ratio_udp), static_cast<unsigned long long>(steps), identical ? "yes" : "NO");
  return identical ? 0 : 1;
}
