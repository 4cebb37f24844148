#include "rig/conformance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "clearance/campaign/campaign.h"
#include "clearance/runner/hil.h"
#include "rig/dds_peers.h"
#include "rig/inprocess_rig.h"
#include "rig/rig_flier.h"

namespace clearrig::rig {

using Clock = std::chrono::steady_clock;

namespace {

// Milliseconds of a duration in seconds, one decimal.
std::string Ms(double s) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.1f ms", s * 1e3);
  return b;
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

double Clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

// The kit's tolerance test: bit-identical for t == 0, else |a - b| <= t max(1, |a|, |b|)
// (relative for magnitudes above 1, absolute below: one figure for channels of any unit).
bool Within(double a, double b, double t) {
  if (t == 0.0) return a == b;
  return std::abs(a - b) <= t * std::max({1.0, std::abs(a), std::abs(b)});
}

// First finding per rule, kept in order of step.
class Findings {
 public:
  void Add(const std::string& rule, int64_t step, const std::string& what) {
    if (seen_.insert(rule).second) list_.push_back(RuleFinding{rule, step, what});
  }
  std::vector<RuleFinding> Take() {
    std::stable_sort(list_.begin(), list_.end(), [](const RuleFinding& a, const RuleFinding& b) { return a.step < b.step; });
    return std::move(list_);
  }

