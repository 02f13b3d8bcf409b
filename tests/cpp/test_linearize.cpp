// Linearisation, modes and static equilibrium against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "raildyn/integrate/equilibrium.hpp"
#include "raildyn/integrate/linearize.hpp"
#include "raildyn/model/errors.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

// Reference: fixed-free chain of N equal masses m and springs k (first mass on ground),
//   omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2N + 1))),  j = 1..N.
// K from element-wise central differences is exact for linear springs up to rounding; the
// eigenvalues of the 2N x 2N first-order matrix are then accurate to ~1e-12 relative.
// Tolerance: 1e-8 relative per frequency.
TEST(Modes, FixedFreeChainMatchesClosedForm) {
  const int n = 8;
  const double m = 50.0, k = 2e5;
  const auto model = samples::Chain({n, m, k, 0.0, 0.0});
  const std::vector<Mode> modes = CalcModes(*model, model->MakeState());
  ASSERT_EQ(modes.size(), static_cast<size_t>(n));
  for (int j = 1; j <= n; ++j) {
    const Mode& mode = modes[static_cast<size_t>(j - 1)];
    const double omega = 2.0 * std::sqrt(k / m) * std::sin((2 * j - 1) * M_PI / (2.0 * (2 * n + 1)));
    EXPECT_NEAR(2.0 * M_PI * mode.frequency, omega, 1e-8 * omega) << "mode " << j;
    EXPECT_EQ(mode.kind, "oscillatory") << "mode " << j;
    EXPECT_NEAR(mode.damping_ratio, 0.0, 1e-9) << "mode " << j;  // undamped
    ASSERT_EQ(mode.shape.size(), n);
  }
}

// Reference: mode j of the fixed-free chain has the shape phi_i = sin(i theta_j),
// theta_j = (2j - 1) pi / (2N + 1), i = 1..N (the free end makes phi_{N+1} = phi_N). The lowest
// shape, j = 1, is compared after normalising both to unit max-norm; tolerance 1e-7.
TEST(Modes, FixedFreeChainLowestShape) {
  const int n = 5;
  const auto model = samples::Chain({n, 10.0, 1e4, 0.0, 0.0});
  const std::vector<Mode> modes = CalcModes(*model, model->MakeState());
  ASSERT_FALSE(modes.empty());
  const Eigen::VectorXcd& shape = modes[0].shape;
  // Make the complex eigenvector real: divide by its largest entry.
  Eigen::Index imax = 0;
  shape.cwiseAbs().maxCoeff(&imax);
  const Eigen::VectorXd phi = (shape / shape[imax]).real();
  Eigen::VectorXd expected(n);
  for (int i = 1; i <= n; ++i) expected[i - 1] = std::sin(i * M_PI / (2 * n + 1));
  expected /= expected.cwiseAbs().maxCoeff();
  EXPECT_LT((phi - expected).cwiseAbs().maxCoeff(), 1e-7) << "phi = " << phi.transpose();
}

// Reference: damped SDOF, zeta = c / (2 sqrt(k m)), f = sqrt(k/m)/(2 pi), fd = f sqrt(1 - zeta^2).
// m = 2 kg, k = 800 N/m, c = 6 N s/m: zeta = 0.075. Tolerance 1e-9 (relative for frequencies).
TEST(Modes, DampedSdofDampingRatio) {
  const double m = 2.0, k = 800.0, c = 6.0;
  const auto model = samples::MassSpringDamper(m, k, c);
  const std::vector<Mode> modes = CalcModes(*model, model->MakeState());
  ASSERT_EQ(modes.size(), 1u);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double f = std::sqrt(k / m) / (2.0 * M_PI);
  EXPECT_NEAR(modes[0].damping_ratio, zeta, 1e-9);
  EXPECT_NEAR(modes[0].frequency, f, 1e-9 * f);
  EXPECT_NEAR(modes[0].damped_frequency, f * std::sqrt(1.0 - zeta * zeta), 1e-9 * f);
  EXPECT_NEAR(modes[0].eigenvalue.real(), -zeta * 2.0 * M_PI * f, 1e-9 * f);
  ASSERT_EQ(modes[0].participation.size(), 1u);
  EXPECT_EQ(modes[0].participation[0].first, "mass");
  EXPECT_NEAR(modes[0].participation[0].second, 1.0, 1e-12);
}

