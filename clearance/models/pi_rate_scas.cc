#include "clearance/models/pi_rate_scas.h"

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

PiRateScas::PiRateScas(PiRateScasConfig config) : config_(std::move(config)), schedule_(config_) {}

PiRateGains PiRateScas::GainsAt(const AircraftModel& model, const ParamVector& p) const {
  double s = 0.0;
  bool flag = false;
  if (!config_.schedule_parameter.empty()) s = p[model.ParameterIndex(config_.schedule_parameter)];
  if (!config_.flag_parameter.empty()) flag = p[model.ParameterIndex(config_.flag_parameter)] > 0.5;
  return schedule_.At(s, flag);
}

ClosedLoop PiRateScas::Close(const AircraftModel& model, const StateSpace& plant, const ParamVector& p) const {
  using Eigen::MatrixXd;
  const std::string who = "PI+rate law '" + config_.name + "'";
  const PiRateGains g = GainsAt(model, p);
  const int n = plant.num_states();
  const int m = plant.num_inputs();
  const int ny = plant.num_outputs();
  const int ia = FindName(plant.output_names, config_.attitude_output, who, "output");
  const int ir = FindName(plant.output_names, config_.rate_output, who, "output");
  if (plant.d.row(ia).cwiseAbs().maxCoeff() != 0.0 || plant.d.row(ir).cwiseAbs().maxCoeff() != 0.0) {
    throw std::invalid_argument(who + ": measured outputs must have no feedthrough (D rows of '" +
                                config_.attitude_output + "', '" + config_.rate_output + "')");
  }
  std::vector<int> eff;
  std::vector<bool> is_eff(static_cast<std::size_t>(m), false);
  for (const auto& e : config_.effectors) {
    const int k = FindName(plant.input_names, e, who, "input");
    eff.push_back(k);
    is_eff[static_cast<std::size_t>(k)] = true;
  }
  std::vector<int> pass;
  for (int k = 0; k < m; ++k) {
    if (!is_eff[static_cast<std::size_t>(k)]) pass.push_back(k);
  }
  const Eigen::RowVectorXd c_att = plant.c.row(ia);
  const Eigen::RowVectorXd c_rate = plant.c.row(ir);

  // Closed-loop inputs: [cmd, pass..., u_cas_dist].
  const int npass = static_cast<int>(pass.size());
  const int nin = 1 + npass + 1;
  const int i_dist = nin - 1;
  // Plant input vector u = ux x + uxi xi + uin w, built from the law's definitions.
  MatrixXd ux = MatrixXd::Zero(m, n), uxi = MatrixXd::Zero(m, 1), uin = MatrixXd::Zero(m, nin);
  for (std::size_t j = 0; j < eff.size(); ++j) {
    const int k = eff[j];
    const int jj = static_cast<int>(j);
    // effector_j = k_p (cmd - c_att x) + k_i xi + dist + k_rate_j c_rate x
    const double du_de = PiRateEffector(g, jj, PiRateUcas(g, 1.0, 0.0, 0.0), 0.0);
    const double du_dxi = PiRateEffector(g, jj, PiRateUcas(g, 0.0, 1.0, 0.0), 0.0);
    const double du_ddist = PiRateEffector(g, jj, PiRateUcas(g, 0.0, 0.0, 1.0), 0.0);
    const double du_drate = PiRateEffector(g, jj, 0.0, 1.0);
    ux.row(k) = -du_de * c_att + du_drate * c_rate;
    uxi(k, 0) = du_dxi;
    uin(k, 0) = du_de;
    uin(k, i_dist) = du_ddist;
  }
  for (int j = 0; j < npass; ++j) uin(pass[static_cast<std::size_t>(j)], 1 + j) = 1.0;

  ClosedLoop cl;
  cl.plant = plant;
  cl.loop_signal = "u_cas";
  StateSpace& sys = cl.system;
  sys.a = MatrixXd::Zero(n + 1, n + 1);
  sys.a.topLeftCorner(n, n) = plant.a + plant.b * ux;
  sys.a.topRightCorner(n, 1) = plant.b * uxi;
  sys.a.bottomLeftCorner(1, n) = -c_att;  // d(xi)/dt = cmd - attitude
  sys.b = MatrixXd::Zero(n + 1, nin);
  sys.b.topRows(n) = plant.b * uin;
  sys.b(n, 0) = 1.0;
  const int nout = ny + 2 + m;
  sys.c = MatrixXd::Zero(nout, n + 1);
  sys.d = MatrixXd::Zero(nout, nin);
  sys.c.topLeftCorner(ny, n) = plant.c + plant.d * ux;
  sys.c.block(0, n, ny, 1) = plant.d * uxi;
  sys.d.topRows(ny) = plant.d * uin;
  // e_theta
  sys.c.block(ny, 0, 1, n) = -c_att;
  sys.d(ny, 0) = 1.0;
  // u_cas
  sys.c.block(ny + 1, 0, 1, n) = -PiRateUcas(g, 1.0, 0.0, 0.0) * c_att;
  sys.c(ny + 1, n) = PiRateUcas(g, 0.0, 1.0, 0.0);
  sys.d(ny + 1, 0) = PiRateUcas(g, 1.0, 0.0, 0.0);
  sys.d(ny + 1, i_dist) = PiRateUcas(g, 0.0, 0.0, 1.0);
  // plant inputs
  sys.c.block(ny + 2, 0, m, n) = ux;
  sys.c.block(ny + 2, n, m, 1) = uxi;
  sys.d.bottomRows(m) = uin;
  sys.state_names = plant.state_names;
  sys.state_names.push_back("xi_e_theta");
  sys.input_names.push_back(config_.command_input);
  for (int k : pass) sys.input_names.push_back(plant.input_names[static_cast<std::size_t>(k)]);
  sys.input_names.push_back("u_cas_dist");
  sys.output_names = plant.output_names;
  sys.output_names.push_back("e_theta");
  sys.output_names.push_back("u_cas");
  for (const auto& name : plant.input_names) sys.output_names.push_back(name);
  sys.Validate();

  // Loop broken at u_CAS: inject u_cas into the effectors (rate loop closed), return -(k_p e + k_i xi).
  MatrixXd ux_rate = MatrixXd::Zero(m, n);
  MatrixXd e_col = MatrixXd::Zero(m, 1);
  for (std::size_t j = 0; j < eff.size(); ++j) {
    ux_rate.row(eff[j]) = PiRateEffector(g, static_cast<int>(j), 0.0, 1.0) * c_rate;
    e_col(eff[j], 0) = PiRateEffector(g, static_cast<int>(j), 1.0, 0.0);
  }
  StateSpace& loop = cl.loop;
  loop.a = MatrixXd::Zero(n + 1, n + 1);
  loop.a.topLeftCorner(n, n) = plant.a + plant.b * ux_rate;
  loop.a.bottomLeftCorner(1, n) = -c_att;
  loop.b = MatrixXd::Zero(n + 1, 1);
  loop.b.topRows(n) = plant.b * e_col;
  loop.c = MatrixXd::Zero(1, n + 1);
  loop.c.leftCols(n) = PiRateUcas(g, 1.0, 0.0, 0.0) * c_att;
  loop.c(0, n) = -PiRateUcas(g, 0.0, 1.0, 0.0);
  loop.d = MatrixXd::Zero(1, 1);
  loop.state_names = sys.state_names;
  loop.input_names = {"u_cas"};
  loop.output_names = {"minus_u_cas_return"};
  loop.Validate();

  // Open-loop u_CAS -> rate, no feedback (seed 002 eq. 6).
  StateSpace& g_q = cl.control_to_rate;
  g_q.a = plant.a;
  g_q.b = plant.b * e_col;
  g_q.c = c_rate;
  g_q.d = plant.d.row(ir) * e_col;
  g_q.state_names = plant.state_names;
  g_q.input_names = {"u_cas"};
  g_q.output_names = {config_.rate_output};
  g_q.Validate();

  // Controller: inputs [cmd, attitude, rate, pass..., u_cas_dist], outputs plant inputs.
  StateSpace& k = cl.controller;
  const int nkin = 3 + npass + 1;
  k.a = MatrixXd::Zero(1, 1);
  k.b = MatrixXd::Zero(1, nkin);
  k.b(0, 0) = 1.0;
  k.b(0, 1) = -1.0;
  k.c = uxi;
  k.d = MatrixXd::Zero(m, nkin);
  for (std::size_t j = 0; j < eff.size(); ++j) {
    const int jj = static_cast<int>(j);
    const int row = eff[j];
    k.d(row, 0) = PiRateEffector(g, jj, PiRateUcas(g, 1.0, 0.0, 0.0), 0.0);
    k.d(row, 1) = -k.d(row, 0);
    k.d(row, 2) = PiRateEffector(g, jj, 0.0, 1.0);
    k.d(row, nkin - 1) = PiRateEffector(g, jj, PiRateUcas(g, 0.0, 0.0, 1.0), 0.0);
  }
  for (int j = 0; j < npass; ++j) k.d(pass[static_cast<std::size_t>(j)], 3 + j) = 1.0;
  k.state_names = {"xi_e_theta"};
  k.input_names = {config_.command_input, config_.attitude_output, config_.rate_output};
  for (int kk : pass) k.input_names.push_back(plant.input_names[static_cast<std::size_t>(kk)]);
  k.input_names.push_back("u_cas_dist");
  k.output_names = plant.input_names;
  k.Validate();
  return cl;
}

}  // namespace clearance::models
