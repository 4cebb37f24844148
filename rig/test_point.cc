#include "rig/test_point.h"

#include <stdexcept>

#include "rig/scas_stepper.h"

namespace clearrig::rig {

RunConfig PointConfig(const clearance::models::AircraftModel& model,
                      const clearance::models::PiRateScas& scas,
                      const clearance::models::ParamVector& p, const std::string& point_name) {
  RunConfig c;
  c.model_name = model.name();
  c.point_name = point_name;
  c.schedule_name = scas.name();
  c.model = model.Linearize(p);
  c.model.Validate();
  const auto& infos = model.parameters();
  for (size_t i = 0; i < infos.size() && c.params.size() < static_cast<size_t>(kMaxParams); ++i) {
    c.params.emplace_back(infos[i].name, p(static_cast<Eigen::Index>(i)));
    if (infos[i].name == "tilt_deg") c.tilt_deg = p(static_cast<Eigen::Index>(i));
  }
  c.law = LawFromCore(scas, model, p, c.model.input_names);
  c.theta_output = c.model.OutputIndex(scas.config().attitude_output);
  c.q_output = c.model.OutputIndex(scas.config().rate_output);
  c.x0 = Eigen::VectorXd::Zero(c.model.num_states());
  ValidateRunConfig(c);
  return c;
}

}  // namespace clearrig::rig
