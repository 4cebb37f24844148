#include "rig/rig_flier.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "clearance/models/pi_rate_scas.h"
#include "clearance/util/error.h"
#include "clearance/util/json_writer.h"
#include "clearance/util/log.h"
#include "rig/inprocess_rig.h"
#include "rig/test_point.h"

namespace clearrig::rig {

using clearance::InputError;

namespace {

using clearance::IsActuatorFault;
using clearance::IsSensorFault;

uint64_t ToStep(double t_s, double rate_hz) { return static_cast<uint64_t>(std::llround(t_s * rate_hz)); }

}  // namespace

// The campaign's bounds and fault codes are the rig's (the IDL's).
static_assert(clearance::kRigMaxFaults == kMaxFaults && clearance::kRigMaxSensorDelay == kMaxSensorDelay);
static_assert(static_cast<uint32_t>(clearance::RigFaultKind::kSensorFreeze) == static_cast<uint32_t>(FaultKind::kSensorFreeze) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kSensorDropout) == static_cast<uint32_t>(FaultKind::kSensorDropout) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kSensorBiasStep) == static_cast<uint32_t>(FaultKind::kSensorBiasStep) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kActuatorStuck) == static_cast<uint32_t>(FaultKind::kActuatorStuck) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kActuatorLoss) == static_cast<uint32_t>(FaultKind::kActuatorLoss) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kFrameDrop) == static_cast<uint32_t>(FaultKind::kFrameDrop) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kFrameDelay) == static_cast<uint32_t>(FaultKind::kFrameDelay) &&
              static_cast<uint32_t>(clearance::RigFaultKind::kSensorNonfinite) == static_cast<uint32_t>(FaultKind::kSensorNonfinite));

FaultKind ToFaultKind(clearance::RigFaultKind k) { return static_cast<FaultKind>(static_cast<uint32_t>(k)); }

StepMode ToStepMode(clearance::RigStepMode m) {
  return m == clearance::RigStepMode::kRealtime ? StepMode::kRealtime : StepMode::kLockstep;
}

RigFlier::RigFlier(const clearance::CampaignSpec& spec, RigSettings settings, RunPort& port)
    : spec_(spec), settings_(std::move(settings)), port_(port) {
  law_ = dynamic_cast<const clearance::models::PiRateScas*>(spec_.scas.get());
  if (law_ == nullptr)
    throw InputError(spec_.file, 0, 0, "scas", "the rig flies PI+rate laws (rig-scas); '" + spec_.scas_name + "' is not one");
  default_plan_ = clearance::DefaultHilPlan(spec_);
  // Every channel the settings name must exist on the plant (checked at the nominal point).
  const clearance::StateSpace plant = spec_.model->Linearize(spec_.base);
  auto has = [](const std::vector<std::string>& names, const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  auto known = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  };
  for (const auto& [name, m] : settings_.sensors)
    if (!has(plant.output_names, name))
      throw settings_.node->Get("sensors").Error("'" + name + "' is not a plant output (outputs: " + known(plant.output_names) + ")");
  for (const auto& [name, m] : settings_.actuators)
    if (!has(plant.input_names, name))
      throw settings_.node->Get("actuators").Error("'" + name + "' is not a plant input (inputs: " + known(plant.input_names) + ")");
  for (const auto& f : settings_.faults) {
    if (IsSensorFault(f.kind) && !has(plant.output_names, f.channel))
      throw f.channel_node->Error("'" + f.channel + "' is not a plant output (outputs: " + known(plant.output_names) + ")");
    if (IsActuatorFault(f.kind) && !has(plant.input_names, f.channel))
      throw f.channel_node->Error("'" + f.channel + "' is not a plant input (inputs: " + known(plant.input_names) + ")");
  }
  try {
    clearance::ManoeuvreSpec step;  // the pitch step of the rig's defaults
    step.tail_s = 1.0;
    (void)ConfigFor(spec_.space.Nominal(), step);
  } catch (const std::invalid_argument& e) {
    throw InputError(spec_.file, settings_.node ? settings_.node->line() : 0, 0, "rig", std::string("the nominal point cannot be flown: ") + e.what());
  }
}

RunConfig RigFlier::ConfigFor(const Eigen::VectorXd& u, double amplitude_rad, double duration_s) const {
  clearance::ManoeuvreSpec m;
  m.amplitude_rad = amplitude_rad;
  m.tail_s = duration_s;
  RunConfig c = ConfigFor(u, m);
  c.num_steps = ToStep(settings_.start_s + duration_s, settings_.plant_rate_hz) + 1;
  return c;
}

