// Campaign parser: a valid campaign parses; every bad file gives its expected located message.
#include <gtest/gtest.h>

#include <string>

#include "clearance/campaign/campaign.h"
#include "clearance/models/scas.h"

namespace clearance {
namespace {

const char* kValid = R"(campaign: qtw-test
description: parser test
seed: 7
model:
  builtin: qtw
  fixed: {tilt_deg: 15}
scas: baseline
parameters:
  - name: tilt_deg
    range: [0, 90]
  - name: M_w_scale
    range: [0.5, 1.5]
    nominal: 1.0
criteria:
  - name: stable
    type: d_region
    region: [{half_plane: {sigma: 0.0}}]
  - name: damped
    type: d_region
    region: [{sector: {zeta_min: 0.1}}, {disk: {radius: 100}}]
stages:
  - name: nominal
    method: nominal
  - name: grid
    method: grid
    axes: [tilt_deg, M_w_scale]
    points: 5
)";

// A user expression model with a user static-feedback law (docs/campaign.md, "User models").
const char* kValidUser = R"yaml(campaign: user-test
model:
  expression:
    name: lag-lag-integrator
    parameters:
      - {name: a, unit: rad/s, nominal: 2.0, range: [0.4, 3.0], valid: [0, 100]}
      - {name: b, unit: rad/s, nominal: 1.5, range: [0.4, 3.0]}
      - {name: k_scale, nominal: 1.0}
    states: [theta, q, q_dot]
    inputs: [u]
    A: [[0, 1, 0], [0, 0, 1], [0, "-a * b", "-(a + b)"]]
    B: [[0], [0], ["k_scale"]]
scas:
  static_feedback:
    name: P
    measured_outputs: [theta]
    controlled_inputs: [u]
    gain: [[2.5]]
parameters: all
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
stages:
  - {name: grid, method: grid, axes: [a, b], points: 5}
)yaml";

// A user tabulated model with a user gain-scheduled PI+rate law.
const char* kValidTable = R"yaml(campaign: table-test
model:
  tabulated:
    name: pitch-table
    schedule_parameter: V
    schedule_unit: m/s
    states: [alpha, q, theta]
    inputs: [de]
    points:
      - {name: V20, schedule: 20, A: [[-1, 1, 0], [-4, -2, 0], [0, 1, 0]], B: [[0], [-0.1], [0]]}
      - {name: V40, schedule: 40, A: [[-2, 1, 0], [-16, -4, 0], [0, 1, 0]], B: [[0], [-0.4], [0]]}
  point: V40
scas:
  pi_rate:
    name: user-pi
    effectors: [de]
    schedule_parameter: V
    breakpoints: [20, 40]
    gains:
      - {k_p: -20, k_i: -10, k_rate: [5]}
      - {k_p: -10, k_i: -5, k_rate: [2]}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
stages:
  - {name: grid, method: grid, axes: [V], points: 5}
)yaml";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "test setup: '" << from << "' not in the valid campaign";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST(CampaignParse, ValidCampaignParses) {
  const CampaignSpec c = ParseCampaign(kValid, "valid.yaml");
  EXPECT_EQ(c.name, "qtw-test");
  EXPECT_EQ(c.seed, 7u);
  ASSERT_EQ(c.space.size(), 2);
  EXPECT_EQ(c.ParameterNames()[0], "tilt_deg");
  EXPECT_EQ(c.ParameterNames()[1], "M_w_scale");
  EXPECT_DOUBLE_EQ(c.space.parameter(0).distribution.lo, 0.0);
  EXPECT_DOUBLE_EQ(c.space.parameter(0).distribution.hi, 90.0);
  EXPECT_DOUBLE_EQ(c.space.parameter(0).distribution.nominal, 15.0);  // from model.fixed
  ASSERT_EQ(c.criteria.size(), 2u);
  ASSERT_EQ(c.stages.size(), 2u);
  EXPECT_EQ(c.stages[1].kind, MethodKind::kGrid);
  EXPECT_EQ(c.command_input, "theta_cmd");
  EXPECT_EQ(c.response_output, "theta");
  EXPECT_EQ(c.error_output, "e_theta");
  // The full model vector puts the uncertain values at their model indices.
  Eigen::VectorXd u(2);
  u << 30.0, 1.2;
  const Eigen::VectorXd p = c.ToModel(u);
  EXPECT_DOUBLE_EQ(p(c.model->ParameterIndex("tilt_deg")), 30.0);
  EXPECT_DOUBLE_EQ(p(c.model->ParameterIndex("M_w_scale")), 1.2);
}

