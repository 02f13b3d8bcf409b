#pragma once
/// @file
/// Sample models shared by the C++ unit tests and the benchmark programs (as Pinocchio's
/// multibody/sample-models.hpp): small models whose answers are known in closed form.
///
/// Naming (so tests and benchmarks can address channels by name):
///   ground marker        "ground"
///   body i               "mass_<i>" (chain), "mass" (single), "carbody"/"equipment" (absorber)
///   marker at a body cg  "<body>_cg"
///   spring-damper        "spring_<i>" (chain: into mass_i), "spring" (single)
/// All motion is vertical (dof "z", track axes: z downward); gravity acts along +z.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "raildyn/body/body.hpp"
#include "raildyn/body/structure.hpp"
#include "raildyn/contact/wheel_rail_contact.hpp"
#include "raildyn/force/harmonic_force.hpp"
#include "raildyn/force/spring_damper.hpp"
#include "raildyn/integrate/integrator.hpp"
#include "raildyn/model/model_builder.hpp"

namespace raildyn::samples {

/// Spring-damper parameters acting along z only: stiffness k [N/m], damping c [N s/m].
/// The integrator `method` at the fixed step `step`, the other options their defaults.
inline IntegratorOptions Method(const std::string& method, double step) {
  IntegratorOptions o;
  o.method = method;
  o.step = step;
  return o;
}

inline SpringDamperParams VerticalSpringDamper(double stiffness, double damping) {
  SpringDamperParams p;
  p.stiffness[2] = stiffness;
  p.damping[2] = damping;
  return p;
}

/// A point mass that moves along z only, its centre of gravity at `position` [m].
inline Body VerticalMass(const std::string& name, double mass, const Vector3& position = Vector3::Zero()) {
  return Body(name, mass, Matrix3::Identity(), {"z"}, position);
}

/// Single mass-spring-damper on ground: body "mass" (1 dof "mass.z"), marker "mass_cg",
/// spring-damper "spring" from ground marker "ground" (i) to "mass_cg" (j).
///   m z'' + c z' + k z = m g,  omega = sqrt(k/m), zeta = c / (2 sqrt(k m)).
/// Gravity is off unless given (g [m/s^2] along +z, static deflection m g / k).
inline std::shared_ptr<const Model> MassSpringDamper(double mass, double stiffness, double damping,
                                                     double gravity = 0.0) {
  ModelBuilder b(gravity);
  const BodyIndex body = b.AddBody(VerticalMass("mass", mass));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3(0.0, 0.0, -1.0));
  const MarkerIndex cg = b.AddMarker("mass_cg", body, Vector3::Zero());
  b.AddForceElement(std::make_shared<SpringDamper>("spring", ground, cg,
                                                   VerticalSpringDamper(stiffness, damping)));
  return b.Finalize();
}

struct ChainParams {
  int masses = 10;         ///< N
  double mass = 1.0;       ///< m of every body [kg]
  double stiffness = 1e4;  ///< k of every spring [N/m]
  double damping = 0.0;    ///< c of every spring [N s/m]
  double gravity = 0.0;    ///< [m/s^2]
};

/// Fixed-free chain of N equal masses: ground --spring_0-- mass_0 --spring_1-- mass_1 ... mass_{N-1}.
/// Coordinates "mass_<i>.z" in chain order; K = k * tridiag(-1, 2, -1) with K(N-1, N-1) = k.
/// Undamped eigenfrequencies: omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2N + 1))), j = 1..N.
inline std::shared_ptr<const Model> Chain(const ChainParams& p) {
  ModelBuilder b(p.gravity);
  MarkerIndex previous = b.AddGroundMarker("ground", Vector3::Zero());
  for (int i = 0; i < p.masses; ++i) {
    const std::string name = "mass_" + std::to_string(i);
    const BodyIndex body = b.AddBody(VerticalMass(name, p.mass, Vector3(0.0, 0.0, -1.0 - i)));
    const MarkerIndex cg = b.AddMarker(name + "_cg", body, Vector3::Zero());
    b.AddForceElement(std::make_shared<SpringDamper>("spring_" + std::to_string(i), previous, cg,
                                                     VerticalSpringDamper(p.stiffness, p.damping)));
    previous = cg;
  }
  return b.Finalize();
}