RunConfig RigFlier::ConfigFor(const Eigen::VectorXd& u, const clearance::ManoeuvreSpec& man) const {
  const Eigen::VectorXd p = spec_.ToModel(u);
  RunConfig c = PointConfig(*spec_.model, *law_, p, "hil");
  c.mode = ToStepMode(settings_.step);
  c.plant_rate_hz = settings_.plant_rate_hz;
  c.frame_divider = settings_.frame_divider;
  const bool step = man.kind == clearance::ManoeuvreKind::kPitchStep;
  const double record_s = step && settings_.duration_s > 0 ? settings_.duration_s : man.record_s();
  c.num_steps = ToStep(settings_.start_s + record_s, settings_.plant_rate_hz) + 1;
  c.noise_seed = settings_.noise_seed;
  c.manoeuvre.kind = step ? ManoeuvreKind::kPitchStep : man.kind == clearance::ManoeuvreKind::kDoublet ? ManoeuvreKind::kDoublet
                                                                                                   : ManoeuvreKind::kSweep;
  c.manoeuvre.amplitude_rad = man.amplitude_rad;
  c.manoeuvre.start_s = settings_.start_s;
  c.manoeuvre.duration_s = man.kind == clearance::ManoeuvreKind::kDoublet ? man.half_period_s : man.duration_s;
  c.manoeuvre.f0_hz = man.f0_hz;
  c.manoeuvre.f1_hz = man.f1_hz;
  c.sensors.assign(static_cast<std::size_t>(c.model.num_outputs()), SensorModel{});
  for (const auto& [name, m] : settings_.sensors)
    c.sensors[static_cast<std::size_t>(c.model.OutputIndex(name))] = SensorModel{m.noise_std, m.bias, m.quantum, m.delay_steps};
  c.actuators.assign(static_cast<std::size_t>(c.model.num_inputs()), ActuatorModel{});
  for (const auto& [name, m] : settings_.actuators)
    c.actuators[static_cast<std::size_t>(c.model.InputIndex(name))] = ActuatorModel{m.min_pct, m.max_pct, m.rate_limit};
  for (const auto& f : settings_.faults) {
    FaultSpec fs;
    fs.kind = ToFaultKind(f.kind);
    fs.channel = IsSensorFault(f.kind) ? c.model.OutputIndex(f.channel) : IsActuatorFault(f.kind) ? c.model.InputIndex(f.channel) : 0;
    fs.start_step = ToStep(f.start_s, c.plant_rate_hz);
    fs.end_step = f.end_s > 0 ? ToStep(f.end_s, c.plant_rate_hz) : 0;
    fs.value = f.value;
    c.faults.push_back(fs);
  }
  ValidateRunConfig(c);
  return c;
}

clearance::ResponseTrace RigFlier::JudgedTrace(const Recording& rec, double start_s) {
  const RunConfig& c = rec.config;
  const uint64_t k0 = ToStep(start_s, c.plant_rate_hz);
  const int th = c.theta_output, n = c.model.num_states(), m = c.model.num_inputs();
  clearance::ResponseTrace t;
  std::size_t pilot = 0;
  double cmd = 0.0;
  for (const SensorSample& s : rec.sensors) {
    while (pilot < rec.pilots.size() && rec.pilots[pilot].step <= s.step) cmd = rec.pilots[pilot++].theta_cmd_rad;
    if (s.step < k0) continue;
    double y = 0.0;  // true attitude: row th of C x + D u_applied
    for (int j = 0; j < n; ++j) y += c.model.c(th, j) * s.x[static_cast<std::size_t>(j)];
    for (int j = 0; j < m; ++j) y += c.model.d(th, j) * s.u_applied[static_cast<std::size_t>(j)];
    t.time_s.push_back(static_cast<double>(s.step - k0) / c.plant_rate_hz);
    t.command.push_back(cmd);
    t.response.push_back(y);
  }
  return t;
}

void DdsRunPort::Heal() {
  if (client_.stopped()) return;  // stopping: the nodes go down with the rig
  const auto timeout = node_timeout_;
  if (local_ == nullptr) {
    // An attached rig is the lab's to restart; the driver's own participant is renewed, as
    // after a local restart: nodes the lab restarts are then found by a fresh participant.
    client_.Reconnect();
    client_.WaitForNodes(timeout);
    return;
  }
  // After a rig fault both local nodes restart: a surviving plant would still count a dead
  // SCAS's reader as matched (until its participant lease expires) and start runs the new SCAS
  // never sees; a wedged node would fault the retry as well. The driver's participant is
  // renewed too: the old one can stay deaf to restarted nodes for good (docs/icd.md).
  clearance::log::Warn("rig: restarting rig-plant and rig-scas after a rig fault");
  local_->Restart();
  client_.Reconnect();
  client_.WaitForNodes(timeout, static_cast<uint32_t>(local_->plant().pid()), static_cast<uint32_t>(local_->scas().pid()));
  last_heal_ = std::chrono::steady_clock::now();
}

