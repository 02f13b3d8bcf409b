#include "raildyn/force/hertz_point_contact.hpp"

#include <cmath>

#include "raildyn/model/errors.hpp"
#include "raildyn/model/travel.hpp"

namespace raildyn {

namespace {
constexpr double kStepCompression = 1e-3;  // [m] the static solve's trust region on delta
}  // namespace

HertzPointContact::HertzPointContact(std::string name, MarkerIndex rail_point, MarkerIndex wheel,
                                     HertzPointContactParams params)
    : ForceElement(std::move(name), {rail_point, wheel}, {"N", "compression", "distance", "irregularity_z"},
                   {"N", "m", "m", "m"}),
      p_(std::move(params)) {
  if (!(std::isfinite(p_.constant) && p_.constant > 0.0))
    ThrowInvalid("constant", p_.constant, "a Hertz constant C_H > 0 N/m^1.5");
  if (!std::isfinite(p_.distance0)) ThrowInvalid("distance0", p_.distance0, "a finite distance [m]");
}

double HertzPointContact::Distance(const ElementInput& in) const {
  return p_.distance0 + (in.travel ? in.travel->Distance(in.time) : 0.0);
}

RailIrregularity::Sample HertzPointContact::Irregularity(const ElementInput& in) const {
  if (!p_.irregularity) return {};
  RailIrregularity::Sample irr = p_.irregularity->At(Distance(in), kind(), name(), in.time);
  const double f = in.irregularity_scale;
  return {f * irr.vertical, f * irr.lateral, f * irr.vertical_slope, f * irr.lateral_slope};
}

double HertzPointContact::Compression(const ElementInput& in, const RailIrregularity::Sample& irr) const {
  return in.markers[1].displacement[2] - in.markers[0].displacement[2] - irr.vertical;
}

void HertzPointContact::DoCalcForces(const ElementInput& in, const ElementOutput& out) const {
  const RailIrregularity::Sample irr = Irregularity(in);
  const double delta = Compression(in, irr);
  const double n = delta > 0.0 ? p_.constant * delta * std::sqrt(delta) : 0.0;
  out.wrenches[1] = Vector6::Zero();
  out.wrenches[1][2] = -n;
  out.wrenches[0] = Vector6::Zero();
  out.wrenches[0][2] = n;
  // the tangent against the compression (the wheel's z less the rail's): dN/d(delta) = 1.5 C_H sqrt(delta)
  // (N = C_H delta^1.5 with delta = z_1 - z_0: the power law, open or closed)
  if (out.stiffness)
    for (int m = 0; m < 2; ++m) {
      if (delta > 0.0) out.stiffness[m].stiffness[2] = 1.5 * p_.constant * std::sqrt(delta);
      out.stiffness[m].approach[2] = delta;
      out.stiffness[m].coefficient[2] = p_.constant;
      out.stiffness[m].exponent[2] = 1.5;
    }
  out.outputs[0] = n;
  out.outputs[1] = delta;
  out.outputs[2] = Distance(in);
  out.outputs[3] = irr.vertical;
}

double HertzPointContact::DoCalcPotentialEnergy(const ElementInput& in) const {
  const double delta = Compression(in, Irregularity(in));
  return delta > 0.0 ? 0.4 * p_.constant * delta * delta * std::sqrt(delta) : 0.0;
}

double HertzPointContact::DoCalcPower(const ElementInput& in) const {
  if (!p_.irregularity) return 0.0;
  const RailIrregularity::Sample irr = Irregularity(in);
  const double delta = Compression(in, irr);
  if (!(delta > 0.0)) return 0.0;
  const double speed = in.travel ? in.travel->Speed(in.time) : 0.0;
  return -p_.constant * delta * std::sqrt(delta) * speed * irr.vertical_slope;
}

double HertzPointContact::DoCalcStepLimit(const ElementInput& from, const ElementInput& to) const {
  const double change = std::abs(Compression(to, Irregularity(to)) - Compression(from, Irregularity(from)));
  return change > kStepCompression ? kStepCompression / change : 1.0;
}

StaticStart HertzPointContact::DoCheckStaticStart(const ElementInput& in) const {
  StaticStart out;
  const double delta = Compression(in, Irregularity(in));
  if (delta > 0.0) {
    out.support = StaticStart::Support::kClosed;
    return out;
  }
  out.support = StaticStart::Support::kOpen;
  out.open = "Hertz point contact '" + name() + "': the wheel is " + FormatNumber(-delta * 1e3) +
             " mm above its rail point (compression " + FormatNumber(delta * 1e3) +
             " mm): start it pressed into the rail, e.g. by (F / C_H)^(2/3) under its static load F";
  return out;
}

}  // namespace raildyn