/// The 2-DOF main system with a dynamic vibration absorber of seed 002 (under-chassis equipment
/// as a DVA, "Study on Vibration Reduction Design of Suspended Equipment of High Speed Railway
/// Vehicles", eqs. (1)-(2) and Tab. 3):
///   m1 x1'' + k1 x1 + c2 (x1' - x2') + k2 (x1 - x2) = F0 sin(2 pi f t)
///   m2 x2'' = k2 (x1 - x2) + c2 (x1' - x2')
/// Defaults: car body m1 = 32650 kg whose first vertical bending (11.625 Hz) is the main system,
/// k1 = m1 (2 pi 11.625)^2; equipment m2 = 6400 kg on rubber k2 = 28550 N/mm (tuned 10.63 Hz),
/// c2 = 2 xi sqrt(k2 m2) with the natural-rubber damping ratio xi = 0.06 (seed section 4);
/// cooling-fan excitation F0 = 3200 N at 25 Hz on the main mass (eq. (1)).
/// Bodies "carbody", "equipment"; elements "carbody_support" (k1), "equipment_mount" (k2, c2),
/// "fan_excitation" (harmonic force, only if `excitation`).
struct AbsorberParams {
  double m1 = 32650.0;
  double k1 = 32650.0 * (2.0 * M_PI * 11.625) * (2.0 * M_PI * 11.625);
  double m2 = 6400.0;
  double k2 = 28550e3;
  double damping_ratio = 0.06;  ///< xi of the absorber, c2 = 2 xi sqrt(k2 m2)
  bool excitation = true;
  double force_amplitude = 3200.0;    ///< F0 [N]
  double force_frequency = 25.0;      ///< [Hz]
  double c2() const { return 2.0 * damping_ratio * std::sqrt(k2 * m2); }
};

inline std::shared_ptr<const Model> Absorber(const AbsorberParams& p = {}) {
  ModelBuilder b(0.0);
  const BodyIndex main = b.AddBody(VerticalMass("carbody", p.m1, Vector3(0.0, 0.0, -2.0)));
  const BodyIndex absorber = b.AddBody(VerticalMass("equipment", p.m2, Vector3(0.0, 0.0, -1.0)));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  const MarkerIndex main_cg = b.AddMarker("carbody_cg", main, Vector3::Zero());
  const MarkerIndex absorber_cg = b.AddMarker("equipment_cg", absorber, Vector3::Zero());
  b.AddForceElement(std::make_shared<SpringDamper>("carbody_support", ground, main_cg,
                                                   VerticalSpringDamper(p.k1, 0.0)));
  b.AddForceElement(std::make_shared<SpringDamper>("equipment_mount", main_cg, absorber_cg,
                                                   VerticalSpringDamper(p.k2, p.c2())));
  if (p.excitation) {
    HarmonicForceParams f;
    f.amplitude[2] = p.force_amplitude;
    f.frequency = p.force_frequency;
    b.AddForceElement(std::make_shared<HarmonicForce>("fan_excitation", main_cg, f));
  }
  return b.Finalize();
}

/// A wheel-rail contact on a flat table (no contact angle, no drop, radius 0.46 m, arm 0.75 m,
/// constant compliance and ellipse over -6 to 6 mm of shift) between `rail` (i) and `axle` (j)
/// at `speed` [m/s] (0: the model's travel).
inline std::shared_ptr<WheelRailContact> FlatContact(const std::string& name, MarkerIndex rail, MarkerIndex axle,
                                                     double speed) {
  WheelRailContactParams p;
  p.speed = speed;
  p.table.y = {-0.006, 0.0, 0.006};
  p.table.arm = {0.75, 0.75, 0.75};
  p.table.radius = {0.46, 0.46, 0.46};
  p.table.angle = p.table.roll0 = p.table.drop0 = p.table.rail_u = {0.0, 0.0, 0.0};
  p.table.compliance = {4e-8, 4e-8, 4e-8};
  p.table.a1 = p.table.b1 = {1.3e-4, 1.3e-4, 1.3e-4};
  return std::make_shared<WheelRailContact>(name, std::vector<MarkerIndex>{rail, axle}, p);
}

