// Echo peer of bench_rig's bare Fast DDS ping-pong (always a DdsNode on the project's profile:
// loopback, or the lab settings of its environment when bench_rig starts it in another
// namespace, rig/lab_network.h).
//   bench_rig_peer DOMAIN SECONDS
// Answers every SensorFrame on clearrig/bench/ping with an ActuatorFrame of the same run and
// step on clearrig/bench/pong; QoS are those of clearrig/sensors and clearrig/actuators (DdsNode
// falls back to the profile of the type's default topic). It waits and takes exactly like
// rig-scas (Reader::Wait, then Take until empty), so the ping-pong is the rig's transport floor.
// Exits after SECONDS or on a ping with step == UINT64_MAX.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "rig/dds_node.h"

using namespace clearrig;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bench_rig_peer DOMAIN SECONDS\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const double seconds = std::atof(argv[2]);
  try {
    rig::DdsNode node({domain, "", rig::kLoopbackProfile, "bench_rig_peer"});
    auto ping = node.MakeReader<idl::SensorFrame>("clearrig/bench/ping");
    auto pong = node.MakeWriter<idl::ActuatorFrame>("clearrig/bench/pong");
    idl::SensorFrame s;
    idl::ActuatorFrame a;
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end) {
      ping->Wait(std::chrono::milliseconds(50));
      while (ping->Take(s)) {
        if (s.step() == std::numeric_limits<uint64_t>::max()) return 0;
        a.run_id(s.run_id());
        a.step(s.step());
        a.timestamp_sample_ns(s.timestamp_sample_ns());
        a.timestamp_ns(static_cast<uint64_t>(Clock::now().time_since_epoch().count()));
        a.u_cmd()[0] = s.y()[0];
        pong->Write(a);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_rig_peer: %s\n", e.what());
    return 1;
  }
  return 0;
}
