// Golden-data regression: closed-loop poles of the reference models per operating point and gain
// set, against tests/unit/models/golden/{qtw,mh1000}.json. Tolerance (stated in each file):
// |p - p_golden| <= abs_tol + rel_tol |p_golden| for every pole, poles sorted by (Re, Im).
// Regenerate (after a deliberate change only): CLEARRIG_UPDATE_GOLDEN=1 test_models --gtest_filter=Golden*
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "clearance/models/mh1000_model.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/qtw_model.h"
#include "tests/unit/models/test_util.h"

namespace clearance::models {
namespace {

using nlohmann::json;

constexpr double kAbsTol = 1e-8;
constexpr double kRelTol = 1e-8;

struct Case {
  std::string id;
  Eigen::MatrixXd a;
};

std::vector<std::complex<double>> SortedPoles(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd p = testing::Poles(a);
  std::vector<std::complex<double>> v(p.data(), p.data() + p.size());
  std::sort(v.begin(), v.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}

std::string GoldenPath(const std::string& file) {
  const char* src = std::getenv("CLEARRIG_SOURCE_DIR");
  return std::string(src ? src : ".") + "/tests/unit/models/golden/" + file;
}

void CheckGolden(const std::string& file, const std::string& description, const std::vector<Case>& cases) {
  if (std::getenv("CLEARRIG_UPDATE_GOLDEN")) {
    json out;
    out["description"] = description;
    out["tolerance"] = {{"abs", kAbsTol}, {"rel", kRelTol},
                        {"rule", "|p - p_golden| <= abs + rel * |p_golden|, poles sorted by (re, im)"}};
    for (const auto& c : cases) {
      json poles = json::array();
      for (const auto& p : SortedPoles(c.a)) poles.push_back({p.real(), p.imag()});
      out["cases"][c.id] = poles;
    }
    std::ofstream(GoldenPath(file)) << out.dump(1) << "\n";
    GTEST_SKIP() << "golden file rewritten: " << GoldenPath(file);
  }
  std::ifstream in(GoldenPath(file));
  ASSERT_TRUE(in.good()) << "missing golden file " << GoldenPath(file);
  const json golden = json::parse(in);
  const double abs_tol = golden.at("tolerance").at("abs").get<double>();
  const double rel_tol = golden.at("tolerance").at("rel").get<double>();
  ASSERT_EQ(golden.at("cases").size(), cases.size()) << "case list changed; regenerate deliberately";
  for (const auto& c : cases) {
    ASSERT_TRUE(golden.at("cases").contains(c.id)) << "no golden case " << c.id;
    const json& g = golden.at("cases").at(c.id);
    const auto poles = SortedPoles(c.a);
    ASSERT_EQ(g.size(), poles.size()) << c.id;
    std::ostringstream diff;
    bool ok = true;
    for (std::size_t i = 0; i < poles.size(); ++i) {
      const std::complex<double> ref(g[i][0].get<double>(), g[i][1].get<double>());
      const double err = std::abs(poles[i] - ref);
      const bool pass = err <= abs_tol + rel_tol * std::abs(ref);
      ok = ok && pass;
      char line[200];
      std::snprintf(line, sizeof line, "  %s pole %zu: golden %+.12e %+.12ei  now %+.12e %+.12ei  |diff| %.3e\n",
                    pass ? "  " : "!!", i, ref.real(), ref.imag(), poles[i].real(), poles[i].imag(), err);
      diff << line;
    }
    EXPECT_TRUE(ok) << file << " case " << c.id << " differs:\n" << diff.str();
  }
}

TEST(Golden, QtwClosedLoopPoles) {
  auto model = MakeBuiltinModel("qtw");
  std::vector<Case> cases;
  for (const auto& point : model->OperatingPointNames()) {
    cases.push_back({"open_loop/" + point, model->Linearize(model->OperatingPoint(point)).a});
  }
  for (const std::string law : {"baseline", "A", "B", "C"}) {
    auto scas = MakeBuiltinScas("qtw", law);
    for (const auto& point : model->OperatingPointNames()) {
      cases.push_back({law + "/" + point, Close(*model, *scas, model->OperatingPoint(point)).system.a});
    }
  }
  CheckGolden("qtw.json", "QTW open-loop and closed-loop poles (8 states: plant + integrator) per operating point and gain schedule", cases);
}

TEST(Golden, Mh1000ClosedLoopPoles) {
  auto model = MakeBuiltinModel("mh1000");
  std::vector<std::pair<std::string, ParamVector>> points = {{"nominal", model->Nominal()}};
  // Critical vertices of seed 000 (flight speed x mass at their Table 2 bounds).
  const auto& infos = model->parameters();
  for (int iv = 0; iv < 2; ++iv) {
    for (int im = 0; im < 2; ++im) {
      ParamVector p = model->Nominal();
      p[Mh1000Model::kV] = iv ? infos[Mh1000Model::kV].hi : infos[Mh1000Model::kV].lo;
      p[Mh1000Model::kMass] = im ? infos[Mh1000Model::kMass].hi : infos[Mh1000Model::kMass].lo;
      points.push_back({std::string("V_") + (iv ? "hi" : "lo") + "_m_" + (im ? "hi" : "lo"), p});
    }
  }
  std::vector<Case> cases;
  for (const auto& [name, p] : points) cases.push_back({"open_loop/" + name, model->Linearize(p).a});
  for (const std::string law : {"K1", "K2", "K3", "K4", "K5", "KPP"}) {
    auto scas = MakeBuiltinScas("mh1000", law);
    for (const auto& [name, p] : points) cases.push_back({law + "/" + name, Close(*model, *scas, p).system.a});
  }
  CheckGolden("mh1000.json", "MH1000 open-loop and closed-loop (u = -K x) poles at nominal and the speed x mass vertices", cases);
}

}  // namespace
}  // namespace clearance::models
