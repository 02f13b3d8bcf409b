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

#include "raildyn/force/harmonic_force.hpp"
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

// Tolerances, from the leading error term of each method (observed errors in brackets):
//  - fixed-step second order, h = 1e-3 s (w h = 0.02): the trapezoidal rule's phase error after
//    t is w t (w h)^2 / 12 = 1.3e-3 rad at 2 s; tolerance 3e-3 of the amplitude for Newmark,
//    generalised-alpha and Zhai [1.3e-3, 1.4e-3, 6.6e-4]. A first-order scheme, with an error
//    ~ (w h) w t / 2 = 0.4, fails it by two orders of magnitude.
//  - ARKODE ERK4, fixed h = 1e-3 s: (w h)^4 w t / 120 = 5.3e-8; tolerance 2e-7 [5.2e-8].
//  - adaptive ARKODE and CVODE with rtol 1e-8, atol 1e-12 m: global error <= ~100 rtol;
//    tolerance 1e-6 for ARKODE [1.5e-8] and 1e-5 for CVODE (BDF, order <= 5) [2.1e-6].
std::vector<MethodCase> Cases() {
  std::vector<MethodCase> cases;
  cases.push_back({"zhai", Method("zhai", 1e-3), 3e-3});
  cases.push_back({"newmark", Method("newmark", 1e-3), 3e-3});
  cases.push_back({"generalized_alpha", Method("generalized_alpha", 1e-3), 3e-3});
  IntegratorOptions ark = Method("arkode", 0.0);
  ark.rtol = 1e-8;
  ark.atol = 1e-12;
  cases.push_back({"arkode_adaptive", ark, 1e-6});
  IntegratorOptions ark_fixed = Method("arkode", 1e-3);
  ark_fixed.fixed_step = true;
  cases.push_back({"arkode_fixed_step", ark_fixed, 2e-7});
  IntegratorOptions cv = Method("cvode", 0.0);
  cv.rtol = 1e-8;
  cv.atol = 1e-12;
  cv.linear_solver = "dense";
  cases.push_back({"cvode_dense", cv, 1e-5});
  cv.linear_solver = "sparse";
  cases.push_back({"cvode_sparse", cv, 1e-5});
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

// --- free fall: constant acceleration ----------------------------------------------------------

// Reference: a free body under gravity only, z(t) = g t^2 / 2, v = g t. Every fixed-step method
// here integrates a constant acceleration exactly (Zhai: q_{n+1} = q_n + h v_n + a h^2 / 2 for
// any psi, including the start step; Newmark and generalised-alpha: constant a; RK4: polynomial
// of degree <= 4). Tolerance: rounding, 1e-12 of g t^2 / 2 after 1000 steps of 1 ms.
TEST(FreeFall, FixedStepMethodsAreExactForConstantAcceleration) {
  const double g = 9.81;
  ModelBuilder b(g);
  b.AddBody(samples::VerticalMass("mass", 3.0));
  const auto model = b.Finalize();
  IntegratorOptions ark = Method("arkode", 1e-3);
  ark.fixed_step = true;
  for (const IntegratorOptions& o : {Method("zhai", 1e-3), Method("newmark", 1e-3), Method("generalized_alpha", 1e-3), ark}) {
    auto integrator = MakeIntegrator(model, o);
    State s = model->MakeState();
    integrator->Initialize(s);
    for (double t : {1e-3, 2e-3, 0.5, 1.0}) {
      integrator->AdvanceTo(t, s);
      EXPECT_NEAR(s.q[0], 0.5 * g * t * t, 1e-12 * 0.5 * g) << o.method << " at t = " << t;
      EXPECT_NEAR(s.v[0], g * t, 1e-12 * g) << o.method << " at t = " << t;
    }
  }
}

// --- energy: Newmark's trapezoidal rule (beta = 1/4, gamma = 1/2) on a linear system ----------

// Reference: for a linear undamped system the trapezoidal rule conserves E = (m v^2 + k q^2) / 2
// exactly (integrator.hpp: "energy-conserving for linear systems"); generalised-alpha with
// rho_infinity = 1 reduces to it. 2000 steps of h = 1e-3 s; tolerance 1e-10 relative (the Newton
// iteration converges to rounding on a linear problem). Any other beta (e.g. 0.3) lets E
// oscillate by ~(beta - 1/4) (w h)^2 = 2e-5 and fails.
TEST(Energy, TrapezoidalRuleConservesEnergyOfLinearSystem) {
  const auto model = samples::MassSpringDamper(kMass, kStiffness, 0.0);
  IntegratorOptions ga = Method("generalized_alpha", 1e-3);
  ga.rho_infinity = 1.0;
  for (const IntegratorOptions& o : {Method("newmark", 1e-3), ga}) {
    auto integrator = MakeIntegrator(model, o);
    State s = model->MakeState();
    s.q[0] = kX0;
    s.v[0] = kV0;
    const double e0 = 0.5 * (kMass * kV0 * kV0 + kStiffness * kX0 * kX0);
    integrator->Initialize(s);
    double worst = 0.0;
    for (int i = 1; i <= 2000; ++i) {
      integrator->AdvanceTo(1e-3 * i, s);
      const double e = 0.5 * (kMass * s.v[0] * s.v[0] + kStiffness * s.q[0] * s.q[0]);
      worst = std::max(worst, std::abs(e - e0) / e0);
    }
    EXPECT_LT(worst, 1e-10) << o.method;
  }
}

// --- forced vibration: HarmonicForce against the closed form ------------------------------------

// Reference: m x'' + c x' + k x = F0 sin(W t) from rest. x = x_p + x_h with the steady state
//   x_p = X sin(W t - phi),  X = F0 / sqrt((k - m W^2)^2 + (c W)^2),  phi = atan2(c W, k - m W^2),
// and x_h the free vibration (ClosedForm) with x_h(0) = -x_p(0), x_h'(0) = -x_p'(0).
// m = 2 kg, k = 800 N/m, zeta = 5 %, F0 = 3200 N at 25 Hz (the seed 002 fan load; W = 157 rad/s,
// well above w = 20 rad/s). CVODE with rtol 1e-10, atol 1e-14 m over 1 s every 1 ms;
// tolerance 1e-6 of X + the transient amplitude (observed ~1e-8).
TEST(ForcedVibration, HarmonicForceMatchesClosedForm) {
  const double zeta = 0.05, f0 = 3200.0, freq = 25.0;
  const double w = Omega(), W = 2.0 * M_PI * freq, c = DampingFor(zeta);
  const double X = f0 / std::hypot(kStiffness - kMass * W * W, c * W);
  const double phi = std::atan2(c * W, kStiffness - kMass * W * W);
  const double xh0 = -X * std::sin(-phi), vh0 = -X * W * std::cos(-phi);
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  auto exact = [&](double t) {
    const double xh = std::exp(-zeta * w * t) * (xh0 * std::cos(wd * t) + (vh0 + zeta * w * xh0) / wd * std::sin(wd * t));
    return X * std::sin(W * t - phi) + xh;
  };
  ModelBuilder b(0.0);
  const BodyIndex body = b.AddBody(samples::VerticalMass("mass", kMass));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  const MarkerIndex cg = b.AddMarker("mass_cg", body, Vector3::Zero());
  b.AddForceElement(std::make_shared<SpringDamper>("spring", ground, cg, samples::VerticalSpringDamper(kStiffness, c)));
  HarmonicForceParams load;
  load.amplitude[2] = f0;
  load.frequency = freq;
  b.AddForceElement(std::make_shared<HarmonicForce>("fan_excitation", cg, load));
  const auto model = b.Finalize();

  IntegratorOptions o = Method("cvode", 0.0);
  o.rtol = 1e-10;
  o.atol = 1e-14;
  auto integrator = MakeIntegrator(model, o);
  State s = model->MakeState();
  integrator->Initialize(s);
  const double scale = X + std::hypot(xh0, vh0 / w);
  double error = 0.0;
  for (int i = 1; i <= 1000; ++i) {
    const double t = 1e-3 * i;
    integrator->AdvanceTo(t, s);
    error = std::max(error, std::abs(s.q[0] - exact(t)));
  }
  EXPECT_LT(error, 1e-6 * scale) << "max error " << error << " m, scale " << scale << " m";
}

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

// Zhai with psi = phi = 0 is first order (v_{n+1} = v_n + h a_n, explicit Euler): a check that
// the order measurement can tell the difference, p ~ 1 (accepted 0.8 .. 1.2) [observed 1.07].
TEST(ConvergenceOrder, ZhaiWithoutCorrectionIsFirstOrder) {
  IntegratorOptions o = Method("zhai", 0.0);
  o.psi = 0.0;
  o.phi = 0.0;
  const double p = ObservedOrder(o, 2e-3);
  EXPECT_NEAR(p, 1.0, 0.2);
}

// --- cross-check: Zhai against CVODE on the 2-DOF absorber of seed 002 under a HarmonicForce ------

// Reference: CVODE BDF with rtol 1e-10, atol 1e-14 m (the response is ~1e-5 m; against
// rtol 1e-12 it differs by 2e-8 of the peak). Fixed-step methods with h = 1e-4 s. Compared over
// 0.4 s (10 excitation periods, through the free transient of the two modes at 9.0 and 13.8 Hz)
// every 1 ms. Tolerance 5e-4 of the peak response per coordinate: the phase error of the free
// transient, w t (w h)^2 / 12 = 2.3e-4 at 14 Hz, with a factor 2 [observed: Zhai 3.9e-5,
// generalised-alpha 6.4e-5]. The forced part at 25 Hz (w h = 0.016) does not accumulate phase.
void ExpectAgreesWithCvodeOnAbsorber(const IntegratorOptions& method, const std::string& linear_solver) {
  const auto model = samples::Absorber();
  IntegratorOptions cvode = Method("cvode", 0.0);
  cvode.rtol = 1e-10;
  cvode.atol = 1e-14;
  cvode.linear_solver = linear_solver;
  auto a = MakeIntegrator(model, method);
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
  // The response is not trivial: the 3200 N load moves the car body by more than 10 micrometres
  // (quasi-static F0 / k1 = 18 micrometres, reduced by the absorber and inertia at 25 Hz).
  ASSERT_GT(peak[0], 1e-5);
  ASSERT_GT(peak[1], 1e-5);
  for (int c = 0; c < 2; ++c)
    EXPECT_LT(error[c], 5e-4 * peak[c]) << model->coordinate_names()[static_cast<size_t>(c)]
                                         << ": max |" << method.method << " - cvode| = " << error[c]
                                         << " m, peak " << peak[c] << " m";
}

TEST(CrossCheck, ZhaiAgreesWithCvodeOnAbsorber) {
  ExpectAgreesWithCvodeOnAbsorber(Method("zhai", 1e-4), "dense");
}

TEST(CrossCheck, GeneralizedAlphaAgreesWithCvodeSparseOnAbsorber) {
  IntegratorOptions ga = Method("generalized_alpha", 1e-4);
  ga.rho_infinity = 0.9;
  ExpectAgreesWithCvodeOnAbsorber(ga, "sparse");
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
