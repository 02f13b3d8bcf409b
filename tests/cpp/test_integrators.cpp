// Time integrators against closed-form solutions and against each other.
//
// Reference: free vibration of a single-degree-of-freedom oscillator m x'' + c x' + k x = 0,
//   x(t) = e^{-zeta w t} (x0 cos(wd t) + (v0 + zeta w x0) / wd sin(wd t)),
//   w = sqrt(k/m), zeta = c / (2 sqrt(k m)), wd = w sqrt(1 - zeta^2).
// Model: m = 2 kg, k = 800 N/m (w = 20 rad/s, 3.18 Hz), x0 = 10 mm, v0 = -50 mm/s, 2 s (6.4
// periods), compared every 10 ms. Errors are the maximum over the samples, relative to the
// amplitude A = sqrt(x0^2 + (v0/w)^2).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "raildyn/integrate/integrator.hpp"
#include "raildyn/model/errors.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

constexpr double kMass = 2.0, kStiffness = 800.0;
constexpr double kX0 = 0.01, kV0 = -0.05;

double Omega() { return std::sqrt(kStiffness / kMass); }
double Amplitude() { return std::hypot(kX0, kV0 / Omega()); }
double DampingFor(double zeta) { return 2.0 * zeta * std::sqrt(kStiffness * kMass); }

double ClosedForm(double t, double zeta) {
  const double w = Omega(), wd = w * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * w * t) * (kX0 * std::cos(wd * t) + (kV0 + zeta * w * kX0) / wd * std::sin(wd * t));
}

// Integrates the SDOF through the Integrator interface and returns max |x - x_exact| / A.
double SdofError(const IntegratorOptions& options, double zeta, double t_end = 2.0, double interval = 0.01) {
  const auto model = samples::MassSpringDamper(kMass, kStiffness, DampingFor(zeta));
  State state = model->MakeState();
  state.q[0] = kX0;
  state.v[0] = kV0;
  auto integrator = MakeIntegrator(model, options);
  integrator->Initialize(state);
  double error = 0.0;
  const long samples = std::lround(t_end / interval);
  for (long i = 1; i <= samples; ++i) {
    const double t = static_cast<double>(i) * interval;
    integrator->AdvanceTo(t, state);
    EXPECT_NEAR(state.time, t, 1e-12);
    error = std::max(error, std::abs(state.q[0] - ClosedForm(t, zeta)));
  }
  return error / Amplitude();
}

IntegratorOptions Method(const std::string& method, double step) {
  IntegratorOptions o;
  o.method = method;
  o.step = step;
  return o;
}

struct MethodCase {
  std::string label;
  IntegratorOptions options;
  double tolerance;  // on max |x - x_exact| / A over 2 s
};

// Tolerances. Fixed-step second-order methods with h = 1e-3 s (w h = 0.02): the phase error of
// the trapezoidal rule after t is w t (w h)^2 / 12 = 5.3e-3 rad at 2 s, Zhai's explicit scheme has
// a leading term of the same order; tolerance 2e-2 of the amplitude (4x margin), which a
// first-order error (w h) * w t / 2 = 0.4 exceeds twenty-fold. Adaptive SUNDIALS methods with
// rtol 1e-8, atol 1e-12 m: global error a few 1e-7 of the amplitude; tolerance 2e-5.
// ARKODE with fixed h = 1e-3 s, RK4: (w h)^4 w t / 120 ~ 5e-8; tolerance 1e-6.
std::vector<MethodCase> Cases() {
  std::vector<MethodCase> cases;
  cases.push_back({"zhai", Method("zhai", 1e-3), 2e-2});
  cases.push_back({"newmark", Method("newmark", 1e-3), 2e-2});
  cases.push_back({"generalized_alpha", Method("generalized_alpha", 1e-3), 2e-2});
  IntegratorOptions ark = Method("arkode", 0.0);
  ark.rtol = 1e-8;
  ark.atol = 1e-12;
  cases.push_back({"arkode_adaptive", ark, 2e-5});
  IntegratorOptions ark_fixed = Method("arkode", 1e-3);
  ark_fixed.fixed_step = true;
  cases.push_back({"arkode_fixed_step", ark_fixed, 1e-6});
  IntegratorOptions cv = Method("cvode", 0.0);
  cv.rtol = 1e-8;
  cv.atol = 1e-12;
  cv.linear_solver = "dense";
  cases.push_back({"cvode_dense", cv, 2e-5});
  cv.linear_solver = "sparse";
  cases.push_back({"cvode_sparse", cv, 2e-5});
  return cases;
}

