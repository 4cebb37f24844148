// libFuzzer harness: every DDS message the rig nodes accept, from raw bytes through CDR
// decoding (the nodes' type supports, rig/topics.h, no participant) to the conversion and validation of
// rig/convert.h, and for a PlantConfig on to the plant's set-up (PlantEmulator::Configure and a
// few steps). docs/ci.md, "Fuzzing".
//
// Input: byte 0 selects the type (mod 5: PlantConfig, RunControl, SensorFrame, ActuatorFrame,
// PilotCommand); the rest is the serialized payload as it arrives from the wire (encapsulation
// header + CDR). Findings: an exception out of deserialize (other than fastcdr's own, see
// Decode) or of a noexcept conversion, a
// PlantConfig FromIdl refuses with anything but std::invalid_argument, an accepted config that
// breaks what the plant relies on (non-finite matrices, sizes beyond the IDL bounds, rate outside
// (0, 1e6] Hz, an unterminated or too long name, a frame period or run length that does not
// fit, a non-finite discretized plant), an accepted config that does not round-trip, an
// accepted frame with non-finite values or out-of-bound counts; crashes and sanitizer reports.
//
// Seeds: CLEARRIG_FUZZ_WRITE_SEEDS=DIR ./fuzz_dds_messages writes one valid sample of each type
// (serialized with the same PubSubTypes) into DIR and exits.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "idl_gen/clearrigPubSubTypes.h"
#include "rig/convert.h"
#include "rig/plant_emulator.h"
#include "rig/topics.h"
#include "tests/dds/small_config.h"

namespace {

using namespace clearrig;

[[noreturn]] void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_dds_messages: %s\n", what.c_str());
  std::abort();
}

// Deserializes `bytes` into `msg` with `type`; false when the decoder refuses them.
template <class Msg>
bool Decode(eprosima::fastdds::dds::TopicDataType& type, const std::uint8_t* bytes,
            std::size_t size, Msg& msg) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, bytes, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    // The nodes' type support (rig/topics.h, GuardedPubSubType): the generated deserialize
    // throws BadParamException for a payload that is not CDR; the guard refuses it, so any
    // exception here is a finding.
    return type.deserialize(&payload, &msg);
  } catch (const std::exception& e) {
    Finding(std::string("deserialize threw: ") + e.what());
  } catch (...) {
    Finding("deserialize threw a non-std exception");
  }
}

template <class Msg>
std::vector<std::uint8_t> Encode(eprosima::fastdds::dds::TopicDataType& type, Msg& msg) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) Finding("serialize failed");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

bool GoodName(const std::string& s) {
  return s.size() < static_cast<std::size_t>(rig::kNameLen) && s.find('\0') == std::string::npos;
}

