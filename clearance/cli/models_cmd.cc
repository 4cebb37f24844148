// `clearance models` and `clearance model show`: the built-in models and their analysis at a point.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "clearance/cli/command.h"
#include "clearance/cli/model_report.h"
#include "clearance/models/model_registry.h"

namespace clearance::cli {
namespace {

struct ShowArgs {
  std::string model;
  std::string point;
  std::vector<std::string> params;
  std::string scas;
  std::string weights;
  bool json = false;
};

std::string Num(double v, int prec = 4) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : (v < 0 ? "-inf" : "n/a");
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

void PrintPoles(const nlohmann::json& poles) {
  for (const auto& p : poles) {
    std::cout << "    " << std::setw(11) << Num(p["re"].get<double>(), 6) << (p["im"].get<double>() < 0 ? " - " : " + ")
              << std::setw(10) << Num(std::abs(p["im"].get<double>()), 6) << "j   wn " << std::setw(8)
              << Num(p["wn"].get<double>()) << " rad/s  zeta " << std::setw(7) << Num(p["zeta"].get<double>())
              << "  " << p["mode"].get<std::string>() << "\n";
  }
}

int Show(const ShowArgs& a) {
  ModelQuery q{a.model, a.point, {}, a.scas, a.weights};
  for (const std::string& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param: expected NAME=VALUE, got '" + kv + "'");
    std::size_t pos = 0;
    double v = 0;
    const std::string value = kv.substr(eq + 1);
    try {
      v = std::stod(value, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos != value.size() || value.empty() || !std::isfinite(v))
      throw std::invalid_argument("--param " + kv.substr(0, eq) + ": expected a finite number, got '" + value + "'");
    q.params[kv.substr(0, eq)] = v;
  }
  const nlohmann::json r = ModelReport(q);
  if (a.json) {
    std::cout << r.dump(2) << std::endl;
    return kExitOk;
  }
  std::cout << "model " << r["model"].get<std::string>() << ", law " << r["scas"].get<std::string>() << "\n";
  std::cout << "  parameters:";
  for (const auto& [k, v] : r["parameters"].items()) std::cout << " " << k << "=" << Num(v.get<double>(), 6);
  std::cout << "\n  open-loop poles:\n";
  PrintPoles(r["open_loop"]["poles"]);
  std::cout << "  closed-loop poles (" << (r["closed_loop"]["stable"].get<bool>() ? "stable" : "UNSTABLE") << "):\n";
  PrintPoles(r["closed_loop"]["poles"]);
  const auto& m = r["margins"];
  if (!m.is_null()) {
    std::cout << "  margins at " << m["loop_signal"].get<std::string>() << ": GM " << Num(m["gain_margin_db"].is_null() ? INFINITY : m["gain_margin_db"].get<double>())
              << " dB at " << Num(m["phase_crossover_rad_s"].is_null() ? NAN : m["phase_crossover_rad_s"].get<double>()) << " rad/s, PM "
              << Num(m["phase_margin_deg"].is_null() ? INFINITY : m["phase_margin_deg"].get<double>()) << " deg at "
              << Num(m["gain_crossover_rad_s"].is_null() ? NAN : m["gain_crossover_rad_s"].get<double>()) << " rad/s\n";
  }
  const auto& b = r["bandwidth"];
  if (!b.is_null()) {
    auto g = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    std::cout << "  MIL-HDBK-1797 attitude bandwidth " << Num(g(b["bandwidth_rad_s"])) << " rad/s, phase delay "
              << Num(g(b["phase_delay_s"])) << " s\n";
  }
  if (r.contains("nominal_performance")) {
    std::cout << "  nominal performance ||W_S S_theta||_inf (" << a.weights << ") = "
              << Num(r["nominal_performance"]["value"].get<double>(), 6) << " at "
              << Num(r["nominal_performance"]["peak_rad_s"].get<double>()) << " rad/s\n";
  }
  if (r.contains("robustness") && r["robustness"].is_object()) {
    const auto& rb = r["robustness"];
    auto g = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    std::cout << "  robustness (seed 002): J_RS " << Num(g(rb["j_rs"]), 4) << " at " << Num(g(rb["j_rs_peak_rad_s"]))
              << " rad/s, J_NP " << Num(g(rb["j_np"]), 4) << " at " << Num(g(rb["j_np_peak_rad_s"]))
              << " rad/s, J_RP " << Num(g(rb["j_rp"]), 4) << " (lower bound " << Num(g(rb["j_rp_lower"]), 4) << ") at "
              << Num(g(rb["j_rp_peak_rad_s"])) << " rad/s\n"
              << "    with the exact l(w): J_RS " << Num(g(rb["j_rs_exact_l"]), 4) << ", J_RP " << Num(g(rb["j_rp_exact_l"]), 4)
              << "; J_RP certified over the sweep <= " << Num(g(rb["j_rp_certified"]), 4) << "\n";
  }
  return kExitOk;
}

}  // namespace

void RegisterModelCommands(CLI::App& app) {
  AddCommand(app, "models", "List the built-in aircraft models, their laws and weight sets", [](CLI::App* cmd) {
    auto json = std::make_shared<bool>(false);
    cmd->add_flag("--json", *json, "Machine-readable output");
    return [json] {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& m : models::BuiltinModels()) {
        const auto model = models::MakeBuiltinModel(m.name);
        nlohmann::json j{{"name", m.name}, {"description", m.description}, {"scas", m.scas},
                         {"default_scas", m.default_scas}, {"weights", m.weights},
                         {"operating_points", model->OperatingPointNames()}};
        for (const auto& p : model->parameters())
          j["parameters"].push_back({{"name", p.name}, {"unit", p.unit}, {"nominal", p.nominal}, {"lo", p.lo},
                                     {"hi", p.hi}, {"distribution", models::DistributionName(p.distribution)}});
        out.push_back(j);
      }
      if (*json) {
        std::cout << out.dump(2) << std::endl;
        return kExitOk;
      }
      for (const auto& j : out) {
        std::cout << j["name"].get<std::string>() << "  " << j["description"].get<std::string>() << "\n";
        std::cout << "  laws:";
        for (const auto& s : j["scas"]) std::cout << " " << s.get<std::string>();
        std::cout << " (default " << j["default_scas"].get<std::string>() << ")\n";
        if (!j["weights"].empty()) {
          std::cout << "  weights:";
          for (const auto& s : j["weights"]) std::cout << " " << s.get<std::string>();
          std::cout << "\n";
        }
        if (!j["operating_points"].empty()) {
          std::cout << "  operating points:";
          for (const auto& s : j["operating_points"]) std::cout << " " << s.get<std::string>();
          std::cout << "\n";
        }
        std::cout << "  parameters:\n";
        for (const auto& p : j["parameters"])
          std::cout << "    " << std::left << std::setw(16) << p["name"].get<std::string>() << std::right << " nominal "
                    << std::setw(10) << Num(p["nominal"].get<double>(), 6) << "  [" << Num(p["lo"].get<double>(), 6) << ", "
                    << Num(p["hi"].get<double>(), 6) << "] " << p["unit"].get<std::string>() << " ("
                    << p["distribution"].get<std::string>() << ")\n";
      }
      return kExitOk;
    };
  });
  CLI::App* model = app.add_subcommand("model", "Inspect one model");
  model->require_subcommand(1);
  AddCommand(*model, "show", "Open- and closed-loop poles, margins, bandwidth and nominal performance at a point",
             [](CLI::App* cmd) {
               auto a = std::make_shared<ShowArgs>();
               cmd->add_option("model", a->model, "Built-in model name (see `clearance models`)")->required();
               cmd->add_option("--point", a->point, "Named operating point (QTW: 90..0, CLEAN)");
               cmd->add_option("--param", a->params, "Parameter value NAME=VALUE (repeatable)");
               cmd->add_option("--scas", a->scas, "Control law (default: the model's default law)");
               cmd->add_option("--weights", a->weights, "Performance weight set (QTW: WP0, WP1)");
               cmd->add_flag("--json", a->json, "Machine-readable output (docs/cli.md)");
               return [a] { return Show(*a); };
             });
}

}  // namespace clearance::cli
