#include "clearance/prob/mh1000_workflow.h"

#include <cmath>

#include <gtest/gtest.h>

#include "clearance/lti/margins.h"

namespace clearance::prob {
namespace {

const models::Mh1000Model& Model() {
  static const models::Mh1000Model kModel;
  return kModel;
}

Mh1000WorkflowOptions SmallOptions(int jobs) {
  Mh1000WorkflowOptions o;
  o.jobs = jobs;
  o.samples = SampleSizeSpec{600, 0.0, 0.0};
  o.rgs.fixed_n = 20000;
  o.rhos = {0.0, 0.75, 1.0, 1.25};
  return o;
}

TEST(Mh1000Workflow, ParameterSpaceMatchesTheModel) {
  const ParameterSpace s = ParameterSpaceFromModel(Model());
  ASSERT_EQ(s.size(), 16);
  EXPECT_EQ(s.parameter(0).name, "flight_speed_mps");
  EXPECT_EQ(s.parameter(0).distribution.kind, Distribution::Kind::kUniform);
  EXPECT_EQ(s.parameter(8).distribution.kind, Distribution::Kind::kGaussian);
  EXPECT_NEAR(s.parameter(8).distribution.sigma, 0.005, 1e-12);  // C_Z, Table 3
}

TEST(Mh1000Workflow, PitchBandwidthOfTheFastTransferAgreesWithLtiOnTheStateSpace) {
  // Build theta/(-v) as a StateSpace and let lti compute the bandwidth independently.
  const Eigen::RowVector4d k = Model().data().gains.at("K4");
  Eigen::Matrix4d a;
  Eigen::Vector4d b;
  const Eigen::VectorXd nominal = ParameterSpaceFromModel(Model()).Nominal();
  Model().Matrices(nominal.data(), &a, &b);
  StateSpace g;
  g.a = a - b * k;
  g.b = -b;
  g.c = Eigen::MatrixXd::Zero(1, 4);
  g.c(0, 3) = 1.0;
  g.d = Eigen::MatrixXd::Zero(1, 1);
  g.Validate();
  const PitchBandwidth ref = ComputePitchBandwidth(g);
  const Mh1000ClosedLoop cl = EvaluateMh1000(Model(), k, nominal, PitchPerformanceSpec{});
  EXPECT_NEAR(cl.bandwidth_rad_s, ref.bandwidth_rad_s, 1e-6 * ref.bandwidth_rad_s);
  EXPECT_GT(cl.bandwidth_rad_s, 0.5);
}

TEST(Mh1000Workflow, CoarseBandwidthGridMatchesLtiDenseGridOnRandomSamples) {
  // The workflow's 20-points-per-decade grid must not miss crossings: compare with lti's
  // automatic 200-points-per-decade grid on random aircraft for two gains.
  const ParameterSpace space = ParameterSpaceFromModel(Model());
  Eigen::VectorXd pi;
  for (const char* name : {"K4", "KPP"}) {
    const Eigen::RowVector4d k = Model().data().gains.at(name);
    for (std::uint64_t j = 0; j < 150; ++j) {
      space.Draw(11, j, &pi);
      Eigen::Matrix4d a;
      Eigen::Vector4d b;
      Model().Matrices(pi.data(), &a, &b);
      StateSpace g;
      g.a = a - b * k;
      g.b = -b;
      g.c = Eigen::MatrixXd::Zero(1, 4);
      g.c(0, 3) = 1.0;
      g.d = Eigen::MatrixXd::Zero(1, 1);
      g.Validate();
      const PitchBandwidth ref = ComputePitchBandwidth(g);
      const Mh1000ClosedLoop cl = EvaluateMh1000(Model(), k, pi, PitchPerformanceSpec{});
      ASSERT_NEAR(cl.bandwidth_rad_s, ref.bandwidth_rad_s, 1e-6 * ref.bandwidth_rad_s) << name << " sample " << j;
    }
  }
}

TEST(Mh1000Workflow, RunsEndToEndAndIsIndependentOfJobs) {
  const Mh1000WorkflowResult r1 = RunMh1000Workflow(Model(), SmallOptions(1));
  const Mh1000WorkflowResult r2 = RunMh1000Workflow(Model(), SmallOptions(2));
  ASSERT_EQ(r1.candidates.size(), r2.candidates.size());
  ASSERT_GE(r1.candidates.size(), 7u);  // PP + six Table 4 gains (+ RGS successes)
  for (std::size_t i = 0; i < r1.candidates.size(); ++i) {
    const Mh1000Candidate& a = r1.candidates[i];
    const Mh1000Candidate& b = r2.candidates[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.full.criteria[0].passes, b.full.criteria[0].passes);
    EXPECT_EQ(a.full.criteria[1].passes, b.full.criteria[1].passes);
    ASSERT_EQ(a.curve.points.size(), 4u);
    for (std::size_t k = 0; k < a.curve.points.size(); ++k) {
      EXPECT_EQ(a.curve.points[k].result.all.passes, b.curve.points[k].result.all.passes);
    }
    // rho = 0 with the aero data frozen: every sample is the nominal aircraft.
    const auto& zero = a.curve.points[0].result.criteria[0];
    EXPECT_TRUE(zero.passes == 0 || zero.passes == zero.trials);
    EXPECT_EQ(zero.passes == zero.trials, EvaluateModes(ModalSpec{}, a.nominal.modes).pass);
  }
  EXPECT_EQ(r1.selection.best, r2.selection.best);
  ASSERT_EQ(r1.selection_table4.scores.size(), 5u);
  // PP places the desired nominal modes exactly.
  const Mh1000Candidate* pp = nullptr;
  for (const auto& c : r1.candidates) {
    if (c.name == "PP") pp = &c;
  }
  ASSERT_NE(pp, nullptr);
  EXPECT_NEAR(pp->nominal.modes.wn_sp, 5.0, 1e-8);
  EXPECT_NEAR(pp->nominal.modes.zeta_sp, 0.7, 1e-8);
  EXPECT_NEAR(pp->nominal.modes.wn_ph, 1.25, 1e-8);
  EXPECT_NEAR(pp->nominal.modes.zeta_ph, 0.2, 1e-8);
  for (const auto& s : r1.rgs.successes) EXPECT_GE(s.margin, 0.0);
}

}  // namespace
}  // namespace clearance::prob