// Reference: 2-DOF with a heavy main mass (1000 kg on 1e6 N/m) and a light absorber (1 kg on
// 1e4 N/m). Hand estimate: in the low mode (~5 Hz) the absorber moves 1.11 x1, its kinetic
// energy share ~1.2e-3; in the high mode (~16 Hz) x1 ~ -1.1e-3 x2, the main mass's share ~1.2e-3.
// Expected: the first-named component is the heavy body in the low mode and the light one in
// the high mode, each with a share > 0.99; shares sum to 1 within the 1e-4 cut-off per entry.
TEST(Modes, ParticipationNamesTheMovingBody) {
  samples::AbsorberParams p;
  p.m1 = 1000.0;
  p.k1 = 1e6;
  p.m2 = 1.0;
  p.k2 = 1e4;
  p.damping_ratio = 0.0;
  p.excitation = false;
  const auto model = samples::Absorber(p);
  const std::vector<Mode> modes = CalcModes(*model, model->MakeState());
  ASSERT_EQ(modes.size(), 2u);
  ASSERT_FALSE(modes[0].participation.empty());
  ASSERT_FALSE(modes[1].participation.empty());
  EXPECT_EQ(modes[0].participation[0].first, "carbody");
  EXPECT_GT(modes[0].participation[0].second, 0.99);
  EXPECT_EQ(modes[1].participation[0].first, "equipment");
  EXPECT_GT(modes[1].participation[0].second, 0.99);
  for (const Mode& mode : modes) {
    double sum = 0.0;
    for (const auto& entry : mode.participation) sum += entry.second;
    EXPECT_NEAR(sum, 1.0, 2e-4);
  }
}

// Seed 002 absorber tuning: the undamped 2-DOF frequencies solve
//   m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0.  Tolerance 1e-8 relative.
TEST(Modes, AbsorberFrequenciesMatchCharacteristicEquation) {
  samples::AbsorberParams p;
  p.damping_ratio = 0.0;
  const auto model = samples::Absorber(p);
  const std::vector<Mode> modes = CalcModes(*model, model->MakeState());
  ASSERT_EQ(modes.size(), 2u);
  const double a = p.m1 * p.m2, b = -(p.m1 * p.k2 + p.m2 * (p.k1 + p.k2)), c = p.k1 * p.k2;
  const double disc = std::sqrt(b * b - 4 * a * c);
  const double w_low = std::sqrt((-b - disc) / (2 * a)), w_high = std::sqrt((-b + disc) / (2 * a));
  EXPECT_NEAR(2 * M_PI * modes[0].frequency, w_low, 1e-8 * w_low);
  EXPECT_NEAR(2 * M_PI * modes[1].frequency, w_high, 1e-8 * w_high);
}

