#include "clearance/lti/interconnect.h"

#include <complex>

#include <gtest/gtest.h>

#include "clearance/lti/freq_response.h"
#include "tests/unit/lti/lti_test_util.h"

namespace clearance {
namespace {

using cd = std::complex<double>;
using testing::Lag;
using testing::RandomSystem;
using testing::Ss;

cd Siso(const StateSpace& g, cd s) { return FreqResponse(g, s)(0, 0); }

TEST(Interconnect, SeriesMultipliesTransferFunctions) {
  const StateSpace g = Series(Lag(1, 1), Lag(2, 3));
  const cd s(0.3, 1.7);
  EXPECT_NEAR(std::abs(Siso(g, s) - 2.0 / ((s + 1.0) * (s + 3.0))), 0.0, 1e-14);
  EXPECT_EQ(g.num_states(), 2);
}

TEST(Interconnect, SeriesRejectsMismatchedDimensions) {
  EXPECT_THROW(Series(RandomSystem(2, 1, 2, 1), Lag(1, 1)), std::invalid_argument);
}

TEST(Interconnect, ParallelAddsAndSubtracts) {
  const cd s(0.0, 0.8);
  EXPECT_NEAR(std::abs(Siso(Parallel(Lag(1, 1), Lag(1, 2)), s) - (2.0 * s + 3.0) / ((s + 1.0) * (s + 2.0))),
              0.0, 1e-14);
  EXPECT_NEAR(std::abs(Siso(Parallel(Lag(1, 1), Lag(1, 2), -1), s) - 1.0 / ((s + 1.0) * (s + 2.0))), 0.0,
              1e-14);
}

TEST(Interconnect, NegativeFeedbackOfLagWithGainMovesPole) {
  // 1/(s+1) with K = 2 in negative feedback: 1/(s+3).
  const StateSpace cl = Feedback(Lag(1, 1), StaticGain(Eigen::MatrixXd::Constant(1, 1, 2.0)));
  ASSERT_EQ(cl.num_states(), 1);
  EXPECT_DOUBLE_EQ(cl.a(0, 0), -3.0);
  EXPECT_DOUBLE_EQ(cl.b(0, 0), 1.0);
}

TEST(Interconnect, FeedbackWithFeedthroughMatchesHandComputation) {
  // G = (s+2)/(s+1) = 1 + 1/(s+1); negative unity feedback: G/(1+G) = (s+2)/(2s+3).
  const StateSpace g = Ss(Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 1),
                          Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1));
  const StateSpace cl = Feedback(g, StaticGain(Eigen::MatrixXd::Ones(1, 1)));
  const cd s(0.0, 0.5);
  EXPECT_NEAR(std::abs(Siso(cl, s) - (s + 2.0) / (2.0 * s + 3.0)), 0.0, 1e-14);
  EXPECT_DOUBLE_EQ(cl.a(0, 0), -1.5);  // pole at -3/2
}

TEST(Interconnect, PositiveFeedbackWithDynamicController) {
  // G = 1/(s+1), K = 1/(s+2), positive: G/(1 - G K) = (s+2)/((s+1)(s+2) - 1).
  const StateSpace cl = Feedback(Lag(1, 1), Lag(1, 2), FeedbackSign::kPositive);
  const cd s(0.2, 0.9);
  EXPECT_NEAR(std::abs(Siso(cl, s) - (s + 2.0) / ((s + 1.0) * (s + 2.0) - 1.0)), 0.0, 1e-14);
}

TEST(Interconnect, FeedbackOnNamedChannelsKeepsOtherChannels) {
  // x' = -x + u0 + u1, y0 = x, y1 = x + u0. Close u1 = r1 - 3 y0.
  StateSpace g = Ss(Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 2),
                    Eigen::MatrixXd::Ones(2, 1), (Eigen::MatrixXd(2, 2) << 0, 0, 1, 0).finished());
  g.input_names = {"stick", "cas"};
  g.output_names = {"theta", "nz"};
  const StateSpace cl = Feedback(g, StaticGain(Eigen::MatrixXd::Constant(1, 1, 3.0)),
                                 std::vector<std::string>{"cas"}, std::vector<std::string>{"theta"});
  EXPECT_DOUBLE_EQ(cl.a(0, 0), -4.0);
  EXPECT_EQ(cl.b, Eigen::MatrixXd::Ones(1, 2));
  EXPECT_EQ(cl.c, Eigen::MatrixXd::Ones(2, 1));
  EXPECT_EQ(cl.d, g.d);
  EXPECT_EQ(cl.input_names, g.input_names);
  EXPECT_EQ(cl.output_names, g.output_names);
  EXPECT_THROW(Feedback(g, StaticGain(Eigen::MatrixXd::Ones(1, 1)), std::vector<std::string>{"nope"},
                        std::vector<std::string>{"theta"}),
               std::out_of_range);
  EXPECT_THROW(Feedback(g, StaticGain(Eigen::MatrixXd::Ones(1, 1)), std::vector<int>{2}, std::vector<int>{0}),
               std::invalid_argument);
}