/// A rail of 40 Euler-Bernoulli elements of 0.15 m (w, psi per node; lumped mass) on pads to
/// sleepers on soil springs every fourth node, and a 900 kg wheel on a contact (`contact`: a flat
/// wheel-rail contact by default) moving along it at 20 m/s: the linear track blocks, a moving
/// marker and a contact on a flexible rail. With `box_mass` > 0 a vertical axle box of that mass
/// hangs on the wheel through a bearing of `bearing` N/m (an assembled linear spring).
using ContactFactory = std::shared_ptr<ForceElement> (*)(MarkerIndex rail_point, MarkerIndex axle);

inline std::shared_ptr<ForceElement> FlatWheelRailContact(MarkerIndex rail_point, MarkerIndex axle) {
  return FlatContact("contact", rail_point, axle, 0.0);
}

inline std::shared_ptr<const Model> WheelOnTrack(ContactFactory contact = FlatWheelRailContact, double box_mass = 0.0,
                                                 double bearing = 0.0) {
  const int elements = 40;
  const double l = 0.15, ei = 6.4e6, rho_a = 60.0;
  const int n = 2 * (elements + 1);
  std::vector<Eigen::Triplet<double>> t;
  for (int e = 0; e < elements; ++e) {
    const double k[4][4] = {{12, 6 * l, -12, 6 * l},
                            {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                            {-12, -6 * l, 12, -6 * l},
                            {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) t.emplace_back(2 * e + r, 2 * e + c, ei / (l * l * l) * k[r][c]);
  }
  Structure::Sparse k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  VectorX mass(n);
  for (int i = 0; i <= elements; ++i) {
    mass[2 * i] = rho_a * l;
    mass[2 * i + 1] = rho_a * l * l * l / 78.0;
  }
  BeamLine line;
  line.x = VectorX::LinSpaced(elements + 1, 0.0, l * elements);
  line.phi = VectorX::Zero(elements);
  std::vector<StructureNode> nodes;
  std::vector<std::string> names;
  for (int i = 0; i <= elements; ++i) {
    StructureNode node;
    node.name = "n" + std::to_string(i);
    node.position = Vector3(line.x[i], 0.0, 0.0);
    node.coordinates[2] = 2 * i;
    node.coordinates[4] = 2 * i + 1;
    node.signs[4] = -1.0;
    nodes.push_back(node);
    names.push_back("w[" + std::to_string(i) + "]");
    names.push_back("psi[" + std::to_string(i) + "]");
  }
  ModelBuilder b(9.81);
  const StructureIndex rail = b.AddStructure(Structure("rail", names, mass, k, 1e-6 * k, nodes, line));
  const MarkerIndex ground = b.AddGroundMarker("ground", Vector3::Zero());
  for (int i = 0; i <= elements; i += 4) {
    const std::string id = std::to_string(i);
    const MarkerIndex node = b.AddStructureNodeMarker("node" + id, rail, "n" + id);
    const BodyIndex sleeper = b.AddBody(VerticalMass("sleeper" + id, 125.0, Vector3(line.x[i], 0, 0.2)));
    const MarkerIndex top = b.AddMarker("sleeper" + id + "_top", sleeper, Vector3::Zero());
    b.AddForceElement(std::make_shared<SpringDamper>("pad" + id, top, node, VerticalSpringDamper(6e7, 5e4)));
    b.AddForceElement(std::make_shared<SpringDamper>("soil" + id, ground, top, VerticalSpringDamper(8e7, 3e4)));
  }
  const BodyIndex wheel = b.AddBody(VerticalMass("wheel", 900.0, Vector3(1.0, 0.0, -0.46)));
  const MarkerIndex axle = b.AddMarker("axle", wheel, Vector3::Zero());
  const MarkerIndex point = b.AddMovingMarker("rail_point", rail, 1.0);
  b.AddForceElement(contact(point, axle));
  if (box_mass > 0.0) {
    const BodyIndex box = b.AddBody(VerticalMass("box", box_mass, Vector3(1.0, 0.0, -0.46)));
    b.AddForceElement(std::make_shared<SpringDamper>("bearing", b.AddMarker("box_centre", box, Vector3::Zero()), axle,
                                                     VerticalSpringDamper(bearing, 0.0)));
  }
  b.SetSpeed(20.0);
  return b.Finalize();
}

}  // namespace raildyn::samples
