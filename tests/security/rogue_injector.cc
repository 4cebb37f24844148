// rogue-injector (issue 17, tests only): a participant without a certificate on the rig's
// domain, as a stranger on the lab network would run it: it writes actuator frames, plant
// configurations and run commands and reads sensor frames for --seconds, then prints what it
// achieved as one JSON line: the most readers/writers of the rig each of its endpoints ever
// matched, the samples it wrote and the sensor frames it got. Against a secure rig every match
// count and the frames read must stay 0 (tests/lab/lab_rig_test.sh case secure).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "rig/dds_node.h"

using namespace clearrig;

int main(int argc, char** argv) {
  CLI::App app{"rogue-injector: an unauthenticated participant that tries to drive and read a rig (tests only)"};
  int domain = 0;
  double seconds = 5.0;
  app.add_option("--domain", domain, "DDS domain")->check(CLI::Range(0, 232));
  app.add_option("--seconds", seconds, "how long to try")->check(CLI::Range(0.5, 120.0));
  CLI11_PARSE(app, argc, argv);
  rig::DdsNodeOptions o;
  o.domain = domain;
  o.name = "rogue-injector";  // no security_dir: no certificate, whatever the environment says
  o.security_dir = std::string();
  rig::DdsNode node(o);
  auto actuators = node.MakeWriter<idl::ActuatorFrame>();
  auto config = node.MakeWriter<idl::PlantConfig>();
  auto control = node.MakeWriter<idl::RunControl>();
  auto sensors = node.MakeReader<idl::SensorFrame>();
  int max_act = 0, max_cfg = 0, max_ctl = 0, max_sen = 0;
  long written = 0, read = 0;
  idl::ActuatorFrame a;
  for (int i = 0; i < 8; ++i) a.u_cmd()[static_cast<size_t>(i)] = 100.0;  // full deflection
  idl::RunControl c;
  c.command(idl::CMD_ABORT);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (uint64_t k = 0; std::chrono::steady_clock::now() < end; ++k) {
    a.step(k % 1000);  // no run id is known to a stranger: try small ones and a spread of guesses
    for (uint64_t guess : {k % 8, k << 24, k}) {
      a.run_id(guess);
      written += actuators->Write(a) ? 1 : 0;
    }
    if (k % 100 == 0) {
      idl::PlantConfig p;
      p.run_id(k + 1);
      written += config->Write(p) ? 1 : 0;
      written += control->Write(c) ? 1 : 0;
    }
    idl::SensorFrame s;
    while (sensors->Take(s)) ++read;
    max_act = std::max(max_act, actuators->matched());
    max_cfg = std::max(max_cfg, config->matched());
    max_ctl = std::max(max_ctl, control->matched());
    max_sen = std::max(max_sen, sensors->matched());
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("{\"actuators_matched\": %d, \"config_matched\": %d, \"control_matched\": %d, \"sensors_matched\": %d, "
              "\"written\": %ld, \"sensor_frames_read\": %ld}\n",
              max_act, max_cfg, max_ctl, max_sen, written, read);
  return 0;
}