TEST(Interconnect, LowerLftMatchesExplicitFormula) {
  // P: 4 states, inputs [w0 w1 u0], outputs [z0 z1 y0 y1]; K: 2 states, 2 inputs, 1 output.
  const StateSpace p = RandomSystem(4, 3, 4, 7);
  const StateSpace k = RandomSystem(2, 2, 1, 11);
  const StateSpace fl = LowerLft(p, k);
  ASSERT_EQ(fl.num_inputs(), 2);
  ASSERT_EQ(fl.num_outputs(), 2);
  ASSERT_EQ(fl.num_states(), 6);
  for (cd s : {cd(0, 0.1), cd(0, 1.3), cd(-0.4, 5.0)}) {
    const Eigen::MatrixXcd ps = FreqResponse(p, s), ks = FreqResponse(k, s);
    const Eigen::MatrixXcd p11 = ps.topLeftCorner(2, 2), p12 = ps.topRightCorner(2, 1);
    const Eigen::MatrixXcd p21 = ps.bottomLeftCorner(2, 2), p22 = ps.bottomRightCorner(2, 1);
    const Eigen::MatrixXcd expected =
        p11 + p12 * ks * (Eigen::MatrixXcd::Identity(2, 2) - p22 * ks).inverse() * p21;
    EXPECT_LT((FreqResponse(fl, s) - expected).norm(), 1e-12 * expected.norm());
  }
}

TEST(Interconnect, UpperLftMatchesExplicitFormula) {
  // M: inputs [wd0 wd1 w0], outputs [zd0 zd1 z0 z1]; Delta: 2 inputs (zd), 2 outputs (wd).
  const StateSpace m = RandomSystem(3, 3, 4, 3);
  const StateSpace delta = RandomSystem(1, 2, 2, 5);
  const StateSpace fu = UpperLft(m, delta);
  ASSERT_EQ(fu.num_inputs(), 1);
  ASSERT_EQ(fu.num_outputs(), 2);
  for (cd s : {cd(0, 0.2), cd(0, 2.0)}) {
    const Eigen::MatrixXcd ms = FreqResponse(m, s), ds = FreqResponse(delta, s);
    const Eigen::MatrixXcd m11 = ms.topLeftCorner(2, 2), m12 = ms.topRightCorner(2, 1);
    const Eigen::MatrixXcd m21 = ms.bottomLeftCorner(2, 2), m22 = ms.bottomRightCorner(2, 1);
    const Eigen::MatrixXcd expected =
        m22 + m21 * ds * (Eigen::MatrixXcd::Identity(2, 2) - m11 * ds).inverse() * m12;
    EXPECT_LT((FreqResponse(fu, s) - expected).norm(), 1e-12 * expected.norm());
  }
}

TEST(Interconnect, LftThrowsWhenNotWellPosed) {
  // D22 = 1 and Dk = 1: I - D22 Dk = 0.
  const StateSpace p = Ss(Eigen::MatrixXd::Constant(1, 1, -1), Eigen::MatrixXd::Ones(1, 2),
                          Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(2, 2));
  EXPECT_THROW(LowerLft(p, StaticGain(Eigen::MatrixXd::Ones(1, 1))), std::domain_error);
  EXPECT_THROW(UpperLft(p, StaticGain(Eigen::MatrixXd::Ones(1, 1))), std::domain_error);
  EXPECT_NO_THROW(LowerLft(p, StaticGain(Eigen::MatrixXd::Constant(1, 1, 0.5))));
}

TEST(Interconnect, AppendIsBlockDiagonal) {
  const StateSpace g = Append({Lag(1, 1), Lag(2, 2), StaticGain(Eigen::MatrixXd::Constant(1, 1, 5))});
  ASSERT_EQ(g.num_states(), 2);
  ASSERT_EQ(g.num_inputs(), 3);
  ASSERT_EQ(g.num_outputs(), 3);
  const Eigen::MatrixXcd h = FreqResponse(g, cd(0, 1));
  EXPECT_NEAR(std::abs(h(0, 0) - 1.0 / cd(1, 1)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(h(1, 1) - 2.0 / cd(2, 1)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(h(2, 2) - 5.0), 0.0, 1e-15);
  EXPECT_EQ(std::abs(h(0, 1)) + std::abs(h(1, 0)) + std::abs(h(2, 0)), 0.0);
}

TEST(Interconnect, SelectChannelsPicksSubsystem) {
  const StateSpace g = RandomSystem(3, 3, 2, 9);
  const StateSpace sub = SelectChannels(g, {2, 0}, {1});
  EXPECT_EQ(sub.d(0, 0), g.d(1, 2));
  EXPECT_EQ(sub.d(0, 1), g.d(1, 0));
  EXPECT_EQ(sub.input_names, (std::vector<std::string>{"u2", "u0"}));
  EXPECT_THROW(SelectChannels(g, {3}, {0}), std::invalid_argument);
}

}  // namespace
}  // namespace clearance
