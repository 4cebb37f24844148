#include "clearance/criteria/criterion.h"

#include <stdexcept>

#include "clearance/lti/discretize.h"
#include "clearance/lti/freq_response.h"
#include "clearance/lti/interconnect.h"
#include "clearance/lti/modal.h"

namespace clearance {

CriterionVerdict Criterion::EvaluateTrace(const ResponseTrace& /*trace*/) const {
  throw std::logic_error("criterion '" + name() + "' (" + type() + ") cannot judge a trace");
}

CriterionVerdict Criterion::EvaluateManoeuvre(const ResponseTrace& trace, const ManoeuvreSpec& m,
                                             const StateSpace* /*model*/, std::string* metrics_json) const {
  if (!judges(m.kind))
    throw std::logic_error("criterion '" + name() + "' (" + type() + ") does not judge a " + ToString(m.kind));
  if (metrics_json != nullptr) *metrics_json = "{}";
  return EvaluateTrace(trace);
}

CriterionVerdict Criterion::EvaluateManoeuvreOnModel(const LoopPoint& point, const ManoeuvreSpec& m,
                                                     std::string* metrics_json) const {
  if (!judges(m.kind))
    throw std::logic_error("criterion '" + name() + "' (" + type() + ") does not judge a " + ToString(m.kind));
  if (metrics_json != nullptr) *metrics_json = "{}";
  return Evaluate(point);
}

StateSpace CommandResponse(const models::ClosedLoop& loop, const std::string& command_input,
                           const std::string& response_output) {
  const int in = loop.system.InputIndex(command_input);
  const int out = loop.system.OutputIndex(response_output);
  StateSpace g = SelectChannels(loop.system, std::vector<int>{in}, std::vector<int>{out});
  const Eigen::MatrixXcd g0 = FreqResponse(g, std::complex<double>(0.0, 1e-6));
  if (g0(0, 0).real() < 0) {
    g.c = -g.c;
    g.d = -g.d;
  }
  return g;
}

ResponseTrace SimulateManoeuvre(const StateSpace& siso, const ManoeuvreSpec& m, double record_s, double dt_s) {
  if (siso.num_inputs() != 1 || siso.num_outputs() != 1) throw std::invalid_argument("SimulateManoeuvre: expected a SISO system");
  if (!(dt_s > 0.0) || !(record_s >= 0.0) || record_s / dt_s > 1e7) throw std::invalid_argument("SimulateManoeuvre: bad dt_s or record_s");
  const auto n = static_cast<Eigen::Index>(record_s / dt_s + 0.5) + 1;
  Eigen::MatrixXd u(n, 1);
  for (Eigen::Index k = 0; k < n; ++k) u(k, 0) = ManoeuvreCommand(m, static_cast<double>(k) * dt_s);
  const Trajectory traj = Simulate(siso, dt_s, u);
  ResponseTrace trace;
  for (Eigen::Index k = 0; k < n; ++k) {
    trace.time_s.push_back(static_cast<double>(k) * dt_s);
    trace.command.push_back(u(k, 0));
    trace.response.push_back(traj.y(k, 0));
  }
  return trace;
}

ResponseTrace SimulateStep(const models::ClosedLoop& loop, const std::string& command_input,
                           const std::string& response_output, double amplitude, double duration_s,
                           double dt_s) {
  const StateSpace& g = loop.system;
  const int in = g.InputIndex(command_input);
  const int out = g.OutputIndex(response_output);
  const StateSpace siso = SelectChannels(g, {in}, {out});
  const int n = static_cast<int>(duration_s / dt_s + 0.5) + 1;
  const Trajectory traj = Step(siso, dt_s, n, 0);
  ResponseTrace trace;
  trace.time_s.resize(static_cast<std::size_t>(n));
  trace.command.assign(static_cast<std::size_t>(n), amplitude);
  trace.response.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    trace.time_s[static_cast<std::size_t>(k)] = traj.t_s(k);
    trace.response[static_cast<std::size_t>(k)] = amplitude * traj.y(k, 0);
  }
  return trace;
}

}  // namespace clearance
