#include "raildyn/force/series_spring_damper.hpp"

#include <cmath>

namespace raildyn {

SeriesSpringDamper::SeriesSpringDamper(std::string name, MarkerIndex marker_i, MarkerIndex marker_j,
                                       int axis, double stiffness, double damping)
    : ForceElement(std::move(name), {marker_i, marker_j}, {"force", "damper_elongation"}, {"N", "m"},
                   {"s"}),
      axis_(axis), stiffness_(stiffness), damping_(damping) {
  if (axis_ < 0 || axis_ > 2) ThrowInvalid("axis", axis_, "0 (x), 1 (y) or 2 (z)");
  if (!(std::isfinite(stiffness_) && stiffness_ > 0.0))
    ThrowInvalid("series_stiffness", stiffness_, "a finite stiffness > 0 N/m");
  if (!(std::isfinite(damping_) && damping_ > 0.0))
    ThrowInvalid("damping", damping_, "a finite damping > 0 N s/m");
}

double SeriesSpringDamper::Elongation(const ElementInput& in) const {
  return in.markers[1].displacement[axis_] - in.markers[0].displacement[axis_];
}

void SeriesSpringDamper::DoCalcForces(const ElementInput& in, const ElementOutput& out) const {
  const double s = in.internal_states[0];
  const double force = stiffness_ * (Elongation(in) - s);
  out.wrenches[1][axis_] = -force;
  out.wrenches[0][axis_] = force;
  out.internal_state_derivatives[0] = force / damping_;
  out.outputs[0] = force;
  out.outputs[1] = s;
}

double SeriesSpringDamper::DoCalcPotentialEnergy(const ElementInput& in) const {
  const double stretch = Elongation(in) - in.internal_states[0];
  return 0.5 * stiffness_ * stretch * stretch;
}

double SeriesSpringDamper::DoCalcPower(const ElementInput& in) const {
  const double rate = stiffness_ * (Elongation(in) - in.internal_states[0]) / damping_;
  return -damping_ * rate * rate;
}

void SeriesSpringDamper::CalcEquilibriumInternalStates(const ElementInput& in, double* states) const {
  states[0] = Elongation(in);  // no force through the damper at rest
}

}  // namespace raildyn
