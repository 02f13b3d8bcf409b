// One travel per model (issue 14 item 6): every moving marker and wheel-rail contact reads the
// model's travel; speeds given to them must agree, else Finalize names both and both speeds.
// And the constant-force element.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "raildyn/contact/wheel_rail_contact.hpp"
#include "raildyn/force/constant_force.hpp"
#include "raildyn/integrate/equilibrium.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"
#include "raildyn/model/model_builder.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

using samples::FlatContact;

// A 1 m beam line of two nodes (w, psi each; no stiffness: only the marker kinematics matter).
Structure Beam() {
  BeamLine line;
  line.x = Eigen::Vector2d(0.0, 1.0);
  line.phi = Eigen::VectorXd::Zero(1);
  line.stride = 2;
  using Sparse = Structure::Sparse;
  return Structure("beam", {"w0", "psi0", "w1", "psi1"}, VectorX::Ones(4), Sparse(4, 4), Sparse(4, 4), {}, line);
}

struct Wheelset {
  ModelBuilder builder{9.81};
  MarkerIndex axle, rail;
};

void AddWheelset(Wheelset& w) {
  const BodyIndex ws = w.builder.AddBody(Body("ws", 1800.0, Matrix3::Identity() * 1000.0, {"y", "z"}, Vector3::Zero()));
  w.axle = w.builder.AddMarker("axle", ws, Vector3::Zero());
  w.rail = w.builder.AddGroundMarker("rail", Vector3(0.0, 0.75, 0.0));
}

// Two contacts at 20 and 25 m/s would compute creepages for two different speeds: refused, the
// message names both contacts and both speeds.
TEST(Travel, ContactsAtDifferentSpeedsAreRefusedNamingBoth) {
  Wheelset w;
  AddWheelset(w);
  w.builder.AddForceElement(FlatContact("front", w.rail, w.axle, 20.0));
  w.builder.AddForceElement(FlatContact("rear", w.rail, w.axle, 25.0));
  try {
    w.builder.Finalize();
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(Contains(m, "'rear'") && Contains(m, "25 m/s")) << m;
    EXPECT_TRUE(Contains(m, "'front'") && Contains(m, "20 m/s")) << m;
  }
}

// A moving marker (a rail point) at 10 m/s and a contact at 20 m/s disagree; SetSpeed(20) and a
// profile starting at 15 m/s disagree with the contact too.
TEST(Travel, MovingMarkersAndSetSpeedMustAgreeWithTheContacts) {
  {
    ModelBuilder b(0.0);
    const StructureIndex beam = b.AddStructure(Beam());
    const BodyIndex ws = b.AddBody(samples::VerticalMass("ws", 1800.0));
    const MarkerIndex axle = b.AddMarker("axle", ws, Vector3::Zero());
    const MarkerIndex point = b.AddMovingMarker("rail_point", beam, 0.5, 10.0);
    b.AddForceElement(FlatContact("contact", point, axle, 20.0));
    try {
      b.Finalize();
      FAIL() << "no ModelError";
    } catch (const ModelError& e) {
      EXPECT_TRUE(Contains(e.what(), "moving marker 'rail_point'") && Contains(e.what(), "10 m/s")) << e.what();
      EXPECT_TRUE(Contains(e.what(), "'contact'") && Contains(e.what(), "20 m/s")) << e.what();
    }
  }
  {
    Wheelset w;
    AddWheelset(w);
    w.builder.SetSpeed(15.0);
    w.builder.AddForceElement(FlatContact("contact", w.rail, w.axle, 20.0));
    EXPECT_THROW(w.builder.Finalize(), ModelError);
  }
  {
    Wheelset w;
    AddWheelset(w);
    w.builder.SetTravel(TravelProfile({0.0, 100.0}, {15.0, 10.0}), {});
    w.builder.AddForceElement(FlatContact("contact", w.rail, w.axle, 20.0));
    EXPECT_THROW(w.builder.Finalize(), ModelError);
  }
  {  // the profile's first speed is the one a constant speed must match
    Wheelset w;
    AddWheelset(w);
    w.builder.SetTravel(TravelProfile({0.0, 100.0}, {20.0, 10.0}), {});
    w.builder.AddForceElement(FlatContact("contact", w.rail, w.axle, 20.0));
    EXPECT_NO_THROW(w.builder.Finalize());
  }
  {  // one travel per model
    Wheelset w;
    AddWheelset(w);
    w.builder.SetSpeed(15.0);
    EXPECT_THROW(w.builder.SetSpeed(16.0), ModelError);
  }
}

