#include <cmath>

#include <gtest/gtest.h>

#include "clearance/models/mh1000_model.h"
#include "clearance/models/modal_summary.h"
#include "clearance/models/model_registry.h"
#include "tests/unit/models/test_util.h"

namespace clearance::models {
namespace {

TEST(Mh1000Model, NominalReproducesEq18Exactly) {
  Mh1000Model model;
  const StateSpace s = model.Linearize(model.Nominal());
  const double a[4][4] = {{-0.293, -0.486, -0.0002, -9.812},
                          {-0.113, -6.181, 0.914, -0.0003},
                          {0.000, -64.83, -8.074, 0.000},
                          {0.000, 0.000, 1.000, 0.000}};
  const double b[4] = {-0.7914, -3.9250, -443.487, 0.000};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) EXPECT_EQ(s.a(i, j), a[i][j]) << "A(" << i << "," << j << ")";
    EXPECT_EQ(s.b(i, 0), b[i]) << "B(" << i << ")";
  }
  EXPECT_EQ(s.input_names[0], "eta_e");
  EXPECT_EQ(s.state_names, (std::vector<std::string>{"V", "alpha", "q", "theta"}));
}

TEST(Mh1000Model, ParametersAreConvertedToSiAtTheEdge) {
  Mh1000Model model;
  const ParamVector p = model.Nominal();
  EXPECT_DOUBLE_EQ(p[model.ParameterIndex("flight_speed_mps")], 42.65 * 0.3048);
  EXPECT_DOUBLE_EQ(p[model.ParameterIndex("altitude_m")], 164.04 * 0.3048);
  EXPECT_DOUBLE_EQ(p[model.ParameterIndex("mass_kg")], 3.31 * 0.45359237);
  EXPECT_DOUBLE_EQ(p[model.ParameterIndex("wing_surface_m2")], 5.61 * 0.09290304);
  EXPECT_DOUBLE_EQ(p[model.ParameterIndex("pitch_inertia_kgm2")], 1.34 * 0.0421401100938048);
  const auto& mass = model.parameters()[Mh1000Model::kMass];
  EXPECT_DOUBLE_EQ(mass.lo, 2.98 * 0.45359237);
  const auto& cmq = model.parameters()[Mh1000Model::kCmq];
  EXPECT_EQ(cmq.distribution, Distribution::kGaussian);
  EXPECT_DOUBLE_EQ(cmq.hi, -0.76882 + 3 * 0.01);
}

TEST(Mh1000Model, IsaDensityMatchesStandardTable) {
  EXPECT_DOUBLE_EQ(IsaDensity(0.0), 1.225);
  // ISA table pressure and temperature, rho = p / (R T): 89874.6 Pa, 281.65 K at 1 km;
  // 54019.9 Pa, 255.65 K at 5 km.
  EXPECT_NEAR(IsaDensity(1000.0), 89874.6 / (287.05287 * 281.65), 2e-5);
  EXPECT_NEAR(IsaDensity(5000.0), 54019.9 / (287.05287 * 255.65), 2e-5);
}

TEST(Mh1000Model, DerivativesScaleWithTheirPhysicalFormula) {
  Mh1000Model model;
  const ParamVector p0 = model.Nominal();
  const StateSpace s0 = model.Linearize(p0);
  // Doubling I_yy halves every pitching-moment entry and leaves the force rows.
  ParamVector p = p0;
  p[Mh1000Model::kInertia] *= 2.0;
  StateSpace s = model.Linearize(p);
  EXPECT_NEAR(s.a(2, 1), s0.a(2, 1) / 2, 1e-12);
  EXPECT_NEAR(s.a(2, 2), s0.a(2, 2) / 2, 1e-12);
  EXPECT_NEAR(s.b(2, 0), s0.b(2, 0) / 2, 1e-12);
  EXPECT_EQ(s.a.row(0), s0.a.row(0));
  // Speed: M_alpha ~ V^2, M_q ~ V, 1/V entry.
  p = p0;
  p[Mh1000Model::kV] *= 1.1;
  s = model.Linearize(p);
  EXPECT_NEAR(s.a(2, 1), s0.a(2, 1) * 1.21, 1e-12);
  EXPECT_NEAR(s.a(2, 2), s0.a(2, 2) * 1.1, 1e-12);
  EXPECT_NEAR(s.a(1, 3), s0.a(1, 3) / 1.1, 1e-15);
  EXPECT_EQ(s.a(0, 3), -9.812);
  // A coefficient enters only its derivative.
  p = p0;
  p[Mh1000Model::kCmq] *= 1.05;
  s = model.Linearize(p);
  EXPECT_NEAR(s.a(2, 2), s0.a(2, 2) * 1.05, 1e-12);
  EXPECT_EQ(s.a(2, 1), s0.a(2, 1));
  // C_Zq enters 1 + rho S c C_Zq / (4 m): the entry moves by the dimensional Z_q term only.
  p = p0;
  p[Mh1000Model::kCZq] *= 2.0;
  s = model.Linearize(p);
  const double rho = IsaDensity(p0[Mh1000Model::kAltitude]);
  const double zq = rho * p0[Mh1000Model::kSurface] * p0[Mh1000Model::kChord] * p0[Mh1000Model::kCZq] /
                    (4 * p0[Mh1000Model::kMass]);
  EXPECT_NEAR(s.a(1, 2), 0.914 * (1 + 2 * zq) / (1 + zq), 1e-12);
  // Wingspan has no longitudinal effect.
  p = p0;
  p[Mh1000Model::kWingspan] *= 1.05;
  EXPECT_EQ(model.Linearize(p).a, s0.a);
}

