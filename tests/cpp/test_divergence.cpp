// Divergence of a run (issue 14 item 5): a non-finite or runaway state, or a step that takes a
// component out of its range, ends as DivergenceError with the time, the component, the values and
// a hint; ModelError stays for invalid input found before the run.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "raildyn/contact/wheel_rail_contact.hpp"
#include "raildyn/force/constant_force.hpp"
#include "raildyn/integrate/stability.hpp"
#include "raildyn/io/simulation.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

IntegratorOptions Zhai(double step) { return samples::Method("zhai", step); }

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Stability limits on the test equations x'' = -w^2 x (omega h) and x'' = -c x' (c h), against
// closed forms: Zhai's method with psi = phi = 1/2 is stable for omega h <= 2 (Zhai 1996, IJNME
// 39, the stability condition of the scheme) and, for the decay equation, its velocity formula is
// the two-step Adams-Bashforth method, stable for c h < 1; the explicit Newmark predictor with
// beta = 1/4, gamma = 1/2 is the central difference, omega h < 2; classical RK4 is stable on the
// imaginary axis up to 2 sqrt(2) and on the negative real axis up to 2.785293 (the real root of
// 1 - x + x^2/2 - x^3/6 + x^4/24 = 1). Tolerance 1e-6 (bisection to 1e-14).
TEST(StabilityLimits, MatchTheClosedFormsOfEachMethod) {
  const StabilityLimits zhai =
      LimitsOfAmplification([](double w, double c) { return ZhaiAmplification(0.5, 0.5, w, c); });
  EXPECT_NEAR(zhai.oscillation, 2.0, 1e-6);
  EXPECT_NEAR(zhai.decay, 1.0, 1e-6);
  const StabilityLimits newmark =
      LimitsOfAmplification([](double w, double c) { return ExplicitNewmarkAmplification(0.25, 0.5, w, c); });
  EXPECT_NEAR(newmark.oscillation, 2.0, 1e-6);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  a(1, 0) = 0.5;
  a(2, 1) = 0.5;
  a(3, 2) = 1.0;
  const Eigen::VectorXd b = (Eigen::VectorXd(4) << 1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6).finished();
  const StabilityLimits rk4 = LimitsOfSpectralRadius([&](double w, double c) { return RungeKuttaRadius(a, b, w, c); });
  EXPECT_NEAR(rk4.oscillation, 2.0 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(rk4.decay, 2.785293563, 1e-6);
}

// The fastest mode of a fixed-free chain of 3 masses (m = 2 kg, k = 5e4 N/m): the closed form
// omega_3 = 2 sqrt(k/m) sin(5 pi / 14) (sample_models.hpp, Chain); with dampers c = 40 N s/m and no
// springs, the largest eigenvalue of M^-1 C is 4 (c/m) sin^2(5 pi / 14). The last mass moves
// least in the fastest mode of a fixed-free chain; the first or second dominates. Tolerance
// 1e-6 (60 iterations of the power iteration; eigenvalue ratio 0.48).
TEST(FastestMode, PowerIterationFindsTheChainsHighestMode) {
  const double m = 2.0, k = 5e4, c = 40.0;
  const double s = std::sin(5.0 * M_PI / 14.0);
  samples::ChainParams p;
  p.masses = 3;
  p.mass = m;
  p.stiffness = k;
  p.damping = 0.0;
  auto model = samples::Chain(p);
  FastestMode f = EstimateFastestMode(*model, model->MakeState(), {});
  EXPECT_NEAR(f.omega, 2.0 * std::sqrt(k / m) * s, 1e-6 * f.omega);
  EXPECT_EQ(f.rate, 0.0);
  EXPECT_NE(f.omega_coordinate, 2);
  p.stiffness = 0.0;
  p.damping = c;
  model = samples::Chain(p);
  f = EstimateFastestMode(*model, model->MakeState(), {});
  EXPECT_NEAR(f.rate, 4.0 * c / m * s * s, 1e-6 * f.rate);
}

// A stiff spring and Zhai's method at h far beyond its stable step: m = 2 kg, k = 800 N/m
// (omega = 20 rad/s, stable step 2 / omega = 0.1 s), h = 0.5 s. The run stops as a runaway (|z|
// beyond the default limit 1e4 m, before any overflow) with the time, the component, its values
// and the hint naming the stable step (0.1 s to the hint's three digits).
TEST(Divergence, TooLargeAStepGivesTheStableStepInTheHint) {
  const double h = 0.5;
  const auto model = samples::MassSpringDamper(2.0, 800.0, 0.0);
  RunOptions run;
  run.t_end = 1e4;
  run.output_interval = h;
  run.chunk_size = 4096;
  Simulation sim(model, MakeIntegrator(model, Zhai(h)),
                 ResolveSensors(*model, {{"z", "coordinate", "mass.z", ""}}), run);
  State state = model->MakeState();
  state.q[0] = 0.01;
  std::vector<double> delivered;
  try {
    sim.Run(state, [&](const double* t, const double*, int n, int) { delivered.insert(delivered.end(), t, t + n); },
            nullptr);
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.component(), "mass");
    EXPECT_GT(e.time(), 0.0);
    EXPECT_TRUE(Contains(e.detail(), "runaway state")) << e.what();
    ASSERT_EQ(e.state().size(), 2u);
    EXPECT_EQ(e.state()[0].name, "mass.z");
    EXPECT_EQ(e.state()[1].name, "mass.z.velocity");
    EXPECT_GE(std::max(std::abs(e.state()[0].value), std::abs(e.state()[1].value)), 1e4);
    EXPECT_TRUE(std::isfinite(e.state()[0].value) && std::isfinite(e.state()[1].value));
    EXPECT_TRUE(Contains(e.hint(), "above the stable step of the zhai method, about 0.1 s")) << e.hint();
    EXPECT_TRUE(Contains(e.hint(), "mass.z")) << e.hint();
    EXPECT_TRUE(Contains(e.what(), "hint: h = 0.5 s")) << e.what();
    // every sample before the failure was handed over first
    ASSERT_FALSE(delivered.empty());
    EXPECT_NEAR(delivered.back(), e.time() - h, 1e-9);
  }
}