struct BadCase {
  const char* what;
  std::string text;
  const char* expect;  // substring of the message, which also carries file:line:col
};

// Every case must fail to parse with a message that starts with bad.yaml:LINE and contains `expect`.
void ExpectErrors(const std::vector<BadCase>& cases) {
  for (const auto& c : cases) {
    try {
      ParseCampaign(c.text, "bad.yaml");
      ADD_FAILURE() << c.what << ": no error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": got '" << msg << "'";
      EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << c.what << ": message must start with file:line: '" << msg << "'";
      EXPECT_GT(e.line(), 0) << c.what;
    }
  }
}

TEST(CampaignParse, EveryValidationErrorNamesFileLineAndField) {
  const std::string v = kValid;
  const std::vector<BadCase> cases = {
      {"yaml syntax", "campaign: [unclosed\n", "bad.yaml:2:1: YAML syntax error"},
      {"not a map", "- 1\n- 2\n", "a campaign file is a YAML map"},
      {"missing campaign", Replace(v, "campaign: qtw-test\n", ""), "missing required key 'campaign'"},
      {"bad name", Replace(v, "campaign: qtw-test", "campaign: 'bad name!'"), "bad.yaml:1:11: campaign: a campaign name"},
      {"unknown top key", v + "stagse: []\n", "unknown key 'stagse' (did you mean 'stages'?)"},
      {"seed negative", Replace(v, "seed: 7", "seed: -3"), "seed: expected an integer in"},
      {"seed not a number", Replace(v, "seed: 7", "seed: seven"), "seed: expected a number, got 'seven'"},
      {"confidence range", Replace(v, "seed: 7", "seed: 7\nconfidence: 1.5"), "confidence: expected 0.5 < confidence < 1"},
      {"unknown model", Replace(v, "builtin: qtw", "builtin: qtv"), "bad.yaml:5:12: model.builtin: unknown value 'qtv'; expected one of: qtw, mh1000 (did you mean 'qtw'?)"},
      {"unknown model key", Replace(v, "  fixed: {tilt_deg: 15}", "  fixd: {tilt_deg: 15}"), "unknown key 'fixd' (did you mean 'fixed'?)"},
      {"unknown fixed param", Replace(v, "fixed: {tilt_deg: 15}", "fixed: {tilt: 15}"), "model.fixed.tilt"},
      {"unknown scas", Replace(v, "scas: baseline", "scas: basline"), "scas: unknown value 'basline'"},
      {"unknown parameter", Replace(v, "  - name: M_w_scale", "  - name: M_x_scale"), "parameters[1]"},
      {"reversed range", Replace(v, "range: [0.5, 1.5]", "range: [1.5, 0.5]"), "parameters[1].range: expected lo < hi"},
      {"range not pair", Replace(v, "range: [0.5, 1.5]", "range: [0.5]"), "parameters[1].range: expected [lo, hi]"},
      {"nominal outside", Replace(v, "nominal: 1.0", "nominal: 2.0"), "parameters[1].nominal: nominal 2.000000 lies outside the range"},
      {"parameter twice", Replace(v, "  - name: M_w_scale", "  - name: tilt_deg"), "parameter 'tilt_deg' listed twice"},
      {"unknown param key", Replace(v, "    nominal: 1.0", "    nominl: 1.0"), "unknown key 'nominl' (did you mean 'nominal'?)"},
      {"bad distribution", Replace(v, "    nominal: 1.0", "    distribution: normal"), "unknown value 'normal'; expected one of: uniform, gaussian, truncated_gaussian"},
      {"gaussian without sigma", Replace(v, "    nominal: 1.0", "    distribution: gaussian\n    sigma: 0"), "needs sigma > 0"},
      {"outside model validity", Replace(v, "range: [0, 90]", "range: [0, 120]"), "leaves the model's valid range"},
      {"no criteria", Replace(v, "criteria:\n", "criteria: []\nx_criteria:\n"), "criteria: expected a non-empty list of criteria"},
      {"unknown criterion type", Replace(v, "type: d_region\n    region: [{half", "type: d_regoin\n    region: [{half"), "criteria[0].type: unknown value 'd_regoin'"},
      {"unknown primitive", Replace(v, "{half_plane: {sigma: 0.0}}", "{halfplane: {sigma: 0.0}}"), "unknown D-region primitive 'halfplane' (did you mean 'half_plane'?)"},
      {"bad sector", Replace(v, "zeta_min: 0.1", "zeta_min: 1.5"), "criteria[1].region[0].sector.zeta_min: expected 0 <= zeta_min < 1"},
      {"bad disk", Replace(v, "radius: 100", "radius: -1"), "expected radius > 0"},
      {"criterion twice", Replace(v, "name: damped", "name: stable"), "criterion 'stable' defined twice"},
      {"unknown criterion key", Replace(v, "    region: [{sector", "    regoin: [{sector"), "criteria[1]"},
      {"no stages", Replace(v, "stages:\n  - name: nominal\n    method: nominal\n  - name: grid\n    method: grid\n    axes: [tilt_deg, M_w_scale]\n    points: 5\n", "stages: []\n"), "stages: expected a non-empty list of stages"},
      {"unknown method", Replace(v, "method: grid", "method: gird"), "stages[1].method: unknown value 'gird'"},
      {"stage twice", Replace(v, "  - name: grid", "  - name: nominal"), "stage 'nominal' defined twice"},
      {"margins negative", Replace(v, "  - name: damped\n    type: d_region\n    region: [{sector: {zeta_min: 0.1}}, {disk: {radius: 100}}]", "  - name: m\n    type: margins\n    gain_margin_db: -6"), "gain_margin_db: expected >= 0 dB"},
      {"step without requirement", Replace(v, "  - name: damped\n    type: d_region\n    region: [{sector: {zeta_min: 0.1}}, {disk: {radius: 100}}]", "  - name: s\n    type: step_response"), "needs at least one requirement"},
      {"modal bad window", Replace(v, "  - name: damped\n    type: d_region\n    region: [{sector: {zeta_min: 0.1}}, {disk: {radius: 100}}]", "  - name: m\n    type: modal\n    short_period: {wn: [6, 4]}"), "short_period.wn: expected lo < hi"},
  };
  ExpectErrors(cases);
}