TEST(Mh1000Model, RejectsBadParameters) {
  Mh1000Model model;
  ParamVector p = model.Nominal();
  p[Mh1000Model::kMass] = std::nan("");
  EXPECT_THROW(
      {
        try {
          model.Linearize(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  p = model.Nominal();
  p[Mh1000Model::kV] = -1.0;
  EXPECT_THROW(model.Linearize(p), std::invalid_argument);
  p = model.Nominal();
  p[Mh1000Model::kAltitude] = 20000.0;
  EXPECT_THROW(model.Linearize(p), std::invalid_argument);
  EXPECT_THROW(model.Linearize(ParamVector::Zero(3)), std::invalid_argument);
  EXPECT_THROW(model.ParameterIndex("flight_speed"), std::invalid_argument);
}

class Mh1000Table4 : public ::testing::TestWithParam<std::string> {};

TEST_P(Mh1000Table4, NominalClosedLoopMeetsSrgs) {
  auto model = MakeBuiltinModel("mh1000");
  auto scas = MakeBuiltinScas("mh1000", GetParam());
  const ClosedLoop cl = Close(*model, *scas, model->Nominal());
  const Mh1000Data& d = Mh1000ReferenceData();
  // Hand check of the assembly: A - B K.
  const Eigen::MatrixXd expected = cl.plant.a - cl.plant.b * d.gains.at(GetParam());
  EXPECT_LT((cl.system.a - expected).cwiseAbs().maxCoeff(), 1e-14);
  const LongitudinalModes m = ClassifyLongitudinal(testing::Poles(cl.system.a));
  ASSERT_TRUE(m.classical);
  EXPECT_TRUE(m.stable());
  EXPECT_GE(m.wn_sp, d.omega_sp_min);
  EXPECT_LE(m.wn_sp, d.omega_sp_max);
  EXPECT_GE(m.zeta_sp, d.zeta_sp_min);
  EXPECT_LE(m.zeta_sp, d.zeta_sp_max);
  EXPECT_GE(m.wn_ph, d.omega_ph_min);
  EXPECT_LE(m.wn_ph, d.omega_ph_max);
  EXPECT_GE(m.zeta_ph, d.zeta_ph_min);
  EXPECT_LE(m.zeta_ph, d.zeta_ph_max);
}

INSTANTIATE_TEST_SUITE_P(Gains, Mh1000Table4, ::testing::Values("K1", "K2", "K3", "K4", "K5", "KPP"));

TEST(Mh1000Model, PolePlacementGainPlacesTheDesiredPoles) {
  // Eq. 20: KPP was designed for wn_sp = 5, zeta_sp = 0.7, wn_ph = 1.25, zeta_ph = 0.2. With the
  // rounded Eq. 18 / Table 4 digits the nominal poles land within 15 % of the design (5.69, 0.67,
  // 1.13, 0.2x); the wrong sign convention (u = +K x) would make the loop unstable.
  auto model = MakeBuiltinModel("mh1000");
  const ClosedLoop cl = Close(*model, *MakeBuiltinScas("mh1000", "KPP"), model->Nominal());
  const LongitudinalModes m = ClassifyLongitudinal(testing::Poles(cl.system.a));
  EXPECT_NEAR(m.wn_sp, 5.0, 0.15 * 5.0);
  EXPECT_NEAR(m.zeta_sp, 0.7, 0.15 * 0.7);
  EXPECT_NEAR(m.wn_ph, 1.25, 0.15 * 1.25);
  EXPECT_NEAR(m.zeta_ph, 0.2, 0.15 * 0.2);
}

TEST(Mh1000Model, LoopTransferClosesToTheClosedLoop) {
  auto model = MakeBuiltinModel("mh1000");
  const ClosedLoop cl = Close(*model, *MakeBuiltinScas("mh1000", "K4"), model->Nominal());
  ASSERT_EQ(cl.loop.num_inputs(), 1);
  const Eigen::MatrixXd a = cl.loop.a - cl.loop.b * cl.loop.c;  // negative unity feedback
  EXPECT_LT((a - cl.system.a).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(cl.system.input_names[0], "eta_e_cmd");
  EXPECT_EQ(cl.system.output_names.back(), "eta_e");
}

}  // namespace
}  // namespace clearance::models