 private:
  std::set<std::string> seen_;
  std::vector<RuleFinding> list_;
};

}  // namespace

// Recomputes each answer from ICD rules L1-L9 (the rules restated, not the reference code: a
// check that shares the reference's code could not find the reference's own bugs).
LawCheck CheckLawRules(const Recording& rec, double tol, double integrator_tol) {
  LawCheck out;
  Findings f;
  const RunConfig& c = rec.config;
  const ScasLaw& law = c.law;
  const int m = c.model.num_inputs();
  const double dt = 1.0 / (c.plant_rate_hz / static_cast<double>(c.frame_divider));  // L2
  const double lim = law.integrator_limit > 0.0 ? law.integrator_limit : std::numeric_limits<double>::infinity();
  auto lo = [&](int i) { return law.out_min.empty() ? -100.0 : law.out_min[static_cast<size_t>(i)]; };
  auto hi = [&](int i) { return law.out_max.empty() ? 100.0 : law.out_max[static_cast<size_t>(i)]; };
  auto same = [tol](double a, double b) { return tol == 0.0 ? a == b : std::abs(a - b) <= tol; };  // commands, %
  // The integrator and the recorded error (rad s, rad): their own bound, since one frame's
  // integration e * dt is ~1e-3 rad s and a command tolerance would hide L6-L8.
  auto same_xi = [integrator_tol](double a, double b) { return integrator_tol == 0.0 ? a == b : std::abs(a - b) <= integrator_tol; };
  std::map<uint64_t, const PilotSample*> pilots;
  for (const PilotSample& p : rec.pilots) pilots[p.step] = &p;

  std::array<double, kMaxInputs> prev_u{};
  double prev_xi = 0.0, prev_e = 0.0;
  bool have_prev = false, prev_held = false, prev_windup = false;
  bool prev_law_ok = true;  // the previous answer followed L3-L5: its anti-windup decision can be judged
  size_t ai = 0;
  for (const SensorSample& s : rec.sensors) {
    while (ai < rec.actuators.size() && rec.actuators[ai].step < s.step) ++ai;
    const int64_t k = static_cast<int64_t>(s.step);
    if (ai == rec.actuators.size() || rec.actuators[ai].step != s.step) {
      if (&s != &rec.sensors.back()) f.Add("A1", k, "no answer to the frame of step " + std::to_string(s.step));
      continue;
    }
    const ActuatorSample& a = rec.actuators[ai];
    ++out.frames;
    if (a.run_id != c.run_id || a.timestamp_sample_ns != s.timestamp_sample_ns || a.num_inputs != m) {
      f.Add("A1", k, "answer fields not copied: run_id " + std::to_string(a.run_id) + " (run " + std::to_string(c.run_id) +
                         "), timestamp_sample_ns " + std::to_string(a.timestamp_sample_ns) + " (frame " +
                         std::to_string(s.timestamp_sample_ns) + "), num_inputs " + std::to_string(a.num_inputs) + " (" +
                         std::to_string(m) + ")");
    }
    const auto pit = pilots.find(s.pilot_step);
    if (pit == pilots.end()) continue;  // an incomplete trace: TraceGaps says so before this is called
    const PilotSample& p = *pit->second;
    const double theta = s.y[static_cast<size_t>(c.theta_output)];
    const double q = s.y[static_cast<size_t>(c.q_output)];
    const bool bits = ((s.valid_mask >> c.theta_output) & 1u) && ((s.valid_mask >> c.q_output) & 1u);
    const bool finite = std::isfinite(theta) && std::isfinite(q) && std::isfinite(p.theta_cmd_rad) &&
                        (law.throttle_input < 0 || std::isfinite(p.throttle_pct));
    const bool held = !bits || !finite;  // L8
    const double xi = a.integrator;
    // L6 / L7 / L8: the integrator reported now follows from the previous frame.
    if (!have_prev) {
      if (!same_xi(xi, 0.0)) f.Add("L6", k, "integrator at the run's first frame is " + Num(xi) + ", not 0");
    } else if (prev_law_ok) {
      const double expect = prev_held || prev_windup ? prev_xi : Clamp(prev_xi + prev_e * dt, -lim, lim);
      if (!same_xi(xi, expect)) {
        const char* rule = prev_held ? "L8" : (prev_windup ? "L7" : "L6");
        f.Add(rule, k, std::string("integrator ") + Num(xi) + ", expected " + Num(expect) +
                           (prev_held   ? " (held: the previous frame's inputs were invalid)"
                            : prev_windup ? " (held: a saturated effector was driven further at the previous frame)"
                                          : " (previous " + Num(prev_xi) + " + e * dt)"));
      }
    }
    for (int i = m; i < kMaxInputs; ++i) {
      if (a.u_cmd[static_cast<size_t>(i)] != 0.0) f.Add("L5", k, "u_cmd[" + std::to_string(i) + "] beyond num_inputs is not 0");
    }
    bool windup = false;
    bool law_ok = true;
    double e = 0.0;
    if (held) {
      ++out.held_frames;
      for (int i = 0; i < m; ++i) {
        const double want = have_prev ? prev_u[static_cast<size_t>(i)] : 0.0;
        if (!same(a.u_cmd[static_cast<size_t>(i)], want)) {
          law_ok = false;
          f.Add("L8", k, "invalid inputs (" + std::string(bits ? "a non-finite value" : "valid bit cleared") + "): u_cmd[" +
                             std::to_string(i) + "] = " + Num(a.u_cmd[static_cast<size_t>(i)]) + ", the previous answer's " +
                             Num(want) + " expected");
          break;
        }
      }
      if (!same_xi(a.e_theta, 0.0)) f.Add("L9", k, "e_theta " + Num(a.e_theta) + " on a held frame, 0 expected");
    } else {
      e = p.theta_cmd_rad - theta;
      if (!same_xi(a.e_theta, e)) f.Add("L9", k, "e_theta " + Num(a.e_theta) + ", theta_cmd - theta = " + Num(e));
      const double u_cas = law.k_p * e + law.k_i * xi;  // L3, with the SCAS's own integrator
      const double push = law.k_i * e;
      std::vector<bool> is_effector(static_cast<size_t>(m), false);
      for (size_t j = 0; j < law.effector_inputs.size(); ++j) {
        const int i = law.effector_inputs[j];
        is_effector[static_cast<size_t>(i)] = true;
        const double raw = u_cas + law.k_rate[j] * q;
        const double v = Clamp(raw, lo(i), hi(i));
        if ((raw > hi(i) && push > 0.0) || (raw < lo(i) && push < 0.0)) windup = true;
        if (!same(a.u_cmd[static_cast<size_t>(i)], v)) {
          law_ok = false;
          f.Add("L3", k, "effector " + std::to_string(j) + " (input " + std::to_string(i) + "): u_cmd " +
                             Num(a.u_cmd[static_cast<size_t>(i)]) + ", the law gives " + Num(v) + " (e " + Num(e) + ", xi " +
                             Num(xi) + ", q " + Num(q) + ")");
        }
      }
      for (int i = 0; i < m; ++i) {
        if (is_effector[static_cast<size_t>(i)]) continue;
        const bool throttle = i == law.throttle_input;
        const double want = Clamp(throttle ? p.throttle_pct : 0.0, lo(i), hi(i));
        if (!same(a.u_cmd[static_cast<size_t>(i)], want)) {
          f.Add(throttle ? "L4" : "L5", k, "u_cmd[" + std::to_string(i) + "] = " + Num(a.u_cmd[static_cast<size_t>(i)]) + ", " +
                                               (throttle ? "the pilot's throttle gives " : "a free input gives ") + Num(want));
        }
      }
      if (windup) ++out.windup_frames;
    }
    for (int i = 0; i < m; ++i) prev_u[static_cast<size_t>(i)] = a.u_cmd[static_cast<size_t>(i)];
    prev_xi = xi;
    prev_e = e;
    prev_held = held;
    prev_windup = windup;
    prev_law_ok = law_ok;
    have_prev = true;
  }
  out.broken = f.Take();
  return out;
}

std::string FirstDivergence(const Recording& rec, const Recording& ref, double tol, double command_tol, int64_t* step) {
  auto within = [](double a, double b, double t) { return (std::isnan(a) && std::isnan(b)) || Within(a, b, t); };
  auto same = [&](double a, double b) { return within(a, b, tol); };
  const size_t n = std::min(rec.sensors.size(), ref.sensors.size());
  size_t ai = 0, bi = 0;
  for (size_t k = 0; k < n; ++k) {
    const SensorSample &s = rec.sensors[k], &t = ref.sensors[k];
    *step = static_cast<int64_t>(s.step);
    if (s.step != t.step) return "frame " + std::to_string(k) + " is of step " + std::to_string(s.step) + ", the reference's of " + std::to_string(t.step);
    for (int i = 0; i < kMaxStates; ++i) {
      if (!same(s.x[static_cast<size_t>(i)], t.x[static_cast<size_t>(i)]))
        return "plant state x[" + std::to_string(i) + "] " + Num(s.x[static_cast<size_t>(i)]) + ", reference " + Num(t.x[static_cast<size_t>(i)]);
    }
    for (int i = 0; i < kMaxOutputs; ++i) {
      if (!same(s.y[static_cast<size_t>(i)], t.y[static_cast<size_t>(i)]))
        return "sensor y[" + std::to_string(i) + "] " + Num(s.y[static_cast<size_t>(i)]) + ", reference " + Num(t.y[static_cast<size_t>(i)]);
    }
    while (ai < rec.actuators.size() && rec.actuators[ai].step < s.step) ++ai;
    while (bi < ref.actuators.size() && ref.actuators[bi].step < s.step) ++bi;
    const bool ha = ai < rec.actuators.size() && rec.actuators[ai].step == s.step;
    const bool hb = bi < ref.actuators.size() && ref.actuators[bi].step == s.step;
    if (ha != hb) return ha ? "an answer the reference does not give" : "no answer where the reference answers";
    if (!ha) continue;
    const ActuatorSample &a = rec.actuators[ai], &b = ref.actuators[bi];
    for (int i = 0; i < kMaxInputs; ++i) {
      const double ua = a.u_cmd[static_cast<size_t>(i)], ub = b.u_cmd[static_cast<size_t>(i)];
      if (!(command_tol == 0.0 ? ua == ub : std::abs(ua - ub) <= command_tol))  // % of authority, absolute
        return "u_cmd[" + std::to_string(i) + "] " + Num(a.u_cmd[static_cast<size_t>(i)]) + ", reference " + Num(b.u_cmd[static_cast<size_t>(i)]);
    }
    if (!same(a.integrator, b.integrator)) return "integrator " + Num(a.integrator) + ", reference " + Num(b.integrator);
    if (!same(a.e_theta, b.e_theta)) return "e_theta " + Num(a.e_theta) + ", reference " + Num(b.e_theta);
  }
  *step = n == 0 ? 0 : static_cast<int64_t>(rec.sensors[n - 1].step);
  if (rec.sensors.size() != ref.sensors.size())
    return std::to_string(rec.sensors.size()) + " frames, the reference " + std::to_string(ref.sensors.size());
  *step = -1;
  return "";
}

bool ConformanceReport::passed() const { return failed_cases() == 0; }
int ConformanceReport::failed_cases() const {
  return static_cast<int>(std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return !c.passed(); }));
}
bool CaseResult::undetermined() const {
  return !broken.empty() && std::all_of(broken.begin(), broken.end(), [](const RuleFinding& b) { return b.rule == "RIG"; });
}