TEST(Linearize, MassStiffnessDampingMatrices) {
  // Reference: chain of 3, M = m I, K = k tridiag, C = c tridiag (see test_model for the closed
  // form); A = [[0, I], [-M^-1 K, -M^-1 C]]. Tolerance 1e-7 relative.
  const double m = 4.0, k = 1e3, c = 2.0;
  const auto model = samples::Chain({3, m, k, c, 0.0});
  const LinearizedSystem lin = Linearize(*model, model->MakeState());
  Eigen::Matrix3d tri;
  tri << 2, -1, 0, -1, 2, -1, 0, -1, 1;
  EXPECT_EQ(lin.M, MatrixX(m * Eigen::Matrix3d::Identity()));
  EXPECT_LT((lin.K - k * tri).cwiseAbs().maxCoeff(), 1e-7 * k);
  EXPECT_LT((lin.C - c * tri).cwiseAbs().maxCoeff(), 1e-7 * c);
  ASSERT_EQ(lin.A.rows(), 6);
  EXPECT_LT((lin.A.topRightCorner(3, 3) - MatrixX::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((lin.A.bottomLeftCorner(3, 3) + k / m * tri).cwiseAbs().maxCoeff(), 1e-7 * k / m);
  EXPECT_LT((lin.A.bottomRightCorner(3, 3) + c / m * tri).cwiseAbs().maxCoeff(), 1e-7 * c / m);
}

// --- static equilibrium --------------------------------------------------------------------------

class Equilibrium : public ::testing::TestWithParam<std::string> {};

// Reference: a mass on a spring under gravity sags by m g / k (z downward). m = 500 kg,
// k = 2e5 N/m, g = 9.81 m/s^2: 24.525 mm. The problem is linear: Newton converges in one step;
// tolerance 1e-9 relative.
TEST_P(Equilibrium, MassOnSpringStaticDeflection) {
  const double m = 500.0, k = 2e5, g = 9.81;
  const auto model = samples::MassSpringDamper(m, k, 1e3, g);
  EquilibriumOptions options;
  options.method = GetParam();
  const EquilibriumResult r = SolveEquilibrium(model, model->MakeState(), options);
  EXPECT_NEAR(r.state.q[0], m * g / k, 1e-9 * m * g / k);
  EXPECT_EQ(r.state.v[0], 0.0);
  EXPECT_GE(r.iterations, 1);
  EXPECT_LE(r.residual, 1e-8 * m * g);
}

// Reference: chain of N masses hanging under gravity; spring j carries the weight of masses
// j..N-1, so z_i = sum_{j=0..i} (N - j) m g / k. N = 20, m = 100 kg, k = 1e6 N/m.
// Tolerance 1e-9 relative to the largest deflection.
TEST_P(Equilibrium, HangingChainStaticDeflection) {
  const int n = 20;
  const double m = 100.0, k = 1e6, g = 9.81;
  const auto model = samples::Chain({n, m, k, 10.0, g});
  EquilibriumOptions options;
  options.method = GetParam();
  const EquilibriumResult r = SolveEquilibrium(model, model->MakeState(), options);
  double z = 0.0;
  const double zmax = n * (n + 1) / 2.0 * m * g / k;
  for (int i = 0; i < n; ++i) {
    z += (n - i) * m * g / k;
    EXPECT_NEAR(r.state.q[i], z, 1e-9 * zmax) << model->coordinate_names()[static_cast<size_t>(i)];
  }
}

// A coordinate without any stiffness (here the longitudinal motion x of the mass, which the
// vertical spring does not hold) makes the static problem singular: SolverError naming it.
TEST_P(Equilibrium, FreeDofRaisesSolverErrorNamingIt) {
  ModelBuilder b(9.81);
  const BodyIndex body = b.AddBody(Body("equipment", 800.0, Matrix3::Identity(), {"x", "z"}, Vector3::Zero()));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  const MarkerIndex cg = b.AddMarker("equipment_cg", body, Vector3::Zero());
  b.AddForceElement(std::make_shared<SpringDamper>("mount", ground, cg, samples::VerticalSpringDamper(1e6, 0.0)));
  const auto model = b.Finalize();
  EquilibriumOptions options;
  options.method = GetParam();
  try {
    SolveEquilibrium(model, model->MakeState(), options);
    FAIL() << "no SolverError for a free dof";
  } catch (const SolverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("equipment.x"), std::string::npos) << what;
    EXPECT_EQ(what.find("equipment.z"), std::string::npos) << what;  // z is held by the mount
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, Equilibrium, ::testing::Values("newton", "kinsol"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(EquilibriumOptions, UnknownMethodIsAModelError) {
  const auto model = samples::MassSpringDamper(1.0, 1.0, 0.0, 9.81);
  EquilibriumOptions options;
  options.method = "bisection";
  EXPECT_THROW(SolveEquilibrium(model, model->MakeState(), options), ModelError);
}

}  // namespace
}  // namespace raildyn