bool DdsRunPort::WaitUp(std::chrono::milliseconds wait) {
  if (client_.stopped()) return false;
  const bool up = local_ == nullptr ? client_.WaitForNodes(wait)
                                    : local_->plant().running() && local_->scas().running() &&
                                          client_.WaitForNodes(wait, static_cast<uint32_t>(local_->plant().pid()),
                                                               static_cast<uint32_t>(local_->scas().pid()));
  if (up) return true;
  // Down for a whole node timeout since the last heal: heal again (a local node that died
  // between points, a lab rig restarted behind a participant that stays deaf to it).
  if (std::chrono::steady_clock::now() - last_heal_ > node_timeout_) {
    if (local_ == nullptr) {
      client_.Reconnect();
      last_heal_ = std::chrono::steady_clock::now();
    } else {
      Heal();
    }
  }
  return false;
}

std::vector<StatusSample> DdsRunPort::NodeStatuses(uint64_t run_id) const {
  std::vector<StatusSample> out;
  for (const auto& [id, v] : client_.nodes())
    if (v.status.run_id == run_id) out.push_back(v.status);
  return out;
}

clearance::HilRunRecord RigFlier::Fly(const Eigen::VectorXd& u, const clearance::HilPlan& plan) {
  using clearance::HilVerdict;
  clearance::HilRunRecord out;
  clearance::WorstOverRuns worst(plan.criteria.size());  // the core's HIL aggregation rule
  out.margin = std::numeric_limits<double>::infinity();
  const clearance::StateSpace model = clearance::ModelCommandResponse(spec_, u);  // the sweep criteria compare with it
  clearance::JsonWriter runs;
  runs.BeginArray();
  bool failed = false, faulted = false;
  std::vector<Recording> flown;  // for the stored trace
  for (std::size_t ri = 0; ri < plan.runs.size(); ++ri) {
    const clearance::HilPlanRun& r = plan.runs[ri];
    RunConfig c = ConfigFor(u, r.manoeuvre);
    const auto t0 = std::chrono::steady_clock::now();
    Recording rec = port_.Fly(std::move(c));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    runs.BeginObject().Key("manoeuvre").Raw(clearance::ManoeuvreJson(r.manoeuvre));
    runs.Key("amplitude_rad").Number(r.manoeuvre.amplitude_rad).Key("steps").Int(static_cast<long long>(rec.config.num_steps));
    runs.Key("run_id").Int(static_cast<long long>(rec.config.run_id)).Key("outcome").String(RunOutcomeName(rec.outcome));
    runs.Key("frames").Int(static_cast<long long>(rec.sensors.size())).Key("wall_s").Number(wall);
    runs.Key("steps_per_s").Number(wall > 0 ? static_cast<double>(rec.sensors.size() * static_cast<std::size_t>(rec.config.frame_divider)) / wall : 0.0);
    if (!rec.message.empty()) runs.Key("message").String(rec.message);
    // SCAS host's clock minus the plant host's, from causality (docs/icd.md): provenance of a
    // run flown across hosts; nothing is judged on it.
    if (const ClockOffsetBounds off = ClockOffset(rec); off.valid) {
      runs.Key("scas_clock_offset_ns").BeginObject().Key("lo");
      if (off.has_lower) runs.Int(static_cast<long long>(off.lo_ns)); else runs.Null();
      runs.Key("hi").Int(static_cast<long long>(off.hi_ns)).EndObject();
    }
    if (rec.outcome == RunOutcome::kRigFault) {
      runs.EndObject();
      faulted = true;
      out.verdict = HilVerdict::kRigFault;
      out.fault = rec.message;
      out.margin = std::numeric_limits<double>::quiet_NaN();
      // Said when the driver learns it, before healing: healing an attached rig waits for its
      // nodes (up to the node timeout), and the time of the fault is the lab's measure.
      clearance::log::Warn("rig: run " + std::to_string(rec.config.run_id) + " ended as a " + rec.message +
                           " after " + std::to_string(wall).substr(0, 5) + " s; healing the rig");
      port_.Heal();
      flown.push_back(std::move(rec));
      break;
    }
    std::vector<clearance::CriterionVerdict> v(r.criteria.size(), clearance::CriterionVerdict{false, -1.0});
    std::string metrics = "{}";
    if (rec.outcome != RunOutcome::kDiverged)  // a diverged plant fails every criterion of the run with margin -1
      v = clearance::JudgeFlownRun(plan, ri, JudgedTrace(rec, settings_.start_s), model, &metrics);
    runs.Key("verdicts").BeginObject();
    for (std::size_t k = 0; k < r.criteria.size(); ++k) {
      const std::size_t ci = r.criteria[k];
      runs.Key(plan.criteria[ci]->name()).BeginObject().Key("pass").Bool(v[k].pass).Key("margin").Number(v[k].margin).EndObject();
      worst.Add(ci, v[k]);  // the worst over the runs judging the criterion
      failed = failed || !v[k].pass;
    }
    runs.EndObject().Key("metrics").Raw(metrics).EndObject();
    flown.push_back(std::move(rec));
  }
  runs.EndArray();
  if (!faulted) {
    out.verdicts = worst.verdicts();
    out.verdict = failed ? HilVerdict::kFail : HilVerdict::kPass;
    for (const auto& v : out.verdicts) out.margin = std::min(out.margin, v.margin);
  }
  // Downsampled trace of every run, one after the other (step and time continue across runs):
  // commanded and true attitude, measured attitude, rate, commands.
  std::vector<double> trace_from_s;
  uint64_t step0 = 0;
  for (const Recording& rec : flown) {
    const RunConfig& c = rec.config;
    trace_from_s.push_back(static_cast<double>(step0) / c.plant_rate_hz);
    if (rec.sensors.empty()) continue;
    if (out.channel_names.empty()) {
      out.channel_names = {"theta_cmd_rad", "theta_rad", "theta_meas_rad", "q_meas_rad_s"};
      for (int e : c.law.effector_inputs) out.channel_names.push_back(c.model.input_names[static_cast<std::size_t>(e)] + "_cmd_pct");
    }
    const std::size_t n = rec.sensors.size();
    const std::size_t stride = std::max<std::size_t>(1, (n + static_cast<std::size_t>(settings_.trace_samples) - 1) /
                                                            static_cast<std::size_t>(settings_.trace_samples));
    const clearance::ResponseTrace judged_all = JudgedTrace(rec, 0.0);  // true attitude over the whole run
    for (std::size_t k = 0; k < n; k += stride) {
      const SensorSample& s = rec.sensors[k];
      clearance::HilTraceSample ts;
      ts.step = static_cast<std::int64_t>(step0 + s.step);
      ts.time_s = static_cast<double>(step0 + s.step) / c.plant_rate_hz;
      ts.values = {judged_all.command[k], judged_all.response[k], s.y[static_cast<std::size_t>(c.theta_output)],
                   s.y[static_cast<std::size_t>(c.q_output)]};
      const ActuatorSample* a = k < rec.actuators.size() && rec.actuators[k].step == s.step ? &rec.actuators[k] : nullptr;
      for (int e : c.law.effector_inputs) ts.values.push_back(a ? a->u_cmd[static_cast<std::size_t>(e)] : std::numeric_limits<double>::quiet_NaN());
      out.trace.push_back(std::move(ts));
    }
    step0 += c.num_steps;
  }
  clearance::JsonWriter d;
  d.BeginObject().Key("mode").String(settings_.step == clearance::RigStepMode::kLockstep ? "lockstep" : "realtime");
  if (settings_.mode == clearance::RigMode::kInProcess) d.Key("transport").String("inprocess");
  d.Key("plant_rate_hz").Number(settings_.plant_rate_hz).Key("frame_divider").Int(settings_.frame_divider);
  d.Key("start_s").Number(settings_.start_s).Key("trace_from_s").Numbers(trace_from_s);
  d.Key("faults").BeginArray();
  for (const auto& f : settings_.faults) {
    d.BeginObject().Key("kind").String(clearance::RigFaultKindName(f.kind)).Key("channel").String(f.channel);
    d.Key("start_s").Number(f.start_s).Key("end_s").Number(f.end_s).Key("value").Number(f.value).EndObject();
  }
  d.EndArray().Key("runs").Raw(runs.str()).Key("nodes").BeginArray();
  const uint64_t last_run = flown.empty() ? 0 : flown.back().config.run_id;
  // Loop statistics of the run flown last only: a node's status of an earlier run (or of a
  // node that went away) would be stored as this point's figures.
  for (const StatusSample& s : port_.NodeStatuses(last_run)) {
    d.BeginObject().Key("name").String(NameOf(s.name)).Key("state").String(NodeStateName(s.state));
    d.Key("loops").Int(static_cast<long long>(s.loops)).Key("late_loops").Int(static_cast<long long>(s.late_loops));
    d.Key("overruns").Int(static_cast<long long>(s.overruns));
    d.Key("jitter_p50_ns").Number(s.jitter_p50_ns).Key("jitter_p99_ns").Number(s.jitter_p99_ns);
    d.Key("run_id").Int(static_cast<long long>(s.run_id)).EndObject();
  }
  d.EndArray().EndObject();
  out.details_json = d.str();
  return out;
}

