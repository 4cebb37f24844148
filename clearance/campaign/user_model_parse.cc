#include "clearance/campaign/user_model_parse.h"

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <memory>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "clearance/models/model_registry.h"

namespace clearance {
namespace {

// Marks `keys` as the known keys of `node` and rejects any other key first, so a misspelt key
// is reported as such (with a suggestion) rather than as a missing required key.
void KnownKeys(const YamlView& node, std::initializer_list<const char*> keys) {
  for (const char* k : keys) node.Has(k);
  node.Finish();
}

bool IsIdentifier(const std::string& s) {
  if (s.empty() || s.size() > 64 || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; });
}

bool IsName(const std::string& s) {
  return !s.empty() && s.size() <= 64 &&
         std::all_of(s.begin(), s.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'; });
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A user model's name: 1-64 of [A-Za-z0-9_-], not a built-in model's name (methods that need a
// built-in model recognise it by name).
std::string ModelName(const YamlView& node, const std::string& fallback) {
  const std::string name = node.String("name", fallback);
  const YamlView at = node.Has("name") ? node.Get("name") : node;
  if (!IsName(name)) throw at.Error("a model name is 1-64 characters of [A-Za-z0-9_-]");
  for (const auto& b : models::BuiltinModels())
    if (b.name == name) throw at.Error("'" + name + "' is the name of a built-in model; give the user model another name");
  return name;
}

// A required, non-empty list of unique identifiers (state, input or output names).
std::vector<std::string> Names(const YamlView& node, const std::string& key) {
  const YamlView list = node.Get(key);
  if (!list.IsSequence() || list.Size() == 0) throw list.Error("expected a non-empty list of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const std::string s = list.At(i).AsString();
    if (!IsIdentifier(s)) throw list.At(i).Error("'" + s + "' is not an identifier ([A-Za-z_][A-Za-z0-9_]*)");
    if (std::find(out.begin(), out.end(), s) != out.end()) throw list.At(i).Error("name '" + s + "' listed twice");
    out.push_back(s);
  }
  return out;
}

// Checks that `m` is a list of `rows` lists of `cols` scalars; `what` says what the rows and
// columns are ("states x inputs").
void CheckShape(const YamlView& m, std::size_t rows, std::size_t cols, const std::string& what) {
  const std::string shape = std::to_string(rows) + " x " + std::to_string(cols) + " (" + what + ")";
  if (!m.IsSequence() || m.Size() != rows) throw m.Error("expected a matrix of " + shape + ": a list of " + std::to_string(rows) + " rows");
  for (std::size_t i = 0; i < rows; ++i) {
    const YamlView row = m.At(i);
    if (!row.IsSequence() || row.Size() != cols) throw row.Error("expected a row of " + std::to_string(cols) + " entries (matrix " + shape + ")");
    for (std::size_t j = 0; j < cols; ++j)
      if (!row.At(j).IsScalar()) throw row.At(j).Error("expected a scalar entry");
  }
}

std::vector<std::vector<std::string>> ExpressionMatrix(const YamlView& m, std::size_t rows, std::size_t cols, const std::string& what) {
  CheckShape(m, rows, cols, what);
  std::vector<std::vector<std::string>> out(rows);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) out[i].push_back(m.At(i).At(j).AsString());
  return out;
}

Eigen::MatrixXd NumberMatrix(const YamlView& m, std::size_t rows, std::size_t cols, const std::string& what) {
  CheckShape(m, rows, cols, what);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = m.At(i).At(j).AsDouble();
  return out;
}

// One entry of an expression model's `parameters` list.
models::ParameterInfo ParseParameterInfo(const YamlView& e) {
  if (!e.IsMap()) throw e.Error("expected a parameter map {name, nominal, range | sigma, ...}");
  KnownKeys(e, {"name", "unit", "description", "nominal", "distribution", "range", "mean", "sigma", "valid"});
  models::ParameterInfo p;
  p.name = e.String("name");
  if (!IsIdentifier(p.name)) throw e.Get("name").Error("'" + p.name + "' is not an identifier ([A-Za-z_][A-Za-z0-9_]*): expressions name it");
  p.unit = e.String("unit", "-");
  p.description = e.String("description", "");
  p.nominal = e.Double("nominal");
  const std::string kind = e.Has("distribution") ? e.Get("distribution").AsEnum({"uniform", "gaussian", "fixed"})
                                                 : (e.Has("range") ? "uniform" : "fixed");
  if (kind == "uniform") {
    p.distribution = models::Distribution::kUniform;
    std::tie(p.lo, p.hi) = e.Range("range");
    if (p.nominal < p.lo || p.nominal > p.hi) throw e.Get("nominal").Error("nominal lies outside the range");
    p.mean = p.nominal;
  } else if (kind == "gaussian") {
    if (e.Has("range")) throw e.Get("range").Error("a gaussian model parameter has no range (its box is mean +/- 3 sigma); narrow it in the campaign's parameters with a truncated_gaussian");
    p.distribution = models::Distribution::kGaussian;
    p.mean = e.Double("mean", p.nominal);
    p.sigma = e.Double("sigma");
    if (!(p.sigma > 0)) throw e.Get("sigma").Error("expected sigma > 0");
    p.lo = p.mean - 3.0 * p.sigma;
    p.hi = p.mean + 3.0 * p.sigma;
  } else {
    if (e.Has("range")) throw e.Get("range").Error("a fixed parameter has no range; use distribution: uniform");
    p.distribution = models::Distribution::kFixed;
    p.lo = p.hi = p.mean = p.nominal;
  }
  if (e.Has("valid")) {
    std::tie(p.valid_min, p.valid_max) = e.Range("valid");
    if (p.lo < p.valid_min || p.hi > p.valid_max) throw e.Get("valid").Error("the valid range must contain the parameter's box [" + std::to_string(p.lo) + ", " + std::to_string(p.hi) + "]");
  }
  e.Finish();
  return p;
}

models::PiRateGains ParseGains(const YamlView& g, std::size_t effectors) {
  if (!g.IsMap()) throw g.Error("expected a gain set {k_p, k_i, k_rate: [...]}");
  KnownKeys(g, {"k_p", "k_i", "k_rate"});
  models::PiRateGains out;
  out.k_p = g.Double("k_p", 0.0);
  out.k_i = g.Double("k_i", 0.0);
  if (g.Has("k_rate")) {
    const YamlView r = g.Get("k_rate");
    const std::vector<double> k = r.AsDoubles();
    if (k.size() != effectors) throw r.Error("expected one rate gain per effector (" + std::to_string(effectors) + ")");
    for (std::size_t j = 0; j < k.size(); ++j) out.k_rate[j] = k[j];
  }
  g.Finish();
  return out;
}

std::vector<double> Limits(const YamlView& node, const std::string& key) {
  auto v = node.Find(key);
  return v ? v->AsDoubles() : std::vector<double>{};
}


}  // namespace

models::ExpressionModelConfig ParseExpressionModelConfig(const YamlView& node) {
  if (!node.IsMap()) throw node.Error("expected a map with keys name, parameters, states, inputs, A, B");
  KnownKeys(node, {"name", "description", "parameters", "states", "inputs", "outputs", "A", "B", "C", "D"});
  models::ExpressionModelConfig c;
  c.name = ModelName(node, c.name);
  c.description = node.String("description", "");
  const YamlView params = node.Get("parameters");
  if (!params.IsSequence() || params.Size() == 0) throw params.Error("expected a non-empty list of parameters");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < params.Size(); ++i) {
    c.parameters.push_back(ParseParameterInfo(params.At(i)));
    if (!seen.insert(c.parameters.back().name).second) throw params.At(i).Get("name").Error("parameter '" + c.parameters.back().name + "' defined twice");
  }
  c.state_names = Names(node, "states");
  c.input_names = Names(node, "inputs");
  const std::size_t n = c.state_names.size(), m = c.input_names.size();
  c.a = ExpressionMatrix(node.Get("A"), n, n, "states x states");
  c.b = ExpressionMatrix(node.Get("B"), n, m, "states x inputs");
  if (node.Has("C") != node.Has("outputs")) throw node.Error("give 'outputs' and 'C' together (without both, the outputs are the states)");
  if (node.Has("C")) {
    c.output_names = Names(node, "outputs");
    c.c = ExpressionMatrix(node.Get("C"), c.output_names.size(), n, "outputs x states");
  }
  if (auto d = node.Find("D")) c.d = ExpressionMatrix(*d, c.c.empty() ? n : c.output_names.size(), m, "outputs x inputs");
  node.Finish();
  return c;
}

models::ModelPtr ParseExpressionModel(const YamlView& node) {
  const models::ExpressionModelConfig config = ParseExpressionModelConfig(node);
  try {
    return std::make_shared<models::ExpressionModel>(config);
  } catch (const std::invalid_argument& e) {
    // The model names the entry as "A[i][j] = '...'" (0-based): report it at that YAML node.
    static const std::regex kEntry(R"(([ABCD])\[(\d+)\]\[(\d+)\] = ')");
    std::smatch m;
    const std::string msg = e.what();
    if (std::regex_search(msg, m, kEntry)) {
      const YamlView mat = node.Get(m[1].str());
      const auto i = std::stoul(m[2].str()), j = std::stoul(m[3].str());
      if (i < mat.Size() && j < mat.At(i).Size()) throw mat.At(i).At(j).Error(msg);
    }
    throw node.Error(msg);
  }
}

models::TabulatedModelConfig ParseTabulatedModelConfig(const YamlView& node) {
  if (!node.IsMap()) throw node.Error("expected a map with keys name, schedule_parameter, states, inputs, points");
  KnownKeys(node, {"name", "description", "schedule_parameter", "schedule_unit", "states", "inputs", "outputs", "points"});
  models::TabulatedModelConfig c;
  c.name = ModelName(node, c.name);
  c.description = node.String("description", "");
  c.schedule_parameter = node.String("schedule_parameter");
  if (!IsIdentifier(c.schedule_parameter)) throw node.Get("schedule_parameter").Error("'" + c.schedule_parameter + "' is not an identifier ([A-Za-z_][A-Za-z0-9_]*)");
  c.schedule_unit = node.String("schedule_unit", "-");
  c.state_names = Names(node, "states");
  c.input_names = Names(node, "inputs");
  const bool has_outputs = node.Has("outputs");
  if (has_outputs) c.output_names = Names(node, "outputs");
  const std::size_t n = c.state_names.size(), m = c.input_names.size();
  const std::size_t p = has_outputs ? c.output_names.size() : n;
  const YamlView points = node.Get("points");
  if (!points.IsSequence() || points.Size() == 0) throw points.Error("expected a non-empty list of operating points");
  std::set<std::string> names;
  for (std::size_t k = 0; k < points.Size(); ++k) {
    const YamlView e = points.At(k);
    if (!e.IsMap()) throw e.Error("expected an operating point {name, schedule, A, B}");
    KnownKeys(e, {"name", "schedule", "A", "B", "C", "D"});
    models::TabulatedPoint pt;
    pt.name = e.String("name");
    if (!IsName(pt.name)) throw e.Get("name").Error("a point name is 1-64 characters of [A-Za-z0-9_-]");
    if (!names.insert(pt.name).second) throw e.Get("name").Error("point '" + pt.name + "' defined twice");
    pt.schedule = e.Double("schedule");
    if (k > 0 && !(pt.schedule > c.points.back().schedule)) throw e.Get("schedule").Error("schedule values must be strictly increasing along the list");
    pt.a = NumberMatrix(e.Get("A"), n, n, "states x states");
    pt.b = NumberMatrix(e.Get("B"), n, m, "states x inputs");
    if (e.Has("C") != has_outputs) throw e.Error(has_outputs ? "the model has 'outputs': every point needs its 'C'" : "'C' needs the model's 'outputs' list");
    if (has_outputs) pt.c = NumberMatrix(e.Get("C"), p, n, "outputs x states");
    if (auto d = e.Find("D")) pt.d = NumberMatrix(*d, p, m, "outputs x inputs");
    e.Finish();
    c.points.push_back(pt);
  }
  node.Finish();
  return c;
}

models::ModelPtr ParseTabulatedModel(const YamlView& node) {
  const models::TabulatedModelConfig config = ParseTabulatedModelConfig(node);
  return RethrowAt(node, [&] { return models::ModelPtr(std::make_shared<models::TabulatedModel>(config)); });
}

models::StaticFeedbackConfig ParseStaticFeedbackConfig(const YamlView& node) {
  if (!node.IsMap()) throw node.Error("expected a map with keys name, measured_outputs, controlled_inputs, gain");
  KnownKeys(node, {"name", "description", "measured_outputs", "controlled_inputs", "gain", "rate_output", "output_min", "output_max"});
  models::StaticFeedbackConfig c;
  c.name = node.String("name", c.name);
  if (!IsName(c.name)) throw node.Get("name").Error("a law name is 1-64 characters of [A-Za-z0-9_-]");
  c.description = node.String("description", "");
  c.measured_outputs = Names(node, "measured_outputs");
  c.controlled_inputs = Names(node, "controlled_inputs");
  c.gain = NumberMatrix(node.Get("gain"), c.controlled_inputs.size(), c.measured_outputs.size(),
                        "controlled_inputs x measured_outputs: " + Join(c.controlled_inputs) + " x " + Join(c.measured_outputs));
  c.rate_output = node.String("rate_output", c.rate_output);
  c.output_min = Limits(node, "output_min");
  c.output_max = Limits(node, "output_max");
  node.Finish();
  RethrowAt(node, [&] { models::ValidateStaticFeedbackConfig(c); return 0; });
  return c;
}

models::PiRateScasConfig ParsePiRateConfig(const YamlView& node) {
  if (!node.IsMap()) throw node.Error("expected a map with keys name, effectors, gains, ...");
  KnownKeys(node, {"name", "description", "attitude_output", "rate_output", "command_input", "effectors", "schedule_parameter",
                   "breakpoints", "gains", "flag_parameter", "flag_gains", "output_min", "output_max", "integrator_limit"});
  models::PiRateScasConfig c;
  c.name = node.String("name", c.name);
  if (!IsName(c.name)) throw node.Get("name").Error("a law name is 1-64 characters of [A-Za-z0-9_-]");
  c.description = node.String("description", "");
  c.attitude_output = node.String("attitude_output", c.attitude_output);
  c.rate_output = node.String("rate_output", c.rate_output);
  c.command_input = node.String("command_input", c.command_input);
  c.effectors = Names(node, "effectors");
  if (c.effectors.size() > static_cast<std::size_t>(models::kMaxEffectors))
    throw node.Get("effectors").Error("at most " + std::to_string(models::kMaxEffectors) + " effectors");
  c.schedule_parameter = node.String("schedule_parameter", "");
  const YamlView gains = node.Get("gains");
  if (!gains.IsSequence() || gains.Size() == 0) throw gains.Error("expected a non-empty list of gain sets {k_p, k_i, k_rate}");
  for (std::size_t i = 0; i < gains.Size(); ++i) c.gains.push_back(ParseGains(gains.At(i), c.effectors.size()));
  if (c.schedule_parameter.empty()) {
    if (node.Has("breakpoints")) throw node.Get("breakpoints").Error("breakpoints need a schedule_parameter");
    if (c.gains.size() != 1) throw gains.Error("without a schedule_parameter the law has exactly one gain set");
  } else {
    const YamlView bp = node.Get("breakpoints");
    c.breakpoints = bp.AsDoubles();
    if (c.breakpoints.size() != c.gains.size()) throw bp.Error("expected one breakpoint per gain set (" + std::to_string(c.gains.size()) + ")");
    for (std::size_t i = 1; i < c.breakpoints.size(); ++i)
      if (!(c.breakpoints[i] > c.breakpoints[i - 1])) throw bp.At(i).Error("breakpoints must be strictly increasing");
  }
  c.flag_parameter = node.String("flag_parameter", "");
  if (auto fg = node.Find("flag_gains")) {
    if (c.flag_parameter.empty()) throw fg->Error("flag_gains need a flag_parameter");
    c.flag_gains = ParseGains(*fg, c.effectors.size());
  }
  c.output_min = Limits(node, "output_min");
  c.output_max = Limits(node, "output_max");
  c.integrator_limit = node.Double("integrator_limit", c.integrator_limit);
  if (node.Has("integrator_limit") && !(c.integrator_limit > 0)) throw node.Get("integrator_limit").Error("expected integrator_limit > 0");
  node.Finish();
  RethrowAt(node, [&] { models::ValidatePiRateConfig(c); return 0; });
  return c;
}

}  // namespace clearance
