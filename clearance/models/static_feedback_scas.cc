#include "clearance/models/static_feedback_scas.h"

#include <stdexcept>

namespace clearance::models {
namespace {

int FindName(const std::vector<std::string>& names, const std::string& name, const std::string& who,
             const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  throw std::invalid_argument(who + ": plant has no " + what + " named '" + name + "'");
}

}  // namespace

void ValidateStaticFeedbackConfig(const StaticFeedbackConfig& c) {
  const std::string who = "static feedback law '" + c.name + "'";
  if (c.measured_outputs.empty()) throw std::invalid_argument(who + ": measured_outputs is empty");
  if (c.controlled_inputs.empty()) throw std::invalid_argument(who + ": controlled_inputs is empty");
  if (c.gain.rows() != static_cast<Eigen::Index>(c.controlled_inputs.size()) ||
      c.gain.cols() != static_cast<Eigen::Index>(c.measured_outputs.size())) {
    throw std::invalid_argument(who + ": gain must be " + std::to_string(c.controlled_inputs.size()) + " x " +
                                std::to_string(c.measured_outputs.size()) + " (controlled_inputs x measured_outputs), got " +
                                std::to_string(c.gain.rows()) + " x " + std::to_string(c.gain.cols()));
  }
  if (!c.gain.allFinite()) throw std::invalid_argument(who + ": gain has non-finite entries");
}

StaticFeedbackScas::StaticFeedbackScas(StaticFeedbackConfig config) : config_(std::move(config)) {
  ValidateStaticFeedbackConfig(config_);
}

ClosedLoop StaticFeedbackScas::Close(const AircraftModel& /*model*/, const StateSpace& plant,
                                     const ParamVector& /*p*/) const {
  using Eigen::MatrixXd;
  const std::string who = "static feedback law '" + config_.name + "'";
  const int n = plant.num_states();
  const int m = plant.num_inputs();
  const int ny = plant.num_outputs();
  const int nc = static_cast<int>(config_.controlled_inputs.size());
  const int nm = static_cast<int>(config_.measured_outputs.size());
  std::vector<int> ic, im;
  std::vector<bool> controlled(static_cast<std::size_t>(m), false);
  for (const auto& u : config_.controlled_inputs) {
    ic.push_back(FindName(plant.input_names, u, who, "input"));
    controlled[static_cast<std::size_t>(ic.back())] = true;
  }
  for (const auto& y : config_.measured_outputs) im.push_back(FindName(plant.output_names, y, who, "output"));
  MatrixXd cy(nm, n), dy(nm, m);
  for (int i = 0; i < nm; ++i) {
    cy.row(i) = plant.c.row(im[static_cast<std::size_t>(i)]);
    dy.row(i) = plant.d.row(im[static_cast<std::size_t>(i)]);
  }
  if (dy.cwiseAbs().maxCoeff() != 0.0) throw std::invalid_argument(who + ": measured outputs must have no feedthrough");
  std::vector<int> pass;
  for (int k = 0; k < m; ++k) {
    if (!controlled[static_cast<std::size_t>(k)]) pass.push_back(k);
  }
  const int npass = static_cast<int>(pass.size());
  const int nin = nc + npass;
  // u = ux x + uin w
  MatrixXd ux = MatrixXd::Zero(m, n), uin = MatrixXd::Zero(m, nin);
  const MatrixXd kc = config_.gain * cy;
  for (int i = 0; i < nc; ++i) {
    ux.row(ic[static_cast<std::size_t>(i)]) = -kc.row(i);
    uin(ic[static_cast<std::size_t>(i)], i) = 1.0;
  }
  for (int j = 0; j < npass; ++j) uin(pass[static_cast<std::size_t>(j)], nc + j) = 1.0;

  ClosedLoop cl;
  cl.plant = plant;
  StateSpace& sys = cl.system;
  sys.a = plant.a + plant.b * ux;
  sys.b = plant.b * uin;
  sys.c = MatrixXd::Zero(ny + m, n);
  sys.d = MatrixXd::Zero(ny + m, nin);
  sys.c.topRows(ny) = plant.c + plant.d * ux;
  sys.d.topRows(ny) = plant.d * uin;
  sys.c.bottomRows(m) = ux;
  sys.d.bottomRows(m) = uin;
  sys.state_names = plant.state_names;
  for (const auto& u : config_.controlled_inputs) sys.input_names.push_back(u + "_cmd");
  for (int k : pass) sys.input_names.push_back(plant.input_names[static_cast<std::size_t>(k)]);
  sys.output_names = plant.output_names;
  for (const auto& u : plant.input_names) sys.output_names.push_back(u);
  sys.Validate();

  StateSpace& k = cl.controller;
  k.a = MatrixXd::Zero(0, 0);
  k.b = MatrixXd::Zero(0, nc + nm + npass);
  k.c = MatrixXd::Zero(m, 0);
  k.d = MatrixXd::Zero(m, nc + nm + npass);
  for (int i = 0; i < nc; ++i) {
    const int row = ic[static_cast<std::size_t>(i)];
    k.d(row, i) = 1.0;
    k.d.block(row, nc, 1, nm) = -config_.gain.row(i);
  }
  for (int j = 0; j < npass; ++j) k.d(pass[static_cast<std::size_t>(j)], nc + nm + j) = 1.0;
  for (const auto& u : config_.controlled_inputs) k.input_names.push_back(u + "_cmd");
  for (const auto& y : config_.measured_outputs) k.input_names.push_back(y);
  for (int kk : pass) k.input_names.push_back(plant.input_names[static_cast<std::size_t>(kk)]);
  k.output_names = plant.input_names;
  k.Validate();

  if (nc == 1) {
    const int u = ic[0];
    cl.loop_signal = config_.controlled_inputs[0];
    cl.loop.a = plant.a;
    cl.loop.b = plant.b.col(u);
    cl.loop.c = kc;
    cl.loop.d = MatrixXd::Zero(1, 1);
    cl.loop.state_names = plant.state_names;
    cl.loop.input_names = {config_.controlled_inputs[0]};
    cl.loop.output_names = {"minus_" + config_.controlled_inputs[0] + "_return"};
    cl.loop.Validate();
    for (int i = 0; i < ny; ++i) {
      if (plant.output_names[static_cast<std::size_t>(i)] != config_.rate_output) continue;
      cl.control_to_rate.a = plant.a;
      cl.control_to_rate.b = plant.b.col(u);
      cl.control_to_rate.c = plant.c.row(i);
      cl.control_to_rate.d = plant.d.block(i, u, 1, 1);
      cl.control_to_rate.state_names = plant.state_names;
      cl.control_to_rate.input_names = {config_.controlled_inputs[0]};
      cl.control_to_rate.output_names = {config_.rate_output};
      cl.control_to_rate.Validate();
    }
  }
  return cl;
}

}  // namespace clearance::models