const RuleFinding* ConformanceReport::first_broken(std::string* case_name) const {
  for (const auto& c : cases) {
    for (const auto& b : c.broken) {
      if (b.rule == "RIG") continue;
      if (case_name != nullptr) *case_name = c.name;
      return &b;
    }
  }
  return nullptr;
}

int ConformanceReport::undetermined_cases() const {
  return static_cast<int>(std::count_if(cases.begin(), cases.end(), [](const CaseResult& c) { return c.undetermined(); }));
}

std::vector<std::string> ConformanceReport::broken_rules() const {
  std::vector<std::string> out;
  for (const auto& c : cases)
    for (const auto& b : c.broken)
      if (std::find(out.begin(), out.end(), b.rule) == out.end()) out.push_back(b.rule);
  return out;
}

namespace {

// A run that ended as a fault of the rig itself (the plant's real-time loop stalled, a trace
// block lost, the driver stopped): no fault of the SCAS, and no verdict on it either.
bool RigSideFault(const Recording& rec) {
  if (rec.outcome != RunOutcome::kRigFault) return false;
  // The trace's own gaps in the SCAS's answers (TraceGaps) are the SCAS's: rule A1.
  for (const char* scas : {"actuator frames answering", "answers no sensor frame", "SCAS", "scas "}) {
    if (rec.message.find(scas) != std::string::npos) return false;
  }
  for (const char* what : {"real-time loop stalled", "trace incomplete", "not delivered", "interrupted", "plant silent",
                           "plant not ready", "plant exited"}) {
    if (rec.message.find(what) != std::string::npos) return true;
  }
  return false;
}

// Flies `config`; a rig-side fault is flown once more (as the runner retries a rig fault).
Recording FlyOnce(RigClient& client, const RunConfig& config) {
  Recording r = client.Fly(config);
  if (RigSideFault(r) && !client.stopped()) r = client.Fly(config);
  return r;
}

// The DUT's runs through the driver, each recording kept for the law check.
class KitPort final : public RunPort {
 public:
  explicit KitPort(RigClient& client) : client_(client) {}
  Recording Fly(RunConfig config) override {
    Recording r = FlyOnce(client_, config);
    flown.push_back(r);
    return r;
  }
  void Heal() override {}  // the kit retries nothing: a rig fault is the SCAS's outcome here
  bool WaitUp(std::chrono::milliseconds wait) override { return client_.WaitForNodes(wait); }
  bool stopped() const override { return client_.stopped(); }
  std::vector<StatusSample> NodeStatuses(uint64_t run_id) const override {
    std::vector<StatusSample> out;
    for (const auto& [id, v] : client_.nodes())
      if (v.status.run_id == run_id) out.push_back(v.status);
    return out;
  }
  std::vector<Recording> flown;

