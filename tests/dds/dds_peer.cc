// Helper process for the multi-process DDS tests (always on the project's loopback profile).
//   dds_peer echo DOMAIN SECONDS        echoes every sample of every IDL type from clearrig/<t>
//                                       to clearrig/echo/<t>, exits after SECONDS or CMD_SHUTDOWN
//   dds_peer discover DOMAIN ID N SECONDS  publishes NodeStatus(node_id=ID) and exits 0 once it
//                                       has seen N distinct node ids (itself included), 1 on timeout
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>

#include "rig/dds_node.h"

using namespace clearrig;
using Clock = std::chrono::steady_clock;

namespace {

template <class T>
struct Echo {
  std::unique_ptr<rig::Reader<T>> in;
  std::unique_ptr<rig::Writer<T>> out;
  Echo(rig::DdsNode& node)
      : in(node.MakeReader<T>()),
        out(node.MakeWriter<T>(std::string("clearrig/echo/") + rig::TopicTraits<T>::kTypeName)) {}
  int Pump() {
    int n = 0;
    T s;
    while (in->Take(s)) {
      out->Write(s);
      ++n;
    }
    return n;
  }
};

int RunEcho(int domain, double seconds) {
  rig::DdsNode node({domain, "", rig::kLoopbackProfile, "dds_peer_echo"});
  Echo<idl::PlantConfig> e1(node);
  Echo<idl::RunControl> e2(node);
  Echo<idl::SensorFrame> e3(node);
  Echo<idl::ActuatorFrame> e4(node);
  Echo<idl::PilotCommand> e5(node);
  Echo<idl::NodeStatus> e6(node);
  Echo<idl::CampaignProgress> e7(node);
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    e1.Pump();
    // A RunControl with command CMD_SHUTDOWN and run_id 0 ends the helper (after echoing it).
    idl::RunControl rc;
    while (e2.in->Take(rc)) {
      e2.out->Write(rc);
      if (rc.command() == idl::CMD_SHUTDOWN && rc.run_id() == 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        return 0;
      }
    }
    e3.Pump();
    e4.Pump();
    e5.Pump();
    e6.Pump();
    e7.Pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return 0;
}

int RunDiscover(int domain, uint32_t id, size_t n, double seconds) {
  rig::DdsNode node({domain, "", rig::kLoopbackProfile, "dds_peer_" + std::to_string(id)});
  auto w = node.MakeWriter<idl::NodeStatus>();
  auto r = node.MakeReader<idl::NodeStatus>();
  idl::NodeStatus me;
  me.node_id(id);
  me.kind(idl::NODE_KIND_DRIVER);
  std::set<uint32_t> seen;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  auto last_write = Clock::now() - std::chrono::seconds(1);
  while (Clock::now() < end) {
    if (Clock::now() - last_write > std::chrono::milliseconds(100)) {
      me.timestamp_ns(static_cast<uint64_t>(Clock::now().time_since_epoch().count()));
      me.loops(seen.size());
      w->Write(me);
      last_write = Clock::now();
    }
    idl::NodeStatus s;
    while (r->Take(s)) seen.insert(s.node_id());
    if (seen.size() >= n) {
      // Keep publishing a little so the others also complete.
      const auto linger = Clock::now() + std::chrono::milliseconds(1000);
      while (Clock::now() < linger) {
        me.loops(seen.size());
        w->Write(me);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      std::printf("node %u saw %zu nodes\n", id, seen.size());
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fprintf(stderr, "node %u saw only %zu of %zu nodes\n", id, seen.size(), n);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 4 && std::string(argv[1]) == "echo") {
    return RunEcho(std::atoi(argv[2]), std::atof(argv[3]));
  }
  if (argc >= 6 && std::string(argv[1]) == "discover") {
    return RunDiscover(std::atoi(argv[2]), static_cast<uint32_t>(std::atoi(argv[3])),
                       static_cast<size_t>(std::atoi(argv[4])), std::atof(argv[5]));
  }
  std::fprintf(stderr, "usage: dds_peer echo DOMAIN SECONDS | discover DOMAIN ID N SECONDS\n");
  return 2;
}
