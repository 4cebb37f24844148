#include "clearance/campaign/campaign.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "clearance/campaign/campaign_hash.h"
#include "clearance/criteria/library.h"
#include "clearance/campaign/user_model_parse.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/pi_rate_scas.h"
#include "clearance/models/static_feedback_scas.h"

namespace clearance {
namespace {

const std::vector<std::string> kTopKeys = {"campaign", "description", "seed", "confidence", "model",
                                           "scas", "parameters", "criteria", "stages", "rig", "channels"};
const std::vector<std::string> kMethods = {"nominal", "grid", "probabilistic", "polynomial", "mu", "hil"};

bool ValidName(const std::string& s) {
  return !s.empty() && s.size() <= 64 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

results::Distribution FromModel(const models::ParameterInfo& p) {
  switch (p.distribution) {
    case models::Distribution::kGaussian: return results::Distribution::Gaussian(p.mean, p.sigma);
    case models::Distribution::kFixed: return results::Distribution::Fixed(p.nominal);
    case models::Distribution::kUniform: break;
  }
  return results::Distribution::Uniform(p.lo, p.hi, p.nominal);
}


// The model's default or named built-in law, or a user law (`static_feedback` / `pi_rate`).
void ParseScas(const YamlView& root, bool builtin_model, CampaignSpec* c) {
  std::optional<YamlView> s = root.Find("scas");
  if (s && s->IsMap()) {
    const int kinds = (s->Has("builtin") ? 1 : 0) + (s->Has("static_feedback") ? 1 : 0) + (s->Has("pi_rate") ? 1 : 0);
    s->Finish();  // a misspelt key gets its suggestion first
    if (kinds != 1) throw s->Error("give exactly one of 'builtin', 'static_feedback' or 'pi_rate'");
  }
  if (s && s->IsMap() && !s->Has("builtin")) {
    if (s->Has("static_feedback")) {
      const models::StaticFeedbackConfig k = ParseStaticFeedbackConfig(s->Get("static_feedback"));
      c->scas_name = k.name;
      c->scas = std::make_shared<models::StaticFeedbackScas>(k);
    } else {
      const models::PiRateScasConfig k = ParsePiRateConfig(s->Get("pi_rate"));
      c->scas_name = k.name;
      c->scas = std::make_shared<models::PiRateScas>(k);
    }
    s->Finish();
    return;
  }
  if (!builtin_model) {
    const std::string msg = "a user model needs a user law: scas: {static_feedback: {...}} or scas: {pi_rate: {...}}";
    throw s ? s->Error(msg) : root.Get("model").Error(msg);
  }
  std::string scas;
  std::vector<std::string> laws;
  for (const auto& info : models::BuiltinModels()) {
    if (info.name != c->model_name) continue;
    scas = info.default_scas;
    laws = info.scas;
  }
  if (s) {
    if (s->IsScalar()) {
      scas = s->AsString();
    } else {
      scas = s->String("builtin");
      s->Finish();
    }
    if (std::find(laws.begin(), laws.end(), scas) == laws.end()) (s->IsScalar() ? *s : s->Get("builtin")).AsEnum(laws);
  }
  c->scas_name = scas;
  c->scas = models::MakeBuiltinScas(c->model_name, scas);
}

// `model:` a built-in name, {builtin: NAME}, {expression: {...}} or {tabulated: {...}}, with an
// optional operating `point` and `fixed` parameter values.
void ParseModel(const YamlView& root, CampaignSpec* c) {
  const YamlView m = root.Get("model");
  bool builtin = true;
  if (m.IsScalar()) {
    c->model_name = m.AsString();
  } else if (!m.IsMap()) {
    throw m.Error("expected a model: a built-in name, {builtin: NAME}, {expression: {...}} or {tabulated: {...}}");
  } else {
    const int kinds = (m.Has("builtin") ? 1 : 0) + (m.Has("expression") ? 1 : 0) + (m.Has("tabulated") ? 1 : 0);
    if (kinds != 1) {
      m.Has("point");
      m.Has("fixed");
      m.Finish();  // an unknown key (e.g. a misspelt 'builtin') is the likelier mistake
      throw m.Error("give exactly one of 'builtin', 'expression' or 'tabulated'");
    }
    if (m.Has("expression")) {
      builtin = false;
      c->model = ParseExpressionModel(m.Get("expression"));
    } else if (m.Has("tabulated")) {
      builtin = false;
      c->model = ParseTabulatedModel(m.Get("tabulated"));
    } else {
      c->model_name = m.String("builtin");
    }
  }
  if (builtin) {
    std::vector<std::string> names;
    for (const auto& info : models::BuiltinModels()) names.push_back(info.name);
    if (std::find(names.begin(), names.end(), c->model_name) == names.end()) {
      const YamlView at = m.IsScalar() ? m : m.Get("builtin");
      at.AsEnum(names);  // throws with the list and a suggestion
    }
    c->model = models::MakeBuiltinModel(c->model_name);
  } else {
    c->model_name = c->model->name();
  }
  c->builtin_model = builtin;
  c->base = c->model->Nominal();
  if (!m.IsScalar()) {
    if (auto point = m.Find("point")) {
      const std::string p = point->AsString();
      const auto points = c->model->OperatingPointNames();
      if (points.empty()) throw point->Error("model '" + c->model_name + "' has no named operating points");
      if (std::find(points.begin(), points.end(), p) == points.end()) point->AsEnum(points);
      c->base = c->model->OperatingPoint(p);
    }
    if (auto fixed = m.Find("fixed")) {
      for (const std::string& key : fixed->Keys()) {
        const YamlView v = fixed->Get(key);
        const int idx = RethrowAt(v, [&] { return c->model->ParameterIndex(key); });
        c->base(idx) = v.AsDouble();
      }
    }
    m.Finish();
  }
  ParseScas(root, builtin, c);
}

void ParseParameters(const YamlView& root, CampaignSpec* c) {
  const auto& infos = c->model->parameters();
  std::vector<results::UncertainParameter> params;
  auto add_default = [&](int idx) {
    const auto& info = infos[static_cast<std::size_t>(idx)];
    results::Distribution d = FromModel(info);
    if (d.kind == results::Distribution::Kind::kFixed) return;
    // A named operating point or a fixed value moves the nominal (when it stays in the box).
    const double base = c->base(idx);
    if (d.kind == results::Distribution::Kind::kUniform && base >= d.lo && base <= d.hi) d.nominal = base;
    params.push_back({info.name, d});
    c->model_index.push_back(idx);
    c->units.push_back(info.unit);
  };
  auto p = root.Find("parameters");
  if (!p || (p->IsScalar() && p->AsString() == "all")) {
    for (int i = 0; i < static_cast<int>(infos.size()); ++i) add_default(i);
  } else {
    std::set<std::string> seen;
    for (std::size_t i = 0; i < p->Size(); ++i) {
      const YamlView e = p->At(i);
      const std::string name = e.IsScalar() ? e.AsString() : e.String("name");
      const int idx = RethrowAt(e, [&] { return c->model->ParameterIndex(name); });
      if (!seen.insert(name).second) throw e.Error("parameter '" + name + "' listed twice");
      const auto& info = infos[static_cast<std::size_t>(idx)];
      results::Distribution d = FromModel(info);
      if (!e.IsScalar()) {
        const double nominal = e.Double("nominal", c->base(idx));
        std::string kind = e.Has("distribution") ? e.Get("distribution").AsEnum({"uniform", "gaussian", "truncated_gaussian"})
                                                 : (info.distribution == models::Distribution::kGaussian ? "gaussian" : "uniform");
        if (kind == "uniform") {
          double lo = info.lo, hi = info.hi;
          if (e.Has("range")) std::tie(lo, hi) = e.Range("range");
          if (lo == hi) throw e.Error("parameter '" + name + "' has an empty range; give 'range: [lo, hi]'");
          if (nominal < lo || nominal > hi) throw e.Get(e.Has("nominal") ? "nominal" : "name").Error("nominal " + std::to_string(nominal) + " lies outside the range");
          d = results::Distribution::Uniform(lo, hi, nominal);
        } else if (kind == "gaussian") {
          const double mean = e.Double("mean", info.distribution == models::Distribution::kGaussian ? info.mean : nominal);
          const double sigma = e.Double("sigma", info.sigma);
          if (!(sigma > 0)) throw e.Error("a gaussian parameter needs sigma > 0");
          d = results::Distribution::Gaussian(mean, sigma);
        } else {
          const double mean = e.Double("mean", info.distribution == models::Distribution::kGaussian ? info.mean : nominal);
          const double sigma = e.Double("sigma", info.sigma);
          if (!(sigma > 0)) throw e.Error("a truncated_gaussian parameter needs sigma > 0");
          const auto r = e.Range("range");
          d = results::Distribution::TruncatedGaussian(mean, sigma, r.first, r.second);
        }
        e.Finish();
      } else if (d.kind == results::Distribution::Kind::kFixed) {
        throw e.Error("parameter '" + name + "' is fixed in the model; give it a 'range'");
      }
      RethrowAt(e, [&] { d.Validate(name); return 0; });
      // The box must stay inside the model's validity limits.
      if (d.BoxLo() < info.valid_min || d.BoxHi() > info.valid_max)
        throw e.Error("parameter '" + name + "' box [" + std::to_string(d.BoxLo()) + ", " + std::to_string(d.BoxHi()) +
                      "] leaves the model's valid range [" + std::to_string(info.valid_min) + ", " + std::to_string(info.valid_max) + "]");
      params.push_back({name, d});
      c->model_index.push_back(idx);
      c->units.push_back(info.unit);
      c->base(idx) = d.nominal;
    }
  }
  if (params.empty()) throw root.Error("the campaign has no uncertain parameters");
  c->space = results::ParameterSpace(params);
}

}  // namespace

Eigen::VectorXd CampaignSpec::ToModel(const Eigen::VectorXd& u) const {
  Eigen::VectorXd p = base;
  for (std::size_t i = 0; i < model_index.size(); ++i) p(model_index[i]) = u(static_cast<Eigen::Index>(i));
  return p;
}

std::vector<std::string> CampaignSpec::ParameterNames() const {
  std::vector<std::string> out;
  for (const auto& p : space.parameters()) out.push_back(p.name);
  return out;
}

std::vector<std::string> CampaignSpec::CriterionNames() const {
  std::vector<std::string> out;
  for (const auto& c : criteria) out.push_back(c->name());
  return out;
}

std::vector<CriterionPtr> CampaignSpec::ModelCriteria() const {
  std::vector<CriterionPtr> out;
  for (const auto& c : criteria)
    if (!c->manoeuvre_only()) out.push_back(c);
  return out;
}

std::vector<std::string> CampaignSpec::ModelCriterionNames() const {
  std::vector<std::string> out;
  for (const auto& c : ModelCriteria()) out.push_back(c->name());
  return out;
}

int CampaignSpec::CriterionIndex(const std::string& criterion) const {
  for (std::size_t i = 0; i < criteria.size(); ++i)
    if (criteria[i]->name() == criterion) return static_cast<int>(i);
  throw std::out_of_range("no criterion named '" + criterion + "'");
}

CampaignSpec ParseCampaign(const std::string& text, const std::string& file) {
  const YamlView root = YamlView::Parse(text, file);
  if (!root.IsMap()) throw root.Error("a campaign file is a YAML map with keys: campaign, model, parameters, criteria, stages");
  CampaignSpec c;
  c.file = file;
  c.text = text;
  c.hash = HashCampaignText(text);
  c.name = root.String("campaign");
  if (!ValidName(c.name)) throw root.Get("campaign").Error("a campaign name is 1-64 characters of [A-Za-z0-9_-]");
  c.description = root.String("description", "");
  c.seed = static_cast<std::uint64_t>(root.Int("seed", 1, 0, (1ll << 53)));
  c.confidence = root.Double("confidence", 0.95);
  if (!(c.confidence > 0.5 && c.confidence < 1.0)) throw root.Get("confidence").Error("expected 0.5 < confidence < 1");
  ParseModel(root, &c);
  ParseParameters(root, &c);

  // Channels used by time-domain and sensitivity criteria; defaults from the closed loop.
  // A law that does not fit the plant (a missing channel or schedule parameter) fails here.
  const models::ClosedLoop probe = RethrowAt(c.builtin_model ? root.Get("model") : root.Get("scas"), [&] { return models::Close(*c.model, *c.scas, c.base); });
  const auto& in = probe.system.input_names;
  const auto& out = probe.system.output_names;
  c.command_input = in.empty() ? "" : in.front();
  c.response_output = std::find(out.begin(), out.end(), "theta") != out.end() ? "theta" : (out.empty() ? "" : out.front());
  c.error_output = std::find(out.begin(), out.end(), "e_theta") != out.end() ? "e_theta" : "";
  if (auto ch = root.Find("channels")) {
    c.command_input = ch->String("command", c.command_input);
    c.response_output = ch->String("response", c.response_output);
    c.error_output = ch->String("error", c.error_output);
    ch->Finish();
    if (std::find(in.begin(), in.end(), c.command_input) == in.end()) ch->Get("command").AsEnum(in);
    if (std::find(out.begin(), out.end(), c.response_output) == out.end()) ch->Get("response").AsEnum(out);
    if (!c.error_output.empty() && std::find(out.begin(), out.end(), c.error_output) == out.end()) ch->Get("error").AsEnum(out);
  }

  const YamlView crit = root.Get("criteria");
  if (!crit.IsSequence() || crit.Size() == 0) throw crit.Error("expected a non-empty list of criteria");
  std::set<std::string> crit_names;
  for (std::size_t i = 0; i < crit.Size(); ++i) {
    CriterionPtr cr = ParseCriterion(crit.At(i));
    if (!crit_names.insert(cr->name()).second) throw crit.At(i).Get("name").Error("criterion '" + cr->name() + "' defined twice");
    c.criteria.push_back(cr);
  }

  const YamlView stages = root.Get("stages");
  if (!stages.IsSequence() || stages.Size() == 0) throw stages.Error("expected a non-empty list of stages");
  std::set<std::string> stage_names;
  for (std::size_t i = 0; i < stages.Size(); ++i) {
    const YamlView s = stages.At(i);
    if (!s.IsMap()) throw s.Error("expected a stage map with 'name' and 'method'");
    StageSpec st{s.String("name"), MethodKind::kNominal, s};
    if (!ValidName(st.name)) throw s.Get("name").Error("a stage name is 1-64 characters of [A-Za-z0-9_-]");
    if (!stage_names.insert(st.name).second) throw s.Get("name").Error("stage '" + st.name + "' defined twice");
    st.kind = *ParseMethodKind(s.Get("method").AsEnum(kMethods));
    c.stages.push_back(st);
  }
  const std::optional<YamlView> rig = root.Find("rig");
  root.Finish();
  if (rig) c.rig = ParseRigSection(*rig);  // after the root's keys: a top-level typo is reported first, as before
  return c;
}

CampaignSpec LoadCampaign(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, 0, "", "cannot read the campaign file");
  // A campaign is a page of text (the largest example, tabulated models included, is 3 kB); a
  // bigger file is refused before it is read, in bounded time and memory.
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxCampaignBytes)
    throw InputError(path, 0, 0, "", "the campaign file is " + std::to_string(size / (1024 * 1024)) + " MiB; the limit is " +
                                         std::to_string(kMaxCampaignBytes / (1024 * 1024)) + " MiB");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseCampaign(ss.str(), path);
}

}  // namespace clearance