 private:
  RigClient& client_;
};

class Kit {
 public:
  Kit(const clearance::CampaignSpec& spec, const ConformanceOptions& o)
      : opt_(o), client_(ClientOptions(o)), port_(client_), flier_(spec, Settings(spec), port_),
        ref_port_(nullptr), ref_flier_(spec, Settings(spec), ref_port_) {
    for (const auto& st : spec.stages) {
      if (st.kind != clearance::MethodKind::kHil || !st.node.Has("named")) continue;
      plan_ = clearance::HilStagePlan(spec, st.node);
      clearance::HilNamedPoints(spec, st.node.Get("named"), &points_, &labels_);
      break;
    }
    if (points_.empty()) throw clearance::InputError(spec.file, 0, 0, "stages", "the conformance campaign needs a hil stage with 'points: named'");
  }

  ConformanceReport Run() {
    if (!client_.WaitForNodes(std::chrono::seconds(15)))
      throw std::runtime_error("no plant and SCAS on DDS domain " + std::to_string(opt_.dds.domain) + " within 15 s");
    for (const auto& [id, v] : client_.nodes())
      if (v.status.kind == NodeKind::kScas) report_.scas = NameOf(v.status.name);
    Case("discovery", "the SCAS's endpoints as announced: type names, QoS, liveliness", {"W2", "W3", "T1"}, [this](CaseResult& r) { Discovery(r); });
    Case("status", "status cadence, kind and id while idle; READY on a configuration", {"M1", "M3"}, [this](CaseResult& r) { Status(r); });
    for (size_t i = 0; i < points_.size(); ++i) {
      Case("campaign/" + labels_[i], "the campaign's manoeuvres at the point: answers, closed loop and verdicts vs the reference SCAS",
           {"A1", "L1", "L2", "L3", "L4", "L5", "L6", "L9", "C1", "C2"}, [this, i](CaseResult& r) { CampaignPoint(r, i); });
    }
    const RunConfig base = Base();
    Behaviour("saturation", "a large pitch step against tight command limits: the integrator held while saturated",
              {"L3", "L6", "L7", "C1"}, [&] {
                RunConfig c = base;
                c.manoeuvre.amplitude_rad = 0.35;
                for (int e : c.law.effector_inputs) {
                  c.law.out_min[static_cast<size_t>(e)] = -15.0;
                  c.law.out_max[static_cast<size_t>(e)] = 15.0;
                }
                return c;
              }, [](const LawCheck& l) { return l.windup_frames > 0 ? "" : "no frame saturated with the integrator pushing"; });
    Behaviour("dropout", "theta drops out (valid bit cleared, reads 0) for 1 s mid-response: commands and integrator held",
              {"L8", "L9", "C1"}, [&] {
                RunConfig c = base;
                c.faults = {FaultSpec{FaultKind::kSensorDropout, c.theta_output, Step(c, 2.0), Step(c, 3.0), 0.0}};
                return c;
              }, [](const LawCheck& l) { return l.held_frames > 0 ? "" : "no held frame"; });
    Behaviour("nonfinite", "q reads NaN with its valid bit set for 0.5 s: commands and integrator held",
              {"L8", "L9", "C1"}, [&] {
                RunConfig c = base;
                c.faults = {FaultSpec{FaultKind::kSensorNonfinite, c.q_output, Step(c, 2.5), Step(c, 3.0), 0.0}};
                return c;
              }, [](const LawCheck& l) { return l.held_frames > 0 ? "" : "no held frame"; });
    Behaviour("frame_drop", "the plant publishes no frame for 0.5 s: no law step for the missing frames",
              {"A1", "L2", "L6", "C1"}, [&] {
                RunConfig c = base;
                c.faults = {FaultSpec{FaultKind::kFrameDrop, 0, Step(c, 1.5), Step(c, 2.0), 0.0}};
                return c;
              }, nullptr);
    Behaviour("frame_delay", "the plant applies every answer 5 steps late", {"A1", "C1"}, [&] {
                RunConfig c = base;
                c.faults = {FaultSpec{FaultKind::kFrameDelay, 0, 0, 0, 5.0}};
                return c;
              }, nullptr);
    Behaviour("divider", "a frame every 4th plant step (the law at 1/4 of the plant rate), another point",
              {"L2", "L6", "C1"}, [&] {
                RunConfig c = Base(points_.size() > 1 ? 1 : 0);
                c.frame_divider = 4;
                return c;
              }, nullptr);
    Case("realtime", "real-time runs at two frame rates between lockstep runs: the deadline offered changes with the run",
         {"T2", "T3", "A1", "L3", "L6"}, [this, &base](CaseResult& r) { Realtime(r, base); });
    Case("commands", "CMD_STOP, CMD_ABORT mid-run and CMD_RESET; the next run starts from a fresh law",
         {"M4", "M6", "M7", "M3", "L6"}, [this, &base](CaseResult& r) { Commands(r, base); });
    return report_;
  }