void CheckAcceptedConfig(const rig::RunConfig& c) {
  const auto& ss = c.model;
  const int n = ss.num_states(), m = ss.num_inputs(), p = ss.num_outputs();
  if (n < 1 || n > rig::kMaxStates || m < 1 || m > rig::kMaxInputs || p < 1 || p > rig::kMaxOutputs)
    Finding("accepted config with sizes beyond the bounds");
  if (ss.a.rows() != n || ss.a.cols() != n || ss.b.rows() != n || ss.b.cols() != m ||
      ss.c.rows() != p || ss.c.cols() != n || ss.d.rows() != p || ss.d.cols() != m ||
      c.x0.size() != n)
    Finding("accepted config with inconsistent matrix sizes");
  if (!ss.a.allFinite() || !ss.b.allFinite() || !ss.c.allFinite() || !ss.d.allFinite() ||
      !c.x0.allFinite())
    Finding("accepted config with non-finite matrices");
  if (!(c.plant_rate_hz > 0.0 && c.plant_rate_hz <= 1e6)) Finding("accepted rate outside (0, 1e6]");
  if (c.num_steps < 1) Finding("accepted num_steps 0");
  for (const auto* s : {&c.model_name, &c.point_name, &c.schedule_name})
    if (!GoodName(*s)) Finding("accepted a bad name");
  for (const auto* v : {&ss.state_names, &ss.input_names, &ss.output_names})
    for (const auto& s : *v)
      if (!GoodName(s)) Finding("accepted a bad channel name");
  for (const auto& [k, v] : c.params) {
    if (!GoodName(k) || !std::isfinite(v)) Finding("accepted a bad parameter");
  }
  for (const auto& g : c.law.gain_names)
    if (!GoodName(g)) Finding("accepted a bad gain name");
  // What the nodes compute from an accepted config must be defined: the frame period (and the
  // deadline of kDeadlinePeriods = 4 frames the plant asks for) in int64 nanoseconds, and the
  // run length in seconds.
  const double period_ns = 1e9 * static_cast<double>(c.frame_divider) / c.plant_rate_hz;
  if (!(period_ns >= 1.0 && period_ns * 4.0 + 1e6 < 9.2e18))
    Finding("accepted config whose frame period (" + std::to_string(period_ns) +
            " ns) does not fit int64 nanoseconds");
  (void)c.frame_period_ns();
  const double run_s = static_cast<double>(c.num_steps) / c.plant_rate_hz;
  if (!std::isfinite(run_s)) Finding("accepted config with a non-finite run length");
}

void PlantConfigCase(const std::uint8_t* d, std::size_t n) {
  static rig::TopicTraits<idl::PlantConfig>::PubSubType type;
  idl::PlantConfig msg;
  if (!Decode(type, d, n, msg)) return;
  rig::RunConfig c;
  try {
    c = rig::FromIdl(msg);
  } catch (const std::invalid_argument&) {
    return;  // refused with a message: the documented path
  } catch (const std::exception& e) {
    Finding(std::string("FromIdl(PlantConfig) threw an undocumented type: ") + e.what());
  }
  CheckAcceptedConfig(c);
  // Round trip: what was accepted converts back and reads again to the same message.
  idl::PlantConfig back;
  try {
    back = rig::ToIdl(c);
    const rig::RunConfig again = rig::FromIdl(back);
    idl::PlantConfig back2 = rig::ToIdl(again);
    if (Encode(type, back) != Encode(type, back2)) Finding("accepted PlantConfig does not round-trip");
  } catch (const std::exception& e) {
    Finding(std::string("accepted PlantConfig fails its round trip: ") + e.what());
  }
  // The plant's set-up and its first steps.
  rig::PlantEmulator plant;
  try {
    plant.Configure(c);
  } catch (const std::exception& e) {
    Finding(std::string("PlantEmulator::Configure refused an accepted config: ") + e.what());
  }
  const auto& dz = plant.discrete();
  if (!dz.a.allFinite() || !dz.b.allFinite() || !dz.c.allFinite() || !dz.d.allFinite())
    Finding("accepted config whose discretized plant is not finite (dt " +
            std::to_string(c.dt_s()) + " s, max |A| " + std::to_string(c.model.a.cwiseAbs().maxCoeff()) +
            ", max |B| " + std::to_string(c.model.b.cwiseAbs().maxCoeff()) + ", n " +
            std::to_string(c.model.num_states()) + ")");
  std::array<double, rig::kMaxInputs> u{};
  rig::SensorSample s;
  for (int k = 0; k < 3 && !plant.done(); ++k) {
    bool changed = false;
    (void)plant.Pilot(changed);
    plant.Measure(s);
    plant.Command(u);
    plant.Advance();
  }
}

template <class Type, class Msg, class Sample>
void FrameCase(const std::uint8_t* d, std::size_t n, bool (*check)(const Sample&)) {
  static Type type;
  Msg msg;
  if (!Decode(type, d, n, msg)) return;
  Sample out;
  if (!rig::FromIdl(msg, out)) return;
  if (!check(out)) Finding("accepted an ill-formed frame");
  Msg back;
  if (!rig::ToIdl(out, back)) Finding("accepted frame does not convert back");
}

