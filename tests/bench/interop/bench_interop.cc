// bench_interop (issue 21): lockstep throughput of a third-party SCAS (C on Cyclone DDS 0.10,
// tests/interop/cyclone_scas) against the reference rig-scas (Fast DDS 2.9), each flying the
// same QTW run on a fresh rig-plant, alternating A B / B A in this one process so that the
// machine's drift cancels in the ratio. Figures: steps/s in the loop (sensor timestamps of the
// trace) and per Fly (wall, with set-up); the two runs' frames must be bit-identical.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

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

struct Figures {
  bool ok = false;
  double loop_steps_per_s = 0.0;  // in the loop: (N - 1) / (last - first sensor timestamp)
  double fly_steps_per_s = 0.0;   // N / Fly wall (configuration, READY wait, trace collection)
  rig::Recording rec;
};

// A fresh plant and SCAS `exe` (name `name`) on `domain`; a warm-up run, then the measured one.
Figures Measure(const std::string& exe, const std::string& name, int domain, uint64_t steps) {
  const std::string d = std::to_string(domain);
  rig::ChildProcess plant = rig::ChildProcess::Spawn({CLEARRIG_RIG_PLANT, "--domain", d, "--exit-with-parent"}, {}, true);
  rig::ChildProcess scas = rig::ChildProcess::Spawn({exe, "--domain", d, "--name", name}, {}, true);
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
    const auto t0 = Clock::now();
    f.rec = client.Fly(QtwRun(steps));
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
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
  std::vector<double> ratio_loop, ratio_fly, ref_loop, cyc_loop;
  bool identical = true;
  std::printf("| pair | rig-scas steps/s (loop) | cyclone-scas steps/s (loop) | ratio loop | rig-scas steps/s (Fly) | cyclone-scas steps/s (Fly) | ratio Fly |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int p = 0; p < pairs; ++p) {
    Figures a, b;
    if (p % 2 == 0) {
      a = Measure(CLEARRIG_RIG_SCAS, "rig-scas", domain, steps);
      b = Measure(cyclone, "cyclone-scas", domain, steps);
    } else {
      b = Measure(cyclone, "cyclone-scas", domain, steps);
      a = Measure(CLEARRIG_RIG_SCAS, "rig-scas", domain, steps);
    }
    if (!a.ok || !b.ok) return 1;
    identical = identical && rig::BitIdentical(a.rec, b.rec);
    ratio_loop.push_back(b.loop_steps_per_s / a.loop_steps_per_s);
    ratio_fly.push_back(b.fly_steps_per_s / a.fly_steps_per_s);
    ref_loop.push_back(a.loop_steps_per_s);
    cyc_loop.push_back(b.loop_steps_per_s);
    std::printf("| %d%s | %.0f | %.0f | %.2f | %.0f | %.0f | %.2f |\n", p + 1, p % 2 == 0 ? " (A B)" : " (B A)", a.loop_steps_per_s,
                b.loop_steps_per_s, ratio_loop.back(), a.fly_steps_per_s, b.fly_steps_per_s, ratio_fly.back());
    std::fflush(stdout);
  }
  std::printf("\nmedian cyclone-scas / rig-scas: %.2f in the loop, %.2f per Fly (%d pairs, %llu steps, QTW tilt 15 schedule A, 1 kHz lockstep); "
              "median steps/s in the loop: rig-scas %.0f, cyclone-scas %.0f; frames bit-identical: %s\n",
              Median(ratio_loop), Median(ratio_fly), pairs, static_cast<unsigned long long>(steps), Median(ref_loop), Median(cyc_loop),
              identical ? "yes" : "NO");
  return identical ? 0 : 1;
}