 private:
  static RigClientOptions ClientOptions(const ConformanceOptions& o) {
    RigClientOptions c;
    c.dds = o.dds;
    c.stop = o.stop;
    return c;
  }
  static clearance::RigSection Settings(const clearance::CampaignSpec& spec) {
    return spec.rig.stations.size() > 1 ? spec.rig.ForStation(0) : spec.rig;
  }
  static uint64_t Step(const RunConfig& c, double t_s) { return static_cast<uint64_t>(std::llround(t_s * c.plant_rate_hz)); }

  // The first manoeuvre of point i as a short lockstep run (6 s): the base of the behaviour cases.
  RunConfig Base(size_t i = 0) const {
    RunConfig c = flier_.ConfigFor(points_[i], plan_.runs.front().manoeuvre);
    c.mode = StepMode::kLockstep;
    c.num_steps = std::min<uint64_t>(c.num_steps, Step(c, 6.0));
    c.manoeuvre.throttle_pct = 12.5;  // a throttle stick off zero: rule L4 is seen
    const int m = c.model.num_inputs();
    if (c.law.out_min.empty()) c.law.out_min.assign(static_cast<size_t>(m), -100.0);
    if (c.law.out_max.empty()) c.law.out_max.assign(static_cast<size_t>(m), 100.0);
    return c;
  }

