// A driver process for the slow-party tests: flies `--runs` lockstep runs of the QTW tilt-15
// pitch step (tests/rig/rig_fixture.h) on a rig already on the domain and writes each run's
// recording to DIR/run-I.rec (written to run-I.tmp, then renamed), so that a test can SIGSTOP
// the driver itself mid-run and judge what it recorded. Exit 0 when every run was flown
// (whatever its outcome), 1 when the nodes never appeared, 2 on bad arguments.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "rig/recording_file.h"
#include "rig/rig_client.h"
#include "tests/rig/rig_fixture.h"

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: rig_test_driver DOMAIN PROFILE RUNS STEPS OUTDIR PROGRESS_TIMEOUT_MS\n");
    return 2;
  }
  clearrig::rig::RigClientOptions o;
  o.dds.domain = std::atoi(argv[1]);
  o.dds.profile_path = argv[2];
  o.dds.name = "rig-test-driver";
  const int runs = std::atoi(argv[3]);
  const auto steps = static_cast<uint64_t>(std::atoll(argv[4]));
  const std::string dir = argv[5];
  o.progress_timeout = std::chrono::milliseconds(std::atoi(argv[6]));
  clearrig::rig::RigClient client(o);
  if (!client.WaitForNodes(std::chrono::seconds(15))) return 1;
  for (int i = 0; i < runs; ++i) {
    const clearrig::rig::Recording rec = client.Fly(clearrig::test::QtwPoint("15", steps));
    const std::string tmp = dir + "/run-" + std::to_string(i) + ".tmp";
    clearrig::rig::SaveRecording(rec, tmp);
    std::rename(tmp.c_str(), (dir + "/run-" + std::to_string(i) + ".rec").c_str());
    std::printf("run %d: %s %s\n", i, clearrig::rig::RunOutcomeName(rec.outcome), rec.message.c_str());
    std::fflush(stdout);
    // As the campaign's rig does on an attached rig (RigFlier::Heal): a fresh participant.
    if (rec.outcome == clearrig::rig::RunOutcome::kRigFault) {
      client.Reconnect();
      client.WaitForNodes(std::chrono::seconds(15));
    }
  }
  return 0;
}
