// The nominal QTW closed loop N of the mu workflow against the closed loop of clearance/models
// (models::Close with the built-in PI + rate SCAS), at every design point, schedule and weight set.
#include <complex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clearance/lti/freq_response.h"
#include "clearance/models/model_registry.h"
#include "clearance/models/scas.h"
#include "clearance/mu/model_studies.h"

namespace clearance::mu {
namespace {

using cd = std::complex<double>;

std::vector<cd> Poles(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  return {e.data(), e.data() + e.size()};
}

// Every expected pole matched to a distinct computed pole within tol * max(1, |p|); sizes equal.
::testing::AssertionResult SamePoles(std::vector<cd> got, const std::vector<cd>& want, double tol) {
  if (got.size() != want.size())
    return ::testing::AssertionFailure() << got.size() << " poles, expected " << want.size();
  for (cd p : want) {
    size_t best = got.size();
    for (size_t i = 0; i < got.size(); ++i)
      if (best == got.size() || std::abs(got[i] - p) < std::abs(got[best] - p)) best = i;
    if (std::abs(got[best] - p) > tol * std::max(1.0, std::abs(p)))
      return ::testing::AssertionFailure() << "pole " << p << " not found (nearest " << got[best] << ")";
    got.erase(got.begin() + static_cast<long>(best));
  }
  return ::testing::AssertionSuccess();
}

const std::vector<std::string> kSchedules = {"baseline", "A", "B", "C"};
const std::vector<std::string> kWeights = {"WP0", "WP1"};
const std::vector<std::string> kPoints = {"70", "50", "30", "15", "0", "CLEAN"};

TEST(QtwLoop, PolesAgreeWithModelsClosedLoop) {
  const auto model = models::MakeBuiltinModel("qtw");
  ZpkWeight wu;  // any stable W_U: its poles must appear unchanged
  wu.gain = 2.0;
  wu.zeros = {0.3, 5.0};
  wu.poles = {1.5, 40.0};
  for (const auto& sched : kSchedules) {
    const auto scas = models::MakeBuiltinScas("qtw", sched);
    for (const auto& w : kWeights) {
      for (const auto& pt : kPoints) {
        const QtwPointInput in = QtwPointInputAt(sched, w, pt);
        const StateSpace n = QtwClosedLoop(in, wu);
        const models::ClosedLoop cl = models::Close(*model, *scas, model->OperatingPoint(pt));
        std::vector<cd> want = Poles(cl.system.a);  // plant + integral of e_theta
        for (double p : wu.poles) want.push_back(-p);
        want.push_back(-in.ws_p);
        EXPECT_TRUE(SamePoles(Poles(n.a), want, 1e-8)) << sched << " " << w << " " << pt;
      }
    }
  }
}

TEST(QtwLoop, SensitivityEqualsModelsClosedLoop) {
  // N22 / W_S is S_theta (theta_cmd -> e_theta); models::Close has the same channel.
  const auto model = models::MakeBuiltinModel("qtw");
  ZpkWeight wu;
  wu.zeros = {1.0};
  wu.poles = {2.0};
  for (const auto& sched : kSchedules) {
    const auto scas = models::MakeBuiltinScas("qtw", sched);
    for (const auto& pt : kPoints) {
      const QtwPointInput in = QtwPointInputAt(sched, "WP0", pt);
      const FrequencyResponder fn(QtwClosedLoop(in, wu));
      const models::ClosedLoop cl = models::Close(*model, *scas, model->OperatingPoint(pt));
      const FrequencyResponder fm(cl.system);
      const int out = cl.system.OutputIndex("e_theta"), inp = cl.system.InputIndex("theta_cmd");
      for (double w : {0.01, 0.3, 1.0, 4.0, 30.0}) {
        const cd ws = in.ws_k_hf * cd(in.ws_z, w) / cd(in.ws_p, w);
        const cd s_mu = fn.EvalJw(w)(1, 1) / ws;
        const cd s_models = fm.EvalEntry(cd(0.0, w), out, inp);
        EXPECT_LT(std::abs(s_mu - s_models), 1e-9 * std::max(1.0, std::abs(s_models))) << sched << " " << pt << " " << w;
      }
    }
  }
}

TEST(QtwLoop, NominalStabilityFlagMatchesModels) {
  const auto model = models::MakeBuiltinModel("qtw");
  SweepOptions opt;
  opt.points = 30;  // only the flag is checked here
  for (const auto& sched : kSchedules) {
    const auto scas = models::MakeBuiltinScas("qtw", sched);
    for (const auto& pt : kPoints) {
      const models::ClosedLoop cl = models::Close(*model, *scas, model->OperatingPoint(pt));
      double re = -1e300;
      for (cd p : Poles(cl.system.a)) re = std::max(re, p.real());
      const QtwRobustnessResult r = QtwRobustnessAt(sched, "WP0", pt, opt);
      EXPECT_EQ(r.nominally_stable, re < 0.0) << sched << " " << pt << " max Re " << re;
    }
  }
}

}  // namespace
}  // namespace clearance::mu