  void Case(const std::string& name, const std::string& what, std::vector<std::string> rules,
            const std::function<void(CaseResult&)>& body) {
    if (opt_.stop != nullptr && opt_.stop->load()) return;
    CaseResult r;
    r.name = name;
    r.description = what;
    r.rules = std::move(rules);
    const auto t0 = Clock::now();
    try {
      body(r);
    } catch (const std::exception& e) {
      r.broken.push_back(RuleFinding{"KIT", -1, std::string("the case could not be flown: ") + e.what()});
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (opt_.on_case) opt_.on_case(r);
    report_.cases.push_back(std::move(r));
  }

  // Flies `rec`'s config's checks: a completed run, the law rules on it, C1 against the reference.
  void Judge(CaseResult& r, const Recording& rec, const char* exercised) {
    if (RigSideFault(rec)) {  // twice: the case has no verdict (never pass, never blamed on the SCAS)
      r.broken.push_back(RuleFinding{"RIG", -1, "undetermined, the rig failed twice: " + rec.message});
      return;
    }
    if (rec.outcome == RunOutcome::kRigFault) {
      r.broken.push_back(RuleFinding{"A1", -1, rec.message});
      return;
    }
    const LawCheck l = CheckLawRules(rec, opt_.tolerance, opt_.integrator_tolerance);
    r.broken.insert(r.broken.end(), l.broken.begin(), l.broken.end());
    r.note += (r.note.empty() ? "" : "; ") + std::to_string(l.frames) + " frames, " + std::to_string(l.held_frames) + " held, " +
              std::to_string(l.windup_frames) + " integrator held by anti-windup";
    if (exercised != nullptr && exercised[0] != '\0') r.broken.push_back(RuleFinding{"KIT", -1, std::string("the case did not exercise its rule: ") + exercised});
    if (rec.config.mode != StepMode::kLockstep) return;
    const Recording ref = SimulateOffline(rec.config);
    int64_t step = -1;
    const std::string why = FirstDivergence(rec, ref, opt_.trace_tolerance, opt_.tolerance, &step);
    if (!why.empty()) r.broken.push_back(RuleFinding{"C1", step, "closed loop differs from the reference SCAS on the same plant: " + why});
  }

  void Behaviour(const std::string& name, const std::string& what, std::vector<std::string> rules,
                 const std::function<RunConfig()>& make, const std::function<const char*(const LawCheck&)>& exercised) {
    Case(name, what, std::move(rules), [&](CaseResult& r) {
      const Recording rec = FlyOnce(client_, make());
      const char* ex = "";
      if (exercised && rec.outcome != RunOutcome::kRigFault) {
        // Whether the case exercised its rule is a property of the reference run, not of the SCAS under test.
        ex = exercised(CheckLawRules(SimulateOffline(rec.config), 0.0, 0.0));
      }
      Judge(r, rec, ex);
    });
  }

  void Discovery(CaseResult& r) {
    const PeerReport rep = DiscoverPeers(opt_.dds, std::chrono::milliseconds(2500));
    const PeerParticipant* scas = nullptr;
    for (const auto& p : rep.participants)
      if (p.Role() == "scas") scas = &p;
    if (scas == nullptr) {
      r.broken.push_back(RuleFinding{"W3", -1, "no participant writing clearrig/actuators discovered in 2.5 s"});
      return;
    }
    r.note = "SCAS participant '" + scas->name + "', " + std::to_string(scas->endpoints.size()) + " clearrig/ endpoints";
    const std::map<std::string, bool> need = {{"clearrig/config", false}, {"clearrig/control", false}, {"clearrig/sensors", false},
                                              {"clearrig/pilot", false}, {"clearrig/actuators", true}, {"clearrig/status", true}};
    for (const auto& [topic, writer] : need) {
      const PeerEndpoint* e = nullptr;
      for (const auto& pe : scas->endpoints)
        if (pe.topic == topic && pe.writer == writer) e = &pe;
      if (e == nullptr) {
        r.broken.push_back(RuleFinding{"W3", -1, std::string("no ") + (writer ? "writer" : "reader") + " of " + topic});
        continue;
      }
      for (const auto& why : e->problems)
        r.broken.push_back(RuleFinding{why.rfind("type", 0) == 0 ? "W2" : "W3", -1, topic + ": " + why});
      if (topic == "clearrig/actuators" && (e->liveliness != "manual by topic" || std::abs(e->lease_s - 0.5) > 1e-9))
        r.broken.push_back(RuleFinding{"T1", -1, "actuator writer liveliness " + e->liveliness + ", lease " + Num(e->lease_s) + " s (manual by topic, 0.5 s)"});
    }
  }

  // The offered deadline of the SCAS's actuator writer now (s, < 0 infinite); NaN when not found.
  double OfferedDeadline() {
    const PeerReport rep = DiscoverPeers(opt_.dds, std::chrono::milliseconds(1500));
    for (const auto& p : rep.participants) {
      if (p.Role() != "scas") continue;
      for (const auto& e : p.endpoints)
        if (e.topic == "clearrig/actuators" && e.writer) return e.deadline_s;
    }
    return std::nan("");
  }

  void Status(CaseResult& r) {
    // M1: statuses while idle, for 1.5 s.
    std::vector<Clock::time_point> seen;
    std::set<uint32_t> ids;
    const auto end = Clock::now() + std::chrono::milliseconds(1500);
    while (Clock::now() < end) {
      auto v = client_.WaitStatus(NodeKind::kScas, [](const StatusSample&) { return true; }, std::chrono::milliseconds(100));
      if (v) {
        seen.push_back(v->seen);
        ids.insert(v->status.node_id);
      }
    }
    double gap = seen.size() < 2 ? 1.5 : 0.0;
    for (size_t i = 1; i < seen.size(); ++i) gap = std::max(gap, std::chrono::duration<double>(seen[i] - seen[i - 1]).count());
    r.note = std::to_string(seen.size()) + " SCAS statuses in 1.5 s idle, largest gap " + Ms(gap);
    if (seen.size() < 5 || gap > 0.4) r.broken.push_back(RuleFinding{"M1", -1, "status not published every 200 ms while idle (" + r.note + ")"});
    if (ids.size() > 1) r.broken.push_back(RuleFinding{"M1", -1, "node_id changed while idle"});
    // M3: READY "configured" with the run id.
    RunConfig c = Base();
    const std::string why = client_.Configure(c);
    if (!why.empty()) {
      r.broken.push_back(RuleFinding{"M3", -1, "not READY for a configuration: " + why});
      return;
    }
    for (const auto& [id, v] : client_.nodes()) {
      if (v.status.kind == NodeKind::kScas && v.status.run_id == c.run_id && NameOf(v.status.message) != "configured" &&
          v.status.state == NodeState::kReady && NameOf(v.status.message) != "ready")
        r.note += "; READY message '" + NameOf(v.status.message) + "'";
    }
    ResetNodes(r);
  }

  // CMD_RESET, then both nodes UNCONFIGURED (rule M7 for the SCAS) before anything else is sent:
  // the control and config topics are independent, so a node could otherwise take a later
  // configuration first and the reset after it. Returns the SCAS's time to UNCONFIGURED (s).
  double ResetNodes(CaseResult& r) {
    const auto t0 = Clock::now();
    client_.Command(RunCommand::kReset, 0);
    double scas_s = -1.0;
    bool plant = false;
    const auto end = t0 + std::chrono::seconds(2);
    while (Clock::now() < end && (scas_s < 0 || !plant)) {
      const auto v = client_.WaitStatus(NodeKind::kScas, [](const StatusSample& s) { return s.state == NodeState::kUnconfigured; },
                                        std::chrono::milliseconds(50));
      if (v && scas_s < 0) scas_s = std::chrono::duration<double>(v->seen - t0).count();
      for (const auto& [id, n] : client_.nodes())
        if (n.status.kind == NodeKind::kPlant && n.status.state == NodeState::kUnconfigured && n.seen >= t0) plant = true;
    }
    if (scas_s < 0 || scas_s > 1.0)
      r.broken.push_back(RuleFinding{"M7", -1, "CMD_RESET: the SCAS did not report UNCONFIGURED within 1 s"});
    return scas_s;
  }

  void CampaignPoint(CaseResult& r, size_t i) {
    port_.flown.clear();
    const clearance::HilRunRecord dut = flier_.Fly(points_[i], plan_);
    const clearance::HilRunRecord ref = ref_flier_.Fly(points_[i], plan_);
    for (const Recording& rec : port_.flown) Judge(r, rec, nullptr);
    if (dut.verdict == clearance::HilVerdict::kRigFault) return;  // A1 already says why
    for (size_t k = 0; k < dut.verdicts.size() && k < ref.verdicts.size(); ++k) {
      const auto &a = dut.verdicts[k], &b = ref.verdicts[k];
      const bool same_margin = (std::isnan(a.margin) && std::isnan(b.margin)) || Within(a.margin, b.margin, opt_.trace_tolerance);
      if (a.pass != b.pass || !same_margin) {
        r.broken.push_back(RuleFinding{"C2", -1, "criterion '" + plan_.criteria[k]->name() + "': " + (a.pass ? "pass" : "fail") +
                                                     " margin " + Num(a.margin) + ", reference " + (b.pass ? "pass" : "fail") +
                                                     " margin " + Num(b.margin)});
      }
    }
    r.note += "; verdict " + std::string(dut.verdict == clearance::HilVerdict::kPass ? "pass" : "fail") + " (reference " +
              (ref.verdict == clearance::HilVerdict::kPass ? "pass" : "fail") + "), margin " + Num(dut.margin);
  }

  void Realtime(CaseResult& r, const RunConfig& base) {
    for (const unsigned divider : {1u, 2u}) {
      RunConfig c = base;
      c.mode = StepMode::kRealtime;
      c.frame_divider = divider;
      c.num_steps = Step(c, 2.0);
      RunConfig probe = c;
      std::string why = client_.Configure(probe);
      if (!why.empty()) {
        r.broken.push_back(RuleFinding{"M3", -1, "not READY for a real-time configuration: " + why});
        return;
      }
      const double period = std::floor(1e9 * divider / c.plant_rate_hz) * 1e-9;
      const double offered = OfferedDeadline();
      r.note += (r.note.empty() ? "" : "; ") + std::string("real time 1/") + std::to_string(divider) + ": offered deadline " +
                (offered < 0 ? std::string("infinite") : Ms(offered));
      if (!(std::abs(offered - period) <= 1e-6)) {  // a deadline travels as seconds + fraction: allow its rounding
        r.broken.push_back(RuleFinding{"T2", -1, "real-time frame period " + Num(period) + " s: actuator writer offers " +
                                                     (offered < 0 ? std::string("an infinite deadline") : Num(offered) + " s")});
      }
      const Recording rec = FlyOnce(client_, c);
      Judge(r, rec, nullptr);
      for (const auto& [id, v] : client_.nodes()) {
        if (v.status.kind != NodeKind::kPlant || v.status.run_id != rec.config.run_id) continue;
        const uint64_t frames = rec.sensors.size();
        r.note += ", " + std::to_string(v.status.deadline_misses) + " deadline misses in " + std::to_string(frames) + " frames";
        if (v.status.deadline_misses * 50 > frames)
          r.broken.push_back(RuleFinding{"T3", -1, std::to_string(v.status.deadline_misses) + " of " + std::to_string(frames) + " answers missed their deadline"});
      }
      // And back to lockstep: the offer must become infinite again.
      RunConfig l = base;
      why = client_.Configure(l);
      const double back = why.empty() ? OfferedDeadline() : std::nan("");
      if (!(back < 0)) r.broken.push_back(RuleFinding{"T2", -1, "lockstep configuration after a real-time one: actuator writer offers " + Num(back) + " s, infinite expected"});
    }
    ResetNodes(r);
  }

  // Starts a long lockstep run, lets it fly ~1 s, sends `cmd`; the SCAS must be READY for it within 1 s.
  void StopMidRun(CaseResult& r, const RunConfig& base, RunCommand cmd, const char* name) {
    RunConfig c = base;
    c.num_steps = Step(c, 600.0);
    const std::string why = client_.Configure(c);
    if (!why.empty()) {
      r.broken.push_back(RuleFinding{"M3", -1, std::string(name) + ": not READY: " + why});
      return;
    }
    client_.Command(RunCommand::kStart, c.run_id);
    const auto running = client_.WaitStatus(NodeKind::kScas, [&](const StatusSample& s) { return s.run_id == c.run_id && s.state == NodeState::kRunning; },
                                            std::chrono::seconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well into the run
    if (!running) {
      std::string last;
      for (const auto& [id, v] : client_.nodes())
        last += std::string(" ") + (v.status.kind == NodeKind::kScas ? "scas" : "plant") + " " + NodeStateName(v.status.state) + " '" +
                NameOf(v.status.message) + "' run " + std::to_string(v.status.run_id) + " step " + std::to_string(v.status.step) + ";";
      r.broken.push_back(RuleFinding{"M4", -1, std::string(name) + ": SCAS not RUNNING within 5 s of CMD_START (run " +
                                                   std::to_string(c.run_id) + "; last statuses:" + last + ")"});
    }
    client_.Command(cmd, c.run_id);
    const auto t0 = Clock::now();
    const auto ready = client_.WaitStatus(NodeKind::kScas, [&](const StatusSample& s) {
      return s.run_id == c.run_id && s.state == NodeState::kReady && NameOf(s.message) != "configured";
    }, std::chrono::seconds(1));
    if (!ready) {
      r.broken.push_back(RuleFinding{"M6", -1, std::string(name) + ": the SCAS did not report READY within 1 s"});
    } else {
      r.note += std::string(r.note.empty() ? "" : "; ") + name + ": READY after " + Ms(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    // The next run starts from a fresh law: L6 on its first frame.
    Judge(r, FlyOnce(client_, base), nullptr);
  }

  void Commands(CaseResult& r, const RunConfig& base) {
    StopMidRun(r, base, RunCommand::kStop, "CMD_STOP");
    StopMidRun(r, base, RunCommand::kAbort, "CMD_ABORT");
    RunConfig c = base;
    if (const std::string why = client_.Configure(c); !why.empty()) {
      r.broken.push_back(RuleFinding{"M3", -1, "not READY: " + why});
      return;
    }
    const double t = ResetNodes(r);
    if (t >= 0) r.note += "; CMD_RESET: UNCONFIGURED after " + Ms(t);
    Judge(r, FlyOnce(client_, base), nullptr);  // M3 after a reset: configured again, flies
  }

  ConformanceOptions opt_;
  RigClient client_;
  KitPort port_;
  RigFlier flier_;
  InProcessRunPort ref_port_;
  RigFlier ref_flier_;
  clearance::HilPlan plan_;
  std::vector<Eigen::VectorXd> points_;
  std::vector<std::string> labels_;
  ConformanceReport report_;
};

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') {  // not allowed in XML 1.0 (a SCAS's status text)
      o += '?';
      continue;
    }
    switch (ch) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

std::string Finding(const RuleFinding& b) {
  return "rule " + b.rule + (b.step >= 0 ? " at step " + std::to_string(b.step) : std::string()) + ": " + b.what;
}

}  // namespace

ConformanceReport RunConformance(const clearance::CampaignSpec& spec, const ConformanceOptions& options) {
  Kit kit(spec, options);
  return kit.Run();
}

void PrintConformanceReport(const ConformanceReport& report, std::ostream& out) {
  out << "SCAS conformance (docs/icd.md rules) of '" << report.scas << "'\n";
  for (const auto& c : report.cases) {
    char t[32];
    std::snprintf(t, sizeof(t), "%6.1f s", c.seconds);
    out << (c.passed() ? "  PASS  " : (c.undetermined() ? "  UNDET " : "  FAIL  ")) << c.name << "  [" << t << "]  " << c.note << "\n";
    for (const auto& b : c.broken) out << "          " << Finding(b) << "\n";
  }
  const auto rules = report.broken_rules();
  const bool only_rig = !report.passed() && report.first_broken() == nullptr;
  out << (report.passed() ? "CONFORMS" : (only_rig ? "UNDETERMINED" : "DOES NOT CONFORM")) << ": " << report.cases.size() - static_cast<size_t>(report.failed_cases())
      << " of " << report.cases.size() << " cases passed";
  if (report.undetermined_cases() > 0)
    out << "; " << report.undetermined_cases() << " case(s) without a verdict (the rig failed twice: RIG, not the SCAS)";
  std::string where;
  if (const RuleFinding* first = report.first_broken(&where); first != nullptr) {
    out << "; rules broken:";
    for (const auto& r : rules)
      if (r != "RIG") out << " " << r;
    out << "; first: rule " << first->rule << (first->step >= 0 ? " at step " + std::to_string(first->step) : std::string()) << " in case "
        << where;
  }
  out << "\n";
}

std::string ConformanceJUnit(const ConformanceReport& report) {
  std::ostringstream o;
  double total = 0.0;
  for (const auto& c : report.cases) total += c.seconds;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"scas-conformance\" tests=\"" << report.cases.size()
    << "\" failures=\"" << report.failed_cases() - report.undetermined_cases() << "\" errors=\"" << report.undetermined_cases()
    << "\" time=\"" << total << "\">\n";
  for (const auto& c : report.cases) {
    o << "    <testcase classname=\"conformance." << XmlEscape(report.scas) << "\" name=\"" << XmlEscape(c.name) << "\" time=\"" << c.seconds << "\">\n";
    if (c.undetermined()) {
      std::string text;
      for (const auto& b : c.broken) text += Finding(b) + "\n";
      o << "      <error message=\"undetermined: the rig failed twice (no verdict on the SCAS)\">" << XmlEscape(text) << "</error>\n";
    } else if (!c.passed()) {
      std::string rules, text;
      for (const auto& b : c.broken) {
        rules += (rules.empty() ? "" : " ") + b.rule;
        text += Finding(b) + "\n";
      }
      o << "      <failure message=\"rules broken: " << XmlEscape(rules) << "\">" << XmlEscape(text) << "</failure>\n";
    }
    o << "      <system-out>" << XmlEscape("rules: ") ;
    for (const auto& r : c.rules) o << XmlEscape(r) << " ";
    o << XmlEscape("; " + c.note) << "</system-out>\n    </testcase>\n";
  }
  o << "  </testsuite>\n</testsuites>\n";
  return o.str();
}

}  // namespace clearrig::rig
