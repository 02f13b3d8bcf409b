#include "raildyn/contact/wheel_rail_contact.hpp"

#include "raildyn/model/travel.hpp"

#include <algorithm>
#include <cmath>

#include "raildyn/model/errors.hpp"

namespace raildyn {

namespace {

const std::vector<std::string> kOutputs = {"Q",      "Y",         "N",        "fx",             "ft",
                                           "xi",     "eta",       "spin",     "y",              "penetration",
                                           "contact_y", "rail_u", "distance", "irregularity_z", "irregularity_y"};
const std::string kKind = "wheel-rail contact";
// The most a static solver's step may change a wheel's height over its rail [m]: 20 times the
// Hertz approach under a 70 kN wheel load (about 0.1 mm), a few times a track irregularity's
// amplitude over a wheelbase.
constexpr double kMaxStaticApproach = 2e-3;
// A wheel this close to its rail counts as touching it at a static start [m] (the table's drop
// itself is touching, to rounding).
constexpr double kTouchingGap = 1e-6;
// A table drop this large marks a shift at which the table has no such contact candidate (the
// second candidate's gap of 1 m there, raildyn.contact.geometry.NO_SECOND_CONTACT) [m].
constexpr double kNoCandidateDrop = 0.5;
const std::vector<std::string> kUnits = {"N", "N", "N", "N", "N", "-", "-", "1/m", "m", "m", "m", "m", "m", "m", "m"};

}  // namespace

WheelRailContact::WheelRailContact(std::string name, std::vector<MarkerIndex> markers, WheelRailContactParams params)
    : ForceElement(std::move(name), std::move(markers), kOutputs, kUnits), p_(std::move(params)) {
  p_.options.clamp_kalker = true;  // flange contacts reach a/b beyond Kalker's table
  if (this->markers().size() != 2 && this->markers().size() != 3)
    ThrowInvalid("markers", static_cast<double>(this->markers().size()), "2 (rail, axle) or 3 (rail, axle, spin)");
  if (p_.side != 1 && p_.side != -1) ThrowInvalid("side", p_.side, "+1 (right) or -1 (left)");
  if (!(std::isfinite(p_.speed) && p_.speed >= 0))
    ThrowInvalid("speed", p_.speed, "a speed > 0 m/s, or 0 for the model's travel");
  if (!(std::isfinite(p_.nominal_radius) && p_.nominal_radius > 0))
    ThrowInvalid("nominal_radius", p_.nominal_radius, "a radius > 0 m");
  if (!(std::isfinite(p_.friction) && p_.friction >= 0)) ThrowInvalid("friction", p_.friction, "mu >= 0");
  if (!(std::isfinite(p_.creep_scale) && p_.creep_scale > 0)) ThrowInvalid("creep_scale", p_.creep_scale, "a factor > 0");
  if (!(std::isfinite(p_.shear_modulus) && p_.shear_modulus > 0))
    ThrowInvalid("shear_modulus", p_.shear_modulus, "a modulus > 0 Pa");
  const ContactGeometryTable& t = p_.table;
  const size_t n = t.y.size();
  if (n < 2) ThrowInvalid("table.y", static_cast<double>(n), "at least 2 rows");
  for (const std::vector<double>* column :
       {&t.arm, &t.radius, &t.angle, &t.roll0, &t.drop0, &t.compliance, &t.a1, &t.b1, &t.rail_u})
    if (column->size() != n) ThrowInvalid("table", static_cast<double>(column->size()), std::to_string(n) + " rows in every column");
  dy_ = (t.y.back() - t.y.front()) / static_cast<double>(n - 1);
  for (size_t i = 0; i < n; ++i) {
    if (!(std::abs(t.y[i] - (t.y.front() + dy_ * static_cast<double>(i))) <= 1e-9 * std::max(1.0, dy_) && dy_ > 0))
      ThrowInvalid("table.y[" + std::to_string(i) + "]", t.y[i], "a uniform increasing grid");
    if (!(t.compliance[i] > 0 && t.a1[i] > 0 && t.b1[i] > 0 && std::isfinite(t.compliance[i])))
      ThrowInvalid("table.compliance/a1/b1[" + std::to_string(i) + "]", t.compliance[i], "positive values");
    if (!(t.radius[i] > 0)) ThrowInvalid("table.radius[" + std::to_string(i) + "]", t.radius[i], "a radius > 0 m");
  }
  if (!std::isfinite(p_.distance0)) ThrowInvalid("distance0", p_.distance0, "a finite distance [m]");
  if (p_.irregularity && !p_.irregularity->Contains(p_.distance0))
    ThrowInvalid("distance0", p_.distance0,
                 "a start inside the rail irregularity '" + p_.irregularity->name() + "' (" +
                     FormatNumber(p_.irregularity->start()) + " to " + FormatNumber(p_.irregularity->end()) + " m)");
}

double WheelRailContact::Speed(const ElementInput& in) const {
  return in.travel ? in.travel->Speed(in.time) : p_.speed;
}

double WheelRailContact::Distance(const ElementInput& in) const {
  return p_.distance0 + (in.travel ? in.travel->Distance(in.time) : p_.speed * in.time);
}

RailIrregularity::Sample WheelRailContact::Irregularity(const ElementInput& in) const {
  if (!p_.irregularity) return {};
  RailIrregularity::Sample irr = p_.irregularity->At(Distance(in), kKind, name(), in.time);
  if (in.irregularity_scale != 1.0) {
    const double f = in.irregularity_scale;
    irr = {f * irr.vertical, f * irr.lateral, f * irr.vertical_slope, f * irr.lateral_slope};
  }
  return irr;
}

WheelRailContact::Geometry WheelRailContact::Interpolate(double y, double time) const {
  const ContactGeometryTable& t = p_.table;
  const double pos = (y - t.y.front()) / dy_;
  const double last = static_cast<double>(t.y.size() - 1);
  if (!(pos >= -1e-9 && pos <= last + 1e-9))
    throw StateRangeError(time, name(), "wheel-rail contact '" + name() + "': at t = " + FormatNumber(time) + " s ",
                          "the lateral shift " + FormatNumber(y * 1e3) + " mm is outside its contact table (" +
                              FormatNumber(t.y.front() * 1e3) + " to " + FormatNumber(t.y.back() * 1e3) +
                              " mm): expected a wheelset inside the flangeway (flange climbing or derailment)",
                          {{name() + ".y", y}});
  const size_t i = static_cast<size_t>(std::min(std::max(pos, 0.0), last - 1.0));
  const double f = std::clamp(pos - static_cast<double>(i), 0.0, 1.0);
  auto at = [&](const std::vector<double>& c) { return c[i] + f * (c[i + 1] - c[i]); };
  return {at(t.arm),         at(t.radius), at(t.angle), at(t.roll0), at(t.drop0),
          at(t.compliance), at(t.a1),     at(t.b1),    at(t.rail_u)};
}

std::pair<double, double> WheelRailContact::Shifts(const ElementInput& in, const RailIrregularity::Sample& irr) const {
  const MarkerKinematics& rail = in.markers[0];
  const double head = in.markers[1].displacement[1] - rail.displacement[1] - irr.lateral;
  return {head, head - p_.rail_roll_arm * rail.displacement[3]};
}

double WheelRailContact::DoCalcStepLimit(const ElementInput& from, const ElementInput& to) const {
  // the irregularity is the same at both ends (same time); the shifts are linear in the markers'
  // displacements, so the fraction at which a shift reaches a bound is exact
  const RailIrregularity::Sample irr = Irregularity(from);
  const auto [head0, y0] = Shifts(from, irr);
  const auto [head1, y1] = Shifts(to, irr);
  const double lo = p_.table.y.front() + 0.5 * dy_, hi = p_.table.y.back() - 0.5 * dy_;
  double lambda = 1.0;
  for (const auto& [a, b] : {std::pair{head0, head1}, std::pair{y0, y1}}) {
    if (b > hi && b > a) lambda = std::min(lambda, std::max(0.0, (hi - a) / (b - a)));
    if (b < lo && b < a) lambda = std::min(lambda, std::max(0.0, (lo - a) / (b - a)));
  }
  // the wheel's height over the rail changes by at most kMaxStaticApproach per step, with the
  // geometry of the start of the step (so the change is linear in lambda)
  if (head0 >= p_.table.y.front() && head0 <= p_.table.y.back() && y0 >= p_.table.y.front() &&
      y0 <= p_.table.y.back()) {
    const Geometry g = Interpolate(y0, from.time);
    const double u_head = Interpolate(head0, from.time).rail_u;
    auto height = [&](const ElementInput& in) {
      const MarkerKinematics& rail = in.markers[0];
      const MarkerKinematics& axle = in.markers[1];
      return axle.displacement[2] - rail.displacement[2] - u_head * rail.displacement[3] + g.arm * axle.displacement[3];
    };
    const double change = std::abs(height(to) - height(from));
    if (change > kMaxStaticApproach) lambda = std::min(lambda, kMaxStaticApproach / change);
  }
  return lambda;
}

StaticStart WheelRailContact::DoCheckStaticStart(const ElementInput& in) const {
  const ContactGeometryTable& t = p_.table;
  const RailIrregularity::Sample irr = Irregularity(in);
  const auto [head, y] = Shifts(in, irr);
  StaticStart out;
  out.support = StaticStart::Support::kClosed;
  const double middle = 0.5 * (t.y.front() + t.y.back());
  const double shift = std::abs(y - middle) > std::abs(head - middle) ? y : head;  // the farther out
  if (shift < t.y.front() || shift > t.y.back()) {
    out.refused = "wheel-rail contact '" + name() + "': the start's lateral shift " + FormatNumber(shift * 1e3) +
                  " mm of the wheelset against its rail is outside the contact table (" +
                  FormatNumber(t.y.front() * 1e3) + " to " + FormatNumber(t.y.back() * 1e3) +
                  " mm): start the wheelset inside the table, e.g. centred on its rails (lateral position = the "
                  "rail's lateral position" + (p_.irregularity ? " + its alignment irregularity there, " +
                  FormatNumber(irr.lateral * 1e3) + " mm" : std::string()) +
                  ") at the table's drop and roll there (raildyn.vehicle.assemble.seated_state)";
    return out;
  }
  if (shift <= t.y.front() + dy_ || shift >= t.y.back() - dy_)
    out.at_edge = "wheel-rail contact '" + name() + "': the lateral shift " + FormatNumber(shift * 1e3) +
                  " mm is at the end of the contact table (" + FormatNumber(t.y.front() * 1e3) + " to " +
                  FormatNumber(t.y.back() * 1e3) + " mm): the wheel climbs its flange (no static equilibrium "
                  "within the table) or the table is too narrow (profiles.table_half_width)";
  const MarkerKinematics& rail = in.markers[0];
  const MarkerKinematics& axle = in.markers[1];
  const Geometry g = Interpolate(y, in.time);
  const double u_head = Interpolate(head, in.time).rail_u;
  const double rail_z = rail.displacement[2] + irr.vertical + u_head * rail.displacement[3];
  const double vertical = axle.displacement[2] - rail_z - g.drop0 + g.arm * (axle.displacement[3] - g.roll0);
  if (vertical * std::cos(g.angle) > -kTouchingGap) return out;
  if (g.drop0 >= kNoCandidateDrop) {
    out.support = StaticStart::Support::kNone;
    return out;
  }
  out.support = StaticStart::Support::kOpen;
  out.open = "wheel-rail contact '" + name() + "': the wheel is " + FormatNumber(-vertical * 1e3) +
             " mm above its rail; it touches with the axle at z = " + FormatNumber((rail_z + g.drop0) * 1e3) +
             " mm (the rail's position" + (p_.irregularity ? " and vertical irregularity" : "") +
             " plus the table's drop z0 = " + FormatNumber(g.drop0 * 1e3) + " mm at the shift " +
             FormatNumber(y * 1e3) + " mm) and roll phi0 = " + FormatNumber(g.roll0) + " rad";
  return out;
}

void WheelRailContact::DoCalcForces(const ElementInput& in, const ElementOutput& out) const {
  const MarkerKinematics& rail = in.markers[0];
  const MarkerKinematics& axle = in.markers[1];
  const bool separate_spin = markers().size() == 3;
  const MarkerKinematics& spin_marker = in.markers[separate_spin ? 2 : 1];
  const double s = p_.side, v = Speed(in), r0 = p_.nominal_radius;
  // the rail head's roll moves the contact point: h phi_r laterally (the head's top above the roll
  // axis), u phi_r vertically (u at the first pass from the table at the unrolled shift)
  const double h = p_.rail_roll_arm, rail_roll = rail.displacement[3], rail_roll_rate = rail.velocity[3];
  // the rail's irregularity at the contact adds to its lateral displacement and deflection there
  const RailIrregularity::Sample irr = Irregularity(in);
  const double rail_y = rail.displacement[1] + irr.lateral;
  const double u_head = Interpolate(axle.displacement[1] - rail_y, in.time).rail_u;
  const double y = axle.displacement[1] - rail_y - h * rail_roll;
  const Geometry g = Interpolate(y, in.time);
  const double ca = std::cos(g.angle), sa = std::sin(g.angle);
  // penetration: vertical at the contact (axle drop and roll beyond the rigid touching
  // configuration, less the rail's deflection and irregularity there), then along the normal
  const double rail_z = rail.displacement[2] + irr.vertical + u_head * rail_roll;
  const double vertical = axle.displacement[2] - rail_z - g.drop0 + g.arm * (axle.displacement[3] - g.roll0);
  const double penetration = vertical * ca;
  const double normal = penetration > 0 ? std::pow(penetration / g.compliance, 1.5) : 0.0;
  // slip velocity of the wheel's material point at the contact over the rail's
  const Vector6& va = axle.velocity;
  const Vector6& vr = rail.velocity;
  const double vx = v * (1.0 - g.radius / r0) + va[0] + spin_marker.velocity[4] * g.radius - va[5] * g.arm - vr[0];
  const double vy = va[1] - va[3] * g.radius - (vr[1] + v * irr.lateral_slope + h * rail_roll_rate);
  const double vz = va[2] + va[3] * g.arm - (vr[2] + v * irr.vertical_slope + u_head * rail_roll_rate);
  const double xi = vx / v;
  const double eta = ((vy - v * axle.displacement[5]) * ca - s * vz * sa) / v;
  const double spin = p_.spin_creep ? va[5] * ca / v - s * sa / r0 : 0.0;
  // A non-finite normal force or creepage from finite markers (an overflow: the state ran away)
  // never reaches the creep law, whose inputs would then be invalid (a/b = inf / inf).
  if (!(std::isfinite(normal) && std::isfinite(xi) && std::isfinite(eta) && std::isfinite(spin)))
    NonFinite(in.time, y, penetration, normal, xi, eta, spin);
  CreepForce creep;
  if (normal > 0) {
    const double cube = std::cbrt(normal);
    ContactPatch patch{g.a1 * cube, g.b1 * cube, normal, p_.shear_modulus * p_.creep_scale, p_.poisson, p_.friction};
    creep = CalcCreepForce(p_.law, patch, Creepages{xi, eta, spin}, p_.options);
  }
  // force on the wheel in track axes: creep along x and t, the normal force along -n'
  const double fx = creep.fx;
  const double fy = creep.fy * ca - s * normal * sa;
  const double fz = -creep.fy * s * sa - normal * ca;
  Vector6 w;
  w << fx, fy, fz, g.arm * fz - g.radius * fy, g.radius * fx, -g.arm * fx;
  if (separate_spin) {
    Vector6 spin_wrench = Vector6::Zero();
    spin_wrench[4] = w[4];
    w[4] = 0.0;
    out.wrenches[2] = spin_wrench;
  }
  out.wrenches[1] = w;
  // on the rail: the opposite force at the contact point, (0, u, -h) from the rail's axis
  out.wrenches[0].setZero();
  out.wrenches[0].head<3>() = -Vector3(fx, fy, fz);
  out.wrenches[0][3] = -(g.rail_u * fz + h * fy);
  // the tangent: the normal force (on the wheel -N n, n = (0, s sa, ca) in track axes) against
  // the approach along n at the contact point, dN/dpen = 1.5 N / pen (Hertz); on the wheel at
  // (0, arm, r) from the axle, on the rail at (0, u, -h) from its axis. (The creep forces' slope
  // against the slip velocity is left out: given as Kalker's linear G a b c_ii / V it did not
  // raise the flagship's stable step, docs/engine.md.)
  // The power law N = (pen / compliance)^1.5 along n, given open too (a second point closing
  // within a step is then solved with the step, not met as an impact at the next).
  if (out.stiffness) {
    const double k = normal > 0 ? 1.5 * normal / penetration : 0.0;
    const Vector3 n(0.0, s * sa, ca);
    for (int m = 0; m < 2; ++m) {
      out.stiffness[m].stiffness[2] = k;
      out.stiffness[m].axes.row(2) = n.transpose();
      out.stiffness[m].approach[2] = penetration;  // the axle's motion along n adds to it
      out.stiffness[m].coefficient[2] = std::pow(g.compliance, -1.5);
      out.stiffness[m].exponent[2] = 1.5;
    }
    out.stiffness[0].offset = Vector3(0.0, u_head, -h);
    out.stiffness[1].offset = Vector3(0.0, g.arm, g.radius);
  }
  double* o = out.outputs;
  o[0] = -fz;
  o[1] = -fy;
  o[2] = normal;
  o[3] = creep.fx;
  o[4] = creep.fy;
  o[5] = xi;
  o[6] = eta;
  o[7] = spin;
  o[8] = y;
  o[9] = penetration;
  o[10] = g.arm;
  o[11] = g.rail_u;
  o[12] = Distance(in);
  o[13] = irr.vertical;
  o[14] = irr.lateral;
}

void WheelRailContact::NonFinite(double time, double y, double penetration, double normal, double xi, double eta,
                                 double spin) const {
  throw StateRangeError(time, name(), "wheel-rail contact '" + name() + "': at t = " + FormatNumber(time) + " s ",
                        "a non-finite contact input: normal force " + FormatNumber(normal) + " N (penetration " +
                            FormatNumber(penetration) + " m), creepages xi = " + FormatNumber(xi) + ", eta = " +
                            FormatNumber(eta) + ", spin = " + FormatNumber(spin) +
                            " 1/m: expected finite markers' kinematics within the contact's range",
                        {{name() + ".y", y},
                         {name() + ".penetration", penetration},
                         {name() + ".N", normal},
                         {name() + ".xi", xi},
                         {name() + ".eta", eta},
                         {name() + ".spin", spin}});
}

double WheelRailContact::DoCalcPotentialEnergy(const ElementInput& in) const {
  // Hertz: int_0^p (q / C)^(3/2) dq = (2/5) N p
  const MarkerKinematics& rail = in.markers[0];
  const MarkerKinematics& axle = in.markers[1];
  const double h = p_.rail_roll_arm, rail_roll = rail.displacement[3];
  const RailIrregularity::Sample irr = Irregularity(in);
  const double rail_y = rail.displacement[1] + irr.lateral;
  const double u_head = Interpolate(axle.displacement[1] - rail_y, in.time).rail_u;
  const Geometry g = Interpolate(axle.displacement[1] - rail_y - h * rail_roll, in.time);
  const double p = (axle.displacement[2] - rail.displacement[2] - irr.vertical - u_head * rail_roll - g.drop0 +
                    g.arm * (axle.displacement[3] - g.roll0)) * std::cos(g.angle);
  return p > 0 ? 0.4 * std::pow(p / g.compliance, 1.5) * p : 0.0;
}

double WheelRailContact::DoCalcPower(const ElementInput& in) const {
  // the creep forces' power on the slip (dissipation, <= 0); spin moment neglected
  std::vector<Vector6> wrenches(markers().size());
  std::vector<double> outputs(static_cast<size_t>(num_outputs()));
  ElementOutput out{wrenches.data(), outputs.data(), nullptr};
  DoCalcForces(in, out);
  return (outputs[3] * outputs[5] + outputs[4] * outputs[6]) * Speed(in);
}

}  // namespace raildyn
