#pragma once
/// @file
/// One wheel-rail contact as a force element (docs/contact.md, "The contact element"): the
/// contact geometry from a table over the wheelset's lateral shift relative to the rail, the
/// normal force from the Hertz law of that geometry (zero when the wheel lifts), the creepages
/// from the wheelset's and the rail's kinematics, and the creep forces by the chosen law.
///
/// Markers: 0 = the rail point under the wheel (a ground marker on rigid track, a moving marker
/// on a flexible rail), 1 = the axle frame at the wheel's nominal position (the wheelset's
/// centre, or a bogie frame's marker above the axle), and optionally 2 = a marker whose pitch rate
/// is the wheel's spin deviation (the wheelset when 1 is a bogie frame; default: marker 1).
///
/// Per side s (+1 right, -1 left) and shift y the table gives the lateral arm l(y) of the contact
/// from the axle centre (signed), the rolling radius r(y), the contact angle delta(y) (positive
/// toward the flange), the roll phi0(y) and drop z0(y) of the rigid wheelset touching both rails,
/// the Hertz compliance C(y) (delta_n = C N^(2/3)) and the ellipse semi-axes at 1 N, a1(y), b1(y)
/// (a = a1 N^(1/3)). Contact axes: x, t = (0, cos delta, -s sin delta), normal into the rail
/// n' = (0, s sin delta, cos delta).
///
/// The rail point's roll phi_r (a rail in 3D) moves the contact point on the head by h phi_r
/// laterally and by u phi_r vertically (h = rail_roll_arm, u = the contact's lateral position on
/// the head); the change of the contact angle by phi_r is neglected.
///
/// Travel: the contact rolls at the model's travel, V(t) and s(t) (travel.hpp); a speed given in
/// the parameters must agree with it (ModelBuilder::Finalize).
///
/// Track irregularity (docs/irregularity.md): with a RailIrregularity of the rail, the contact
/// at the absolute distance x(t) = distance0 + s(t) (independent of the travelling window's shifts,
/// which relabel the track but not the distance run; times ElementInput::irregularity_scale,
/// which the static equilibrium ramps from 0 to 1) sees the rail lowered by z_irr(x) and moved
/// to the right by y_irr(x): z_irr adds to the rail's deflection at the contact (down positive),
/// y_irr to its lateral displacement, and their rates V dz_irr/dx and V dy_irr/dx to the rail's
/// velocity in the creepages and the penetration rate.
///
/// A lateral shift outside the table, and a non-finite normal force or creepage (an overflow of a
/// runaway state), throw StateRangeError: invalid input before a run, a divergence inside one.
///
/// Outputs: Q (vertical force on the rail, down positive), Y (lateral force on the rail, +y),
/// N (normal force), fx, ft (creep forces on the wheel along x and t), xi, eta, spin (creepages),
/// y (shift used), penetration (along the normal; negative: gap), contact_y (the contact's lateral
/// position from the axle centre), rail_u (its position on the rail head from the head's centre),
/// distance (x(t)), irregularity_z and irregularity_y (the rail's irregularity there; 0 without).
///
/// Static solves (integrate/equilibrium.hpp): the contact bounds a step so that both shifts it
/// reads the table at (y with and without the rail's roll; linear in the coordinates at a fixed
/// time) stay half a table step inside the table's ends and the wheel's height over the rail
/// changes by at most 2 mm (a trust region: a lifted wheelset has no vertical stiffness, and a
/// Newton step toward it is unbounded), refuses a start outside the table (saying how to start),
/// reports a lifted wheel (a gap over 1 um) as an open support, with its height above the rail
/// and the table's drop z0(y) and roll phi0(y) at which it would touch, a shift at which the table
/// has no such candidate (a second candidate's 1 m drop) as no support, and a shift within a
/// table step of the table's ends as at its edge.
#include <memory>
#include <utility>
#include <vector>

#include "raildyn/contact/creep.hpp"
#include "raildyn/contact/rail_irregularity.hpp"
#include "raildyn/force/force_element.hpp"

namespace raildyn {

struct ContactGeometryTable {
  std::vector<double> y;          ///< shifts, uniform and increasing [m]
  std::vector<double> arm;        ///< l [m], signed (right positive)
  std::vector<double> radius;     ///< r [m]
  std::vector<double> angle;      ///< delta [rad]
  std::vector<double> roll0;      ///< phi0 [rad]
  std::vector<double> drop0;      ///< z0 [m], down positive
  std::vector<double> compliance; ///< C [m / N^(2/3)]
  std::vector<double> a1;         ///< [m / N^(1/3)]
  std::vector<double> b1;         ///< [m / N^(1/3)]
  std::vector<double> rail_u;     ///< lateral position of the contact on the rail head from its centre, track axes [m]
};

struct WheelRailContactParams {
  int side = 1;                 ///< +1 right, -1 left
  double speed = 0.0;           ///< V [m/s], > 0 (checked against the model's travel), or 0: the model's travel
  double nominal_radius = 0.46; ///< r0 [m]: the wheel turns at V / r0
  CreepLaw law = CreepLaw::kShenHedrickElkins;
  double friction = 0.3;
  double shear_modulus = 82e9;
  double poisson = 0.28;
  double creep_scale = 1.0;     ///< multiplies the creep coefficients (1: the law as it is)
  double rail_roll_arm = 0.091;  ///< height of the rail head's top above the rail's roll axis [m] (UIC60: assumed)
  bool spin_creep = true;       ///< false: the spin creepage is left out (Klingel's and Wickens' models)
  CreepOptions options;
  ContactGeometryTable table;
  std::shared_ptr<const RailIrregularity> irregularity;  ///< the rail's irregularity; null: a perfect rail
  double distance0 = 0.0;       ///< the contact's distance along the track at t = 0 [m]: x(t) = distance0 + V t
};

class WheelRailContact final : public ForceElement {
 public:
  WheelRailContact(std::string name, std::vector<MarkerIndex> markers, WheelRailContactParams params);
  std::string kind() const override { return "wheel-rail contact"; }
  bool travels() const override { return true; }
  double given_speed() const override { return p_.speed; }

 private:
  struct Geometry {
    double arm, radius, angle, roll0, drop0, compliance, a1, b1, rail_u;
  };
  Geometry Interpolate(double y, double time) const;
  /// The shifts the table is read at: without the rail's roll (the contact's place on the head)
  /// and with it (the geometry), for the irregularity `irr` at the contact.
  std::pair<double, double> Shifts(const ElementInput& in, const RailIrregularity::Sample& irr) const;
  double DoCalcStepLimit(const ElementInput& from, const ElementInput& to) const override;
  StaticStart DoCheckStaticStart(const ElementInput& in) const override;
  double Speed(const ElementInput& in) const;     // V(t): the model's travel (the own speed outside a model)
  double Distance(const ElementInput& in) const;  // the contact's distance along the track
  RailIrregularity::Sample Irregularity(const ElementInput& in) const;
  [[noreturn]] void NonFinite(double time, double y, double penetration, double normal, double xi, double eta,
                              double spin) const;  // throws StateRangeError
  void DoCalcForces(const ElementInput& in, const ElementOutput& out) const override;
  double DoCalcPotentialEnergy(const ElementInput& in) const override;
  double DoCalcPower(const ElementInput& in) const override;
  WheelRailContactParams p_;
  double dy_ = 0.0;
};

}  // namespace raildyn
