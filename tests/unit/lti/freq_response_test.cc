#include "clearance/lti/freq_response.h"

#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "tests/unit/lti/lti_test_util.h"

namespace clearance {
namespace {

using cd = std::complex<double>;
using testing::Lag;
using testing::RandomSystem;
using testing::Ss;

TEST(FreqResponse, FirstOrderLagAtJw) {
  for (double w : {0.0, 0.1, 3.0, 1e3}) {
    const cd expected = 2.0 / (cd(0, w) + 0.5);
    EXPECT_NEAR(std::abs(FreqResponse(Lag(2, 0.5), cd(0, w))(0, 0) - expected), 0.0, 1e-15 * std::abs(expected) + 1e-16);
  }
}

TEST(FreqResponse, HessenbergSolveMatchesDenseSolveOnRandomSystem) {
  const StateSpace g = RandomSystem(8, 3, 2, 42);
  const FrequencyResponder fr(g);
  for (cd s : {cd(0, 0.01), cd(0, 1.0), cd(-1.0, 4.0), cd(3.0, -2.0)}) {
    Eigen::MatrixXcd m = -g.a.cast<cd>();
    m.diagonal().array() += s;
    const Eigen::MatrixXcd expected =
        g.c.cast<cd>() * m.fullPivLu().solve(g.b.cast<cd>()) + g.d.cast<cd>();
    EXPECT_LT((fr.Eval(s) - expected).norm(), 1e-12 * expected.norm());
    EXPECT_NEAR(std::abs(fr.EvalEntry(s, 1, 2) - expected(1, 2)), 0.0, 1e-12 * expected.norm());
  }
}

TEST(FreqResponse, VectorFormEvaluatesEachFrequency) {
  const std::vector<double> w = LogSpace(0.01, 100.0, 5);
  ASSERT_EQ(w.size(), 5u);
  EXPECT_NEAR(w[2], 1.0, 1e-14);
  const auto h = FreqResponse(Lag(1, 1), w);
  for (size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(std::abs(h[i](0, 0) - 1.0 / cd(1, w[i])), 0.0, 1e-15);
}

TEST(FreqResponse, ThrowsAtAPole) {
  const StateSpace g = Ss((Eigen::MatrixXd(2, 2) << -1, 0, 0, 0).finished(), Eigen::MatrixXd::Ones(2, 1),
                          Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Zero(1, 1));
  EXPECT_THROW(FreqResponse(g, cd(0, 0)), std::domain_error);
  EXPECT_THROW(FreqResponse(g, cd(-1, 0)), std::domain_error);
  EXPECT_NO_THROW(FreqResponse(g, cd(0, 1e-6)));
}

TEST(FreqResponse, SingularValuesOfDiagonalSystem) {
  const StateSpace g = Ss((Eigen::MatrixXd(2, 2) << -1, 0, 0, -2).finished(),
                          (Eigen::MatrixXd(2, 2) << 1, 0, 0, 2).finished(), Eigen::MatrixXd::Identity(2, 2),
                          Eigen::MatrixXd::Zero(2, 2));
  const Eigen::VectorXd sv = SingularValues(g, 1.0);
  EXPECT_NEAR(sv(0), 2.0 / std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(sv(1), 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(MaxSingularValue(g, 0.0), 1.0, 1e-15);
}

TEST(FreqResponse, StaticSystemReturnsD) {
  const StateSpace g = Ss(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 1), Eigen::MatrixXd(1, 0),
                          Eigen::MatrixXd::Constant(1, 1, 4));
  EXPECT_EQ(FreqResponse(g, cd(0, 3))(0, 0), cd(4, 0));
}

TEST(FreqResponse, LogSpaceRejectsBadRange) {
  EXPECT_THROW(LogSpace(0.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(LogSpace(1.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(LogSpace(1.0, 2.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace clearance