class FreeVibration : public ::testing::TestWithParam<MethodCase> {};

TEST_P(FreeVibration, UndampedMatchesClosedForm) {
  const MethodCase& c = GetParam();
  const double error = SdofError(c.options, 0.0);
  EXPECT_LT(error, c.tolerance) << c.label << ": max relative error " << error;
}

TEST_P(FreeVibration, DampedMatchesClosedForm) {
  const MethodCase& c = GetParam();
  const double error = SdofError(c.options, 0.05);  // zeta = 5 %, c = 4 N s/m
  EXPECT_LT(error, c.tolerance) << c.label << ": max relative error " << error;
}

INSTANTIATE_TEST_SUITE_P(AllMethods, FreeVibration, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<MethodCase>& info) { return info.param.label; });

// --- observed order of convergence: p = log2(e(h) / e(h/2)) --------------------------------------

double ObservedOrder(IntegratorOptions options, double h) {
  // Damped case, 1 s, sampled every 20 ms (a whole number of steps for h and h/2).
  options.step = h;
  const double coarse = SdofError(options, 0.05, 1.0, 0.02);
  options.step = h / 2.0;
  const double fine = SdofError(options, 0.05, 1.0, 0.02);
  return std::log2(coarse / fine);
}

// Second-order methods: h = 2e-3 s (w h = 0.04), far from both rounding and the stability limit;
// expected p = 2, accepted 1.8 .. 2.2 (a first-order start or a wrong coefficient gives p ~ 1).
TEST(ConvergenceOrder, ZhaiIsSecondOrder) {
  const double p = ObservedOrder(Method("zhai", 0.0), 2e-3);
  EXPECT_NEAR(p, 2.0, 0.2);
}

TEST(ConvergenceOrder, NewmarkIsSecondOrder) {
  const double p = ObservedOrder(Method("newmark", 0.0), 2e-3);
  EXPECT_NEAR(p, 2.0, 0.2);
}

TEST(ConvergenceOrder, GeneralizedAlphaIsSecondOrder) {
  IntegratorOptions o = Method("generalized_alpha", 0.0);
  o.rho_infinity = 0.6;
  const double p = ObservedOrder(o, 2e-3);
  EXPECT_NEAR(p, 2.0, 0.2);
}

// ARKODE ERK of order 4 with fixed steps h = 1e-2 s (w h = 0.2); expected p = 4, accepted 3.7 .. 4.3.
TEST(ConvergenceOrder, ArkodeFixedStepOrder4) {
  IntegratorOptions o = Method("arkode", 0.0);
  o.fixed_step = true;
  o.order = 4;
  const double p = ObservedOrder(o, 1e-2);
  EXPECT_NEAR(p, 4.0, 0.3);
}

// Zhai with psi = phi = 0 is the explicit (first-order) Euler-type scheme for v; the order test
// can tell the difference: p ~ 1 (accepted 0.8 .. 1.2).
TEST(ConvergenceOrder, ZhaiWithoutCorrectionIsFirstOrder) {
  IntegratorOptions o = Method("zhai", 0.0);
  o.psi = 0.0;
  o.phi = 0.0;
  const double p = ObservedOrder(o, 2e-3);
  EXPECT_NEAR(p, 1.0, 0.2);
}

// --- cross-check: Zhai against CVODE on the 2-DOF absorber of seed 002 under a HarmonicForce ------

