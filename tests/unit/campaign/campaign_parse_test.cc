// Campaign parser: a valid campaign parses; every bad file gives its expected located message.
#include <gtest/gtest.h>

#include <string>

#include "clearance/campaign/campaign.h"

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

TEST(CampaignParse, HashIdentifiesTheText) {
  const CampaignSpec a = ParseCampaign(kValid, "a.yaml");
  const CampaignSpec b = ParseCampaign(std::string(kValid) + "# comment\n", "a.yaml");
  EXPECT_EQ(a.hash.size(), 16u);
  EXPECT_NE(a.hash, b.hash);
  EXPECT_EQ(a.hash, ParseCampaign(kValid, "other-path.yaml").hash);
}

}  // namespace
}  // namespace clearance