bool SensorOk(const rig::SensorSample& s) {
  return s.num_outputs >= 0 && s.num_outputs <= rig::kMaxOutputs && rig::WellFormed(s);
}
bool ActuatorOk(const rig::ActuatorSample& a) {
  return a.num_inputs >= 0 && a.num_inputs <= rig::kMaxInputs && rig::WellFormed(a);
}
bool PilotOk(const rig::PilotSample& p) { return rig::WellFormed(p); }
bool ControlOk(const rig::ControlMsg& c) {
  return static_cast<std::uint32_t>(c.command) <= idl::CMD_SHUTDOWN;
}

// A valid configuration: the conversion tests' (tests/dds/small_config.h).
rig::RunConfig SeedConfig() { return test::SmallConfig(); }

void WriteSeed(const std::string& dir, const std::string& name, std::uint8_t selector,
               const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(dir + "/" + name, std::ios::binary);
  f.put(static_cast<char>(selector));
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void WriteSeeds(const std::string& dir) {
  {
    rig::TopicTraits<idl::PlantConfig>::PubSubType t;
    idl::PlantConfig m = rig::ToIdl(SeedConfig());
    WriteSeed(dir, "plant_config", 0, Encode(t, m));
  }
  {
    rig::TopicTraits<idl::RunControl>::PubSubType t;
    idl::RunControl m;
    rig::ToIdl(rig::ControlMsg{77, 123456789, 3, rig::RunCommand::kStart}, m);
    WriteSeed(dir, "run_control", 1, Encode(t, m));
  }
  {
    rig::TopicTraits<idl::SensorFrame>::PubSubType t;
    idl::SensorFrame m;
    rig::SensorSample s;
    s.run_id = 77;
    s.step = 10;
    s.num_outputs = 2;
    s.y[0] = 0.01;
    s.y[1] = -0.02;
    s.valid_mask = 3;
    s.x[0] = 0.5;
    rig::ToIdl(s, m);
    WriteSeed(dir, "sensor_frame", 2, Encode(t, m));
  }
  {
    rig::TopicTraits<idl::ActuatorFrame>::PubSubType t;
    idl::ActuatorFrame m;
    rig::ActuatorSample a;
    a.run_id = 77;
    a.step = 10;
    a.num_inputs = 1;
    a.u_cmd[0] = 12.5;
    a.e_theta = 0.01;
    a.integrator = 0.002;
    rig::ToIdl(a, m);
    WriteSeed(dir, "actuator_frame", 3, Encode(t, m));
  }
  {
    rig::TopicTraits<idl::PilotCommand>::PubSubType t;
    idl::PilotCommand m;
    rig::PilotSample p;
    p.run_id = 77;
    p.step = 10;
    p.theta_cmd_rad = 0.05;
    p.throttle_pct = 40.0;
    rig::ToIdl(p, m);
    WriteSeed(dir, "pilot_command", 4, Encode(t, m));
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("CLEARRIG_FUZZ_WRITE_SEEDS")) {
    WriteSeeds(dir);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 32 * 1024) return -1;
  const std::uint8_t* d = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 5) {
    case 0:
      PlantConfigCase(d, n);
      break;
    case 1:
      FrameCase<rig::TopicTraits<idl::RunControl>::PubSubType, idl::RunControl, rig::ControlMsg>(d, n, ControlOk);
      break;
    case 2:
      FrameCase<rig::TopicTraits<idl::SensorFrame>::PubSubType, idl::SensorFrame, rig::SensorSample>(d, n, SensorOk);
      break;
    case 3:
      FrameCase<rig::TopicTraits<idl::ActuatorFrame>::PubSubType, idl::ActuatorFrame, rig::ActuatorSample>(d, n, ActuatorOk);
      break;
    case 4:
      FrameCase<rig::TopicTraits<idl::PilotCommand>::PubSubType, idl::PilotCommand, rig::PilotSample>(d, n, PilotOk);
      break;
  }
  return 0;
}