// Found by tests/fuzz/fuzz_campaign: a map key that is itself a map or a list (a tag glued to
// the key, "{!sector: {...}}", or a YAML complex key "? [a, b]") escaped as yaml-cpp's
// TypedBadConversion instead of a located InputError.
TEST(CampaignParse, AMapKeyThatIsNotAScalarIsALocatedError) {
  const std::string v = kValid;
  const std::vector<BadCase> cases = {
      {"tagged key swallowing its map", Replace(v, "{sector: {zeta_min: 0.1}}", "{!sector: {zeta_min: 0.1}}"),
       "a map key must be a plain scalar"},
      {"complex key at the top", v + "? [a, b]\n: 1\n", "a map key must be a plain scalar"},
      {"complex key in a parameter", Replace(v, "    nominal: 1.0", "    ? {x: 1}\n    : 2"),
       "a map key must be a plain scalar"},
  };
  ExpectErrors(cases);
}

TEST(CampaignParse, UserExpressionModelWithStaticFeedback) {
  const CampaignSpec c = ParseCampaign(kValidUser, "user.yaml");
  EXPECT_FALSE(c.builtin_model);
  EXPECT_EQ(c.model_name, "lag-lag-integrator");
  EXPECT_EQ(c.scas_name, "P");
  // `parameters: all` takes the uncertain ones (k_scale has no range: fixed).
  ASSERT_EQ(c.space.size(), 2);
  EXPECT_EQ(c.ParameterNames(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.units[0], "rad/s");
  EXPECT_DOUBLE_EQ(c.space.parameter(1).distribution.lo, 0.4);
  EXPECT_DOUBLE_EQ(c.space.parameter(1).distribution.hi, 3.0);
  EXPECT_EQ(c.command_input, "u_cmd");
  EXPECT_EQ(c.response_output, "theta");
  // The closed loop is the companion matrix of s^3 + (a+b) s^2 + ab s + K.
  Eigen::VectorXd u(2);
  u << 1.25, 0.5;
  const models::ClosedLoop cl = models::Close(*c.model, *c.scas, c.ToModel(u));
  EXPECT_DOUBLE_EQ(cl.system.a(2, 0), -2.5);
  EXPECT_DOUBLE_EQ(cl.system.a(2, 1), -0.625);
  EXPECT_DOUBLE_EQ(cl.system.a(2, 2), -1.75);
}

TEST(CampaignParse, UserTabulatedModelWithPiRateLaw) {
  const CampaignSpec c = ParseCampaign(kValidTable, "table.yaml");
  EXPECT_FALSE(c.builtin_model);
  EXPECT_EQ(c.model_name, "pitch-table");
  EXPECT_EQ(c.scas_name, "user-pi");
  ASSERT_EQ(c.space.size(), 1);
  EXPECT_EQ(c.ParameterNames()[0], "V");
  EXPECT_DOUBLE_EQ(c.space.parameter(0).distribution.nominal, 40.0);  // model.point V40
  EXPECT_EQ(c.command_input, "theta_cmd");
  EXPECT_EQ(c.error_output, "e_theta");
  const models::ClosedLoop cl = models::Close(*c.model, *c.scas, c.base);
  EXPECT_EQ(cl.system.num_states(), 4);  // plant + the PI integrator
}

TEST(CampaignParse, EveryUserModelValidationErrorNamesFileLineAndField) {
  const std::string u = kValidUser, t = kValidTable;
  const std::string scas_p = "scas:\n  static_feedback:\n    name: P\n    measured_outputs: [theta]\n    controlled_inputs: [u]\n    gain: [[2.5]]\n";
  const std::vector<BadCase> cases = {
      {"misspelt model kind", Replace(u, "  expression:", "  expresion:"), "bad.yaml:3:3: model.expresion: unknown key 'expresion' (did you mean 'expression'?)"},
      {"two model kinds", Replace(u, "  expression:", "  builtin: qtw\n  expression:"), "model: give exactly one of 'builtin', 'expression' or 'tabulated'"},
      {"misspelt expression key", Replace(u, "    states:", "    stats:"), "bad.yaml:9:5: model.expression.stats: unknown key 'stats' (did you mean 'states'?)"},
      {"missing B", Replace(u, "    B: [[0], [0], [\"k_scale\"]]\n", ""), "model.expression: missing required key 'B'"},
      {"A row count", Replace(u, "A: [[0, 1, 0], [0, 0, 1], [0, \"-a * b\", \"-(a + b)\"]]", "A: [[0, 1, 0], [0, 0, 1]]"), "bad.yaml:11:8: model.expression.A: expected a matrix of 3 x 3 (states x states): a list of 3 rows"},
      {"A row length", Replace(u, "[0, 0, 1], [0, \"-a", "[0, 0], [0, \"-a"), "bad.yaml:11:20: model.expression.A[1]: expected a row of 3 entries"},
      {"unknown name in entry", Replace(u, "\"-a * b\"", "\"-a * c\""), "bad.yaml:11:35: model.expression.A[2][1]: model 'lag-lag-integrator': A[2][1] = '-a * c'"},
      {"entry syntax", Replace(u, "[\"k_scale\"]", "[\"k_scale *\"]"), "model.expression.B[2][0]: model 'lag-lag-integrator': B[2][0] = 'k_scale *'"},
      {"entry not scalar", Replace(u, "[\"k_scale\"]", "[[1]]"), "model.expression.B[2][0]: expected a scalar entry"},
      {"parameter not identifier", Replace(u, "{name: b, unit", "{name: b-2, unit"), "model.expression.parameters[1].name: 'b-2' is not an identifier"},
      {"parameter twice", Replace(u, "{name: b, unit", "{name: a, unit"), "parameter 'a' defined twice"},
      {"parameter nominal outside", Replace(u, "nominal: 1.5, range: [0.4, 3.0]", "nominal: 3.5, range: [0.4, 3.0]"), "model.expression.parameters[1].nominal: nominal lies outside the range"},
      {"parameter key misspelt", Replace(u, "{name: k_scale, nominal: 1.0}", "{name: k_scale, nominl: 1.0}"), "model.expression.parameters[2].nominl: unknown key 'nominl' (did you mean 'nominal'?)"},
      {"gaussian with range", Replace(u, "{name: k_scale, nominal: 1.0}", "{name: k_scale, nominal: 1.0, distribution: gaussian, sigma: 0.1, range: [0, 2]}"), "a gaussian model parameter has no range"},
      {"valid misses the box", Replace(u, "valid: [0, 100]", "valid: [1, 100]"), "model.expression.parameters[0].valid: the valid range must contain the parameter's box"},
      {"outputs without C", Replace(u, "    inputs: [u]\n", "    inputs: [u]\n    outputs: [theta]\n"), "model.expression: give 'outputs' and 'C' together"},
      {"built-in name", Replace(u, "name: lag-lag-integrator", "name: mh1000"), "model.expression.name: 'mh1000' is the name of a built-in model"},
      {"no user law", Replace(u, scas_p, ""), "model: a user model needs a user law"},
      {"built-in law on a user model", Replace(u, scas_p, "scas: K4\n"), "bad.yaml:13:7: scas: a user model needs a user law"},
      {"misspelt law kind", Replace(u, "  static_feedback:", "  static_feedbak:"), "scas.static_feedbak: unknown key 'static_feedbak' (did you mean 'static_feedback'?)"},
      {"gain shape", Replace(u, "gain: [[2.5]]", "gain: [[2.5, 1]]"), "scas.static_feedback.gain[0]: expected a row of 1 entries"},
      {"law channel missing in the plant", Replace(u, "measured_outputs: [theta]", "measured_outputs: [thetta]"), "bad.yaml:14:3: scas: static feedback law 'P': plant has no output named 'thetta'"},
      {"uncertain fixed user parameter", Replace(u, "parameters: all", "parameters: [k_scale]"), "parameter 'k_scale' is fixed in the model"},
      {"tabulated schedule order", Replace(t, "schedule: 40", "schedule: 10"), "model.tabulated.points[1].schedule: schedule values must be strictly increasing"},
      {"tabulated B shape", Replace(t, "B: [[0], [-0.4], [0]]", "B: [[0], [-0.4]]"), "model.tabulated.points[1].B: expected a matrix of 3 x 1 (states x inputs)"},
      {"tabulated point misspelt key", Replace(t, "{name: V40, schedule: 40", "{name: V40, shedule: 40"), "model.tabulated.points[1].shedule: unknown key 'shedule' (did you mean 'schedule'?)"},
      {"tabulated unknown point", Replace(t, "point: V40", "point: V30"), "model.point: unknown value 'V30'; expected one of: V20, V40"},
      {"tabulated C without outputs", Replace(t, "B: [[0], [-0.4], [0]]}", "B: [[0], [-0.4], [0]], C: [[1, 0, 0]]}"), "model.tabulated.points[1]: 'C' needs the model's 'outputs' list"},
      {"pi rate gains per effector", Replace(t, "k_rate: [2]", "k_rate: [2, 1]"), "scas.pi_rate.gains[1].k_rate: expected one rate gain per effector (1)"},
      {"pi rate breakpoints count", Replace(t, "breakpoints: [20, 40]", "breakpoints: [20, 30, 40]"), "scas.pi_rate.breakpoints: expected one breakpoint per gain set (2)"},
      {"pi rate schedule not in model", Replace(t, "schedule_parameter: V\n    breakpoints", "schedule_parameter: tilt_deg\n    breakpoints"), "bad.yaml:14:3: scas: pitch-table: unknown parameter 'tilt_deg' (known: V)"},
      {"pi rate effector not in plant", Replace(t, "effectors: [de]", "effectors: [d_e]"), "scas: PI+rate law 'user-pi'"},
  };
  ExpectErrors(cases);
}

TEST(CampaignParse, HashIdentifiesTheText) {
  const CampaignSpec a = ParseCampaign(kValid, "a.yaml");
  const CampaignSpec b = ParseCampaign(std::string(kValid) + "# comment\n", "a.yaml");
  EXPECT_EQ(a.hash.size(), 16u);
  EXPECT_NE(a.hash, b.hash);
  EXPECT_EQ(a.hash, ParseCampaign(kValid, "other-path.yaml").hash);
}

}  // namespace
}  // namespace clearance