CampaignRig::CampaignRig(const clearance::CampaignSpec& spec, RigSettings settings, const RigStartOptions& options) {
  if (settings.mode == clearance::RigMode::kInProcess) {  // software in the loop: no DDS, no nodes
    domain_ = -1;
    port_ = std::make_unique<InProcessRunPort>(options.stop);
    flier_ = std::make_unique<RigFlier>(spec, settings, *port_);
    clearance::log::Info("rig: in-process (mode inprocess: plant and SCAS stepped in this process, no DDS)");
    return;
  }
  if (options.domain >= 0) {
    domain_ = options.domain;
  } else if (settings.domain >= 0) {
    domain_ = settings.domain;
  } else if (settings.attach()) {
    domain_ = 0;
  } else {
    lease_ = DomainLease::Acquire();  // a domain no other local rig on this host uses
    domain_ = lease_.domain();
  }
  DdsNodeOptions dds;
  dds.domain = domain_;
  dds.profile_path = options.profile_path;
  if (!options.security_dir.empty()) dds.security_dir = options.security_dir;
  RigClientOptions co;
  co.dds = dds;
  co.node_timeout = std::chrono::milliseconds(static_cast<long long>(settings.node_timeout_s * 1000));
  co.progress_timeout = std::chrono::milliseconds(static_cast<long long>(settings.progress_timeout_s * 1000));
  co.stop = options.stop;
  const auto t_start = std::chrono::steady_clock::now();  // the rig's start-up time, logged below
  client_ = std::make_unique<RigClient>(co);
  auto port = std::make_unique<DdsRunPort>(*client_, co.node_timeout);
  DdsRunPort* dds_port = port.get();
  port_ = std::move(port);
  flier_ = std::make_unique<RigFlier>(spec, settings, *port_);  // validates before any node starts
  if (!settings.attach()) {
    LocalRigOptions lo;
    lo.plant_exe = options.plant_exe.empty() ? DefaultNodeExe("rig-plant") : options.plant_exe;
    lo.scas_exe = options.scas_exe.empty() ? DefaultNodeExe("rig-scas") : options.scas_exe;
    lo.dds = dds;
    lo.realtime_priority = settings.realtime_priority;
    local_ = std::make_unique<LocalRig>(lo);
    dds_port->set_local(local_.get());
  }
  const bool up = client_->WaitForNodes(co.node_timeout);
  if (!up && client_->stopped()) throw std::runtime_error("rig: interrupted while waiting for rig-plant and rig-scas");
  if (!up && options.may_start_down) {
    clearance::log::Warn("rig: rig-plant and rig-scas not up on DDS domain " + std::to_string(domain_) + " within " +
                         std::to_string(settings.node_timeout_s) + " s" + (settings.attach() ? " (mode: attach)" : "") +
                         "; the station joins when they are");
    return;
  }
  if (!up)
    throw std::runtime_error("rig: rig-plant and rig-scas did not appear on DDS domain " + std::to_string(domain_) + " within " +
                             std::to_string(settings.node_timeout_s) + " s" + (settings.attach() ? " (mode: attach)" : ""));
  // Driver participant, node processes (local), discovery, DDS-Security handshakes and both
  // nodes READY: the rig's start-up time (docs/benchmarks.md, secure vs plain).
  char took[32];
  std::snprintf(took, sizeof(took), "%.2f", std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  clearance::log::Info(std::string("rig: ") + (settings.attach() ? "attached to the rig" : "local rig-plant and rig-scas up") +
                       " on DDS domain " + std::to_string(domain_) + " after " + took + " s");
}

CampaignRig::~CampaignRig() {
  flier_.reset();
  port_.reset();
  if (local_ && client_) client_->ShutdownNodes();
  local_.reset();   // waits for the nodes, then SIGTERM/SIGKILL
  client_.reset();
}

}  // namespace clearrig::rig