// Elements given no speed read the model's: after SetSpeed(V) the contact's distance output is
// distance0 + V t and a moving marker given no speed is at x0 + V t (its vertical displacement on
// the beam displaced by the linear field w(x) = x, which the beam's interpolation reproduces
// exactly: 0.5 + V t; its velocity, the convective V dw/dx = V). A contact in a model without
// any travel speed is refused.
TEST(Travel, ElementsWithoutASpeedFollowTheModelsTravel) {
  const double v = 12.5, t = 0.02;
  ModelBuilder b(0.0);
  const StructureIndex beam = b.AddStructure(Beam());
  const BodyIndex ws = b.AddBody(samples::VerticalMass("ws", 1800.0));
  const MarkerIndex axle = b.AddMarker("axle", ws, Vector3::Zero());
  const MarkerIndex point = b.AddMovingMarker("rail_point", beam, 0.5);
  b.AddForceElement(FlatContact("contact", point, axle, 0.0));
  b.SetSpeed(v);
  const auto model = b.Finalize();
  EXPECT_TRUE(model->travel()->constant());
  EXPECT_DOUBLE_EQ(model->TravelSpeed(t), v);
  State state = model->MakeState();
  state.time = t;
  const int w0 = model->structure_offset(beam);
  state.q.segment(w0, 4) << 0.0, 1.0, 1.0, 1.0;  // w = x, psi = dw/dx = 1
  Workspace ws_ = model->MakeWorkspace();
  CalcMarkerKinematics(*model, state, ws_);
  CalcForceElements(*model, state, ws_, EvaluationScope::kAll);
  const ForceElementIndex c = model->FindForceElement("contact");
  const auto& names = model->force_element(c).output_names();
  const int distance = static_cast<int>(std::find(names.begin(), names.end(), "distance") - names.begin());
  EXPECT_DOUBLE_EQ(ws_.element_outputs[model->element_output_offset(c) + distance], v * t);
  const MarkerKinematics& k = ws_.marker_kinematics[static_cast<size_t>(point.value())];
  EXPECT_NEAR(k.displacement[2], 0.5 + v * t, 1e-12);
  EXPECT_NEAR(k.velocity[2], v, 1e-12);

  Wheelset w;
  AddWheelset(w);
  w.builder.AddForceElement(FlatContact("contact", w.rail, w.axle, 0.0));
  try {
    w.builder.Finalize();
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_TRUE(Contains(e.what(), "'contact'") && Contains(e.what(), "speed > 0")) << e.what();
  }
}

// ConstantForce: a mass on a spring (k = 1e5 N/m) under F = 2500 N along z settles at F / k
// (equilibrium, 1e-9 relative); its output is F, its potential energy -F z, its power 0; on a
// body marker it is assembled into the preload (no evaluation per step); a non-finite entry is
// refused naming the field.
TEST(ConstantForce, StaticDeflectionEnergyAndErrors) {
  const double k = 1e5, f = 2500.0;
  ModelBuilder b(0.0);
  const BodyIndex body = b.AddBody(samples::VerticalMass("mass", 10.0));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  const MarkerIndex cg = b.AddMarker("mass_cg", body, Vector3::Zero());
  b.AddForceElement(std::make_shared<SpringDamper>("spring", ground, cg, samples::VerticalSpringDamper(k, 0.0)));
  Vector6 w = Vector6::Zero();
  w[2] = f;
  b.AddForceElement(std::make_shared<ConstantForce>("load", cg, w));
  const auto model = b.Finalize();
  const ForceElementIndex load = model->FindForceElement("load");
  EXPECT_EQ(model->linear_forces().assembled[static_cast<size_t>(load.value())], 1);
  const EquilibriumResult eq = SolveEquilibrium(model, model->MakeState(), EquilibriumOptions{});
  EXPECT_NEAR(eq.state.q[0], f / k, 1e-9 * f / k);
  Workspace ws = model->MakeWorkspace();
  State s = model->MakeState();
  s.q[0] = 0.01;
  CalcMarkerKinematics(*model, s, ws);
  const ElementInput in = GatherElementInput(*model, load, s, ws);
  EXPECT_DOUBLE_EQ(model->force_element(load).CalcPotentialEnergy(in), -f * 0.01);
  EXPECT_EQ(model->force_element(load).CalcPower(in), 0.0);
  CalcForceElements(*model, s, ws, EvaluationScope::kAll);
  EXPECT_EQ(ws.element_outputs[model->element_output_offset(load) + 2], f);
  w[4] = std::nan("");
  try {
    ConstantForce("bad", cg, w);
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_TRUE(Contains(e.what(), "constant force 'bad': field 'wrench.my'")) << e.what();
  }
}

}  // namespace
}  // namespace raildyn
