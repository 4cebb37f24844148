#include "clearance/criteria/criterion.h"

#include <stdexcept>

#include "clearance/lti/discretize.h"
#include "clearance/lti/interconnect.h"

namespace clearance {

CriterionVerdict Criterion::EvaluateTrace(const ResponseTrace& /*trace*/) const {
  throw std::logic_error("criterion '" + name() + "' (" + type() + ") cannot judge a trace");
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
