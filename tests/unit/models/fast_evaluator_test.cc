#include <random>

#include <gtest/gtest.h>

#include "clearance/models/fast_evaluator.h"
#include "clearance/models/model_registry.h"
#include "tests/unit/models/test_util.h"

namespace clearance::models {
namespace {

TEST(FastEvaluator, Mh1000MatchesTheGenericPath) {
  auto model = std::make_shared<const Mh1000Model>();
  auto scas = MakeBuiltinScas("mh1000", "K1");
  const Mh1000FastEvaluator eval(model, Mh1000ReferenceData().gains.at("K1"));
  std::mt19937_64 rng(7);
  for (int n = 0; n < 50; ++n) {
    ParamVector p = model->Nominal();
    for (std::size_t k = 0; k < model->parameters().size(); ++k) {
      std::uniform_real_distribution<double> u(model->parameters()[k].lo, model->parameters()[k].hi);
      p[static_cast<Eigen::Index>(k)] = u(rng);
    }
    const ClosedLoop cl = Close(*model, *scas, p);
    EXPECT_LT((eval.ClosedLoopA(p.data()) - cl.system.a).cwiseAbs().maxCoeff(), 1e-12);
    const ModalEvaluation<4> r = eval.Evaluate(p.data());
    const LongitudinalModes ref = ClassifyLongitudinal(testing::Poles(cl.system.a));
    EXPECT_EQ(r.summary.num_unstable, ref.num_unstable);
    EXPECT_EQ(r.summary.classical, ref.classical);
    EXPECT_NEAR(r.summary.wn_sp, ref.wn_sp, 1e-9);
    EXPECT_NEAR(r.summary.zeta_ph, ref.zeta_ph, 1e-9);
  }
}

TEST(FastEvaluator, QtwMatchesTheGenericPath) {
  auto model = std::make_shared<const QtwModel>();
  auto scas = MakeBuiltinScas("qtw", "baseline");
  const QtwFastEvaluator eval(model, QtwScasConfig("baseline"));
  for (double tilt = 0.0; tilt <= 90.0; tilt += 7.5) {
    ParamVector p = model->Nominal();
    p[QtwModel::kTilt] = tilt;
    p[QtwModel::kMwScale] = 1.1;
    const ClosedLoop cl = Close(*model, *scas, p);
    EXPECT_LT((eval.ClosedLoopA(p.data()) - cl.system.a).cwiseAbs().maxCoeff(), 1e-12) << tilt;
    EXPECT_EQ(eval.Evaluate(p.data()).summary.num_unstable,
              ClassifyLongitudinal(testing::Poles(cl.system.a)).num_unstable) << tilt;
  }
  const ParamVector clean = model->OperatingPoint("CLEAN");
  EXPECT_LT((eval.ClosedLoopA(clean.data()) - Close(*model, *scas, clean).system.a).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace clearance::models