// A wheel-rail contact on a flat table: tread contact at angle 0 from -6 to 6 mm (no lateral
// restoring force), Hertz C = 4e-8 m N^(-2/3), a1 = b1 = 1.3e-4 m N^(-1/3), no friction. The
// wheelset (y, z) rests on rigid rails (ground markers); a constant lateral force F pushes it, so
// y = F t^2 / (2 m) exactly.
struct ContactModel {
  std::shared_ptr<const Model> model;
  double rest_z = 0.0;  // the static penetration of the two contacts carrying the weight [m]
};

ContactModel WheelsetOnFlatTable(double lateral_force) {
  const double mass = 1800.0, g = 9.81, compliance = 4e-8;
  ModelBuilder b(g);
  const BodyIndex ws = b.AddBody(Body("ws", mass, Matrix3::Identity() * 1000.0, {"y", "z"}, Vector3::Zero()));
  const MarkerIndex axle = b.AddMarker("axle", ws, Vector3::Zero());
  for (int side : {1, -1}) {
    const std::string name = side > 0 ? "right" : "left";
    const MarkerIndex rail = b.AddGroundMarker("rail_" + name, Vector3(0.0, 0.75 * side, 0.0));
    WheelRailContactParams p;
    p.side = side;
    p.speed = 20.0;
    p.nominal_radius = 0.46;
    p.friction = 0.0;  // no creep force: the push alone moves the wheelset
    for (int i = 0; i <= 12; ++i) {
      p.table.y.push_back(-0.006 + 1e-3 * i);
      p.table.arm.push_back(0.75 * side);
      p.table.radius.push_back(0.46);
      p.table.angle.push_back(0.0);
      p.table.roll0.push_back(0.0);
      p.table.drop0.push_back(0.0);
      p.table.compliance.push_back(compliance);
      p.table.a1.push_back(1.3e-4);
      p.table.b1.push_back(1.3e-4);
      p.table.rail_u.push_back(0.0);
    }
    b.AddForceElement(std::make_shared<WheelRailContact>("contact_" + name, std::vector<MarkerIndex>{rail, axle}, p));
  }
  Vector6 push = Vector6::Zero();
  push[1] = lateral_force;
  b.AddForceElement(std::make_shared<ConstantForce>("push", axle, push));
  // per wheel N = m g / 2 at the penetration C N^(2/3)
  return {b.Finalize(), compliance * std::pow(0.5 * mass * g, 2.0 / 3.0)};
}

// A wheelset leaving its contact table during a run is a divergence (component: the contact, its
// shift among the values, a hint); the same shift at the start is invalid input (ModelError).
TEST(Divergence, ContactTableExitInARunIsADivergenceAtTheStartAModelError) {
  const ContactModel cm = WheelsetOnFlatTable(5e3);  // 5 kN: y = F t^2 / (2 m) leaves 6 mm at 0.065 s
  const Model& model = *cm.model;
  RunOptions run;
  run.t_end = 1.0;
  run.output_interval = 1e-3;
  auto sensors = ResolveSensors(model, {{"y", "coordinate", "ws.y", ""}});
  State state = model.MakeState();
  state.q[model.FindCoordinate("ws.z")] = cm.rest_z;
  {
    Simulation sim(cm.model, MakeIntegrator(cm.model, Zhai(1e-4)), sensors, run);
    State s = state;
    try {
      sim.Run(s, nullptr, nullptr);
      FAIL() << "no DivergenceError";
    } catch (const DivergenceError& e) {
      EXPECT_TRUE(e.component() == "contact_right" || e.component() == "contact_left") << e.what();
      EXPECT_NEAR(e.time(), std::sqrt(2.0 * 1800.0 * 0.006 / 5e3), 2e-3);
      EXPECT_TRUE(Contains(e.detail(), "outside its contact table")) << e.what();
      ASSERT_FALSE(e.state().empty());
      EXPECT_GT(std::abs(e.state()[0].value), 0.006);
      EXPECT_FALSE(e.hint().empty());
    }
  }
  Simulation sim(cm.model, MakeIntegrator(cm.model, Zhai(1e-4)), sensors, run);
  State s = state;
  s.q[model.FindCoordinate("ws.y")] = 0.01;
  try {
    sim.Run(s, nullptr, nullptr);
    FAIL() << "no ModelError";
  } catch (const DivergenceError& e) {
    FAIL() << "a start outside the table is invalid input, not a divergence: " << e.what();
  } catch (const ModelError& e) {
    EXPECT_TRUE(Contains(e.what(), "lateral shift 10 mm is outside its contact table")) << e.what();
  }
}