// Reference: CVODE BDF with rtol 1e-10, atol 1e-14 m (the response is ~1e-5 m). Zhai with
// h = 2e-5 s (w h = 3e-3 at the 25 Hz excitation, 1.8e-3 at the 14 Hz upper mode). Compared over
// 0.4 s (10 excitation periods, through the transient) every 1 ms; tolerance 2e-3 of the peak
// response per coordinate (Zhai's phase error ~ w t (w h)^2 / 12 < 1e-4 rad here).
TEST(CrossCheck, ZhaiAgreesWithCvodeOnAbsorber) {
  const auto model = samples::Absorber();
  IntegratorOptions zhai = Method("zhai", 2e-5);
  IntegratorOptions cvode = Method("cvode", 0.0);
  cvode.rtol = 1e-10;
  cvode.atol = 1e-14;
  auto a = MakeIntegrator(model, zhai);
  auto b = MakeIntegrator(model, cvode);
  State sa = model->MakeState(), sb = model->MakeState();
  a->Initialize(sa);
  b->Initialize(sb);
  VectorX peak = VectorX::Zero(2), error = VectorX::Zero(2);
  for (int i = 1; i <= 400; ++i) {
    const double t = 1e-3 * i;
    a->AdvanceTo(t, sa);
    b->AdvanceTo(t, sb);
    peak = peak.cwiseMax(sb.q.cwiseAbs());
    error = error.cwiseMax((sa.q - sb.q).cwiseAbs());
  }
  // The response is not trivial: the 3200 N load moves the car body by more than 1 micrometre.
  ASSERT_GT(peak[0], 1e-6);
  for (int c = 0; c < 2; ++c)
    EXPECT_LT(error[c], 2e-3 * peak[c]) << model->coordinate_names()[static_cast<size_t>(c)]
                                         << ": max |zhai - cvode| = " << error[c] << " m, peak " << peak[c] << " m";
}

// Generalised-alpha and CVODE sparse (KLU) on the same problem: the implicit fixed-step method
// with h = 1e-4 s against the same reference, tolerance 2e-3 of the peak (w h = 0.016 at 25 Hz:
// phase error ~ w t (w h)^2 / 12 ~ 1.3e-3 rad over 0.4 s).
TEST(CrossCheck, GeneralizedAlphaAgreesWithCvodeSparseOnAbsorber) {
  const auto model = samples::Absorber();
  IntegratorOptions ga = Method("generalized_alpha", 1e-4);
  ga.rho_infinity = 0.9;
  IntegratorOptions cvode = Method("cvode", 0.0);
  cvode.rtol = 1e-10;
  cvode.atol = 1e-14;
  cvode.linear_solver = "sparse";
  auto a = MakeIntegrator(model, ga);
  auto b = MakeIntegrator(model, cvode);
  State sa = model->MakeState(), sb = model->MakeState();
  a->Initialize(sa);
  b->Initialize(sb);
  VectorX peak = VectorX::Zero(2), error = VectorX::Zero(2);
  for (int i = 1; i <= 400; ++i) {
    const double t = 1e-3 * i;
    a->AdvanceTo(t, sa);
    b->AdvanceTo(t, sb);
    peak = peak.cwiseMax(sb.q.cwiseAbs());
    error = error.cwiseMax((sa.q - sb.q).cwiseAbs());
  }
  for (int c = 0; c < 2; ++c) EXPECT_LT(error[c], 2e-3 * peak[c]) << "coordinate " << c;
}

// --- interface contracts -------------------------------------------------------------------------

TEST(IntegratorInterface, UnknownMethodNamesTheField) {
  const auto model = samples::MassSpringDamper(kMass, kStiffness, 0.0);
  try {
    MakeIntegrator(model, Method("runge_kutta", 1e-3));
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'method'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("runge_kutta"), std::string::npos) << e.what();
  }
}

TEST(IntegratorInterface, FixedStepNeedsPositiveStep) {
  const auto model = samples::MassSpringDamper(kMass, kStiffness, 0.0);
  for (const char* m : {"zhai", "newmark", "generalized_alpha"})
    EXPECT_THROW(MakeIntegrator(model, Method(m, 0.0)), ModelError) << m;
}

TEST(IntegratorInterface, FixedStepRejectsOffGridOutputTime) {
  const auto model = samples::MassSpringDamper(kMass, kStiffness, 0.0);
  auto integrator = MakeIntegrator(model, Method("zhai", 1e-3));
  State s = model->MakeState();
  integrator->Initialize(s);
  EXPECT_THROW(integrator->AdvanceTo(1.5e-3, s), ModelError);
}

TEST(IntegratorInterface, ReportsStatistics) {
  const auto model = samples::MassSpringDamper(kMass, kStiffness, 0.0);
  auto integrator = MakeIntegrator(model, Method("zhai", 1e-3));
  State s = model->MakeState();
  s.q[0] = kX0;
  integrator->Initialize(s);
  integrator->AdvanceTo(0.1, s);
  const IntegratorStatistics stats = integrator->Statistics();
  EXPECT_EQ(stats.at("steps"), 100.0);
  EXPECT_EQ(stats.at("rhs_evaluations"), 100.0);  // one evaluation per step
}

}  // namespace
}  // namespace raildyn