// An implicit method has no stable-step limit: the hint says so and points at the component. The
// wheelset pushed off its table (above) with Newmark's trapezoidal rule.
TEST(Divergence, ImplicitMethodsHintAtTheModelNotTheStep) {
  const ContactModel cm = WheelsetOnFlatTable(5e3);
  IntegratorOptions o;
  o.method = "newmark";
  o.step = 1e-4;
  RunOptions run;
  run.t_end = 1.0;
  run.output_interval = 1e-3;
  Simulation sim(cm.model, MakeIntegrator(cm.model, o), ResolveSensors(*cm.model, {{"y", "coordinate", "ws.y", ""}}),
                 run);
  State state = cm.model->MakeState();
  state.q[cm.model->FindCoordinate("ws.z")] = cm.rest_z;
  try {
    sim.Run(state, nullptr, nullptr);
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_TRUE(Contains(e.hint(), "newmark method is unconditionally stable")) << e.hint();
    EXPECT_TRUE(Contains(e.hint(), "'" + e.component() + "'")) << e.hint();
  }
}

// A finite but overflowing state (z = 1e250 m: (z / C)^1.5 overflows) gives a non-finite normal
// force; the contact reports it (StateRangeError, a ModelError outside a run) naming itself and
// its values, and never hands a/b = inf / inf to the creep law (whose message would be "Kalker
// coefficients: field 'a_over_b' = -nan").
TEST(Divergence, NonFiniteContactInputNeverReachesTheCreepLaw) {
  const ContactModel cm = WheelsetOnFlatTable(0.0);
  const Model& model = *cm.model;
  State state = model.MakeState();
  state.q[model.FindCoordinate("ws.z")] = 1e250;
  Workspace ws = model.MakeWorkspace();
  try {
    Evaluate(model, state, ws, EvaluationScope::kDynamics);
    FAIL() << "no StateRangeError";
  } catch (const StateRangeError& e) {
    EXPECT_EQ(e.component(), "contact_right");
    EXPECT_TRUE(Contains(e.what(), "non-finite contact input")) << e.what();
    EXPECT_FALSE(Contains(e.what(), "Kalker")) << e.what();
    bool normal = false;
    for (const StateValue& v : e.state()) normal = normal || (v.name == "contact_right.N" && std::isinf(v.value));
    EXPECT_TRUE(normal);
  }
}

// In a run without the runaway limit (divergence_limit = inf), a stiff spring (1e10 N/m on the
// 1800 kg wheelset: omega = 2357 rad/s) with h = 1e-3 s (omega h = 2.4 > 2) grows until the
// contact's normal force overflows: DivergenceError naming the contact, not a ModelError.
TEST(Divergence, OverflowAtTheContactInARunIsADivergence) {
  const double mass = 1800.0;
  ModelBuilder b(9.81);
  const BodyIndex body = b.AddBody(Body("ws", mass, Matrix3::Identity() * 1000.0, {"z"}, Vector3::Zero()));
  const MarkerIndex axle = b.AddMarker("axle", body, Vector3::Zero());
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  b.AddForceElement(std::make_shared<SpringDamper>("stiff", ground, axle, samples::VerticalSpringDamper(1e10, 0.0)));
  const MarkerIndex rail = b.AddGroundMarker("rail", Vector3(0.0, 0.75, 0.0));
  b.AddForceElement(samples::FlatContact("contact", rail, axle, 20.0));
  const auto model = b.Finalize();
  IntegratorOptions o = Zhai(1e-3);
  o.divergence_limit = std::numeric_limits<double>::infinity();
  RunOptions run;
  run.t_end = 1.0;
  run.output_interval = 1e-3;
  Simulation sim(model, MakeIntegrator(model, o), ResolveSensors(*model, {{"z", "coordinate", "ws.z", ""}}), run);
  State state = model->MakeState();
  state.q[0] = 1e-4;
  try {
    sim.Run(state, nullptr, nullptr);
    FAIL() << "no DivergenceError";
  } catch (const DivergenceError& e) {
    EXPECT_EQ(e.component(), "contact") << e.what();
    EXPECT_TRUE(Contains(e.detail(), "non-finite contact input")) << e.what();
    EXPECT_TRUE(Contains(e.hint(), "above the stable step")) << e.hint();
  }
}

}  // namespace
}  // namespace raildyn
