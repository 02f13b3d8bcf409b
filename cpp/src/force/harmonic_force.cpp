#include "raildyn/force/harmonic_force.hpp"

#include <cmath>

namespace raildyn {

HarmonicForce::HarmonicForce(std::string name, MarkerIndex marker, const HarmonicForceParams& params)
    : ForceElement(std::move(name), {marker}, {"fx", "fy", "fz", "mx", "my", "mz"},
                   {"N", "N", "N", "N m", "N m", "N m"}),
      params_(params) {
  if (!(std::isfinite(params_.frequency) && params_.frequency >= 0.0))
    ThrowInvalid("frequency", params_.frequency, "a finite frequency >= 0 Hz");
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(params_.amplitude[i])) ThrowInvalid("amplitude[" + std::to_string(i) + "]", params_.amplitude[i], "a finite value");
    if (!std::isfinite(params_.phase[i])) ThrowInvalid("phase[" + std::to_string(i) + "]", params_.phase[i], "a finite phase in rad");
    if (!std::isfinite(params_.constant[i])) ThrowInvalid("constant[" + std::to_string(i) + "]", params_.constant[i], "a finite value");
  }
}

Vector6 HarmonicForce::Wrench(double t) const {
  const double wt = 2.0 * M_PI * params_.frequency * t;
  Vector6 w = params_.constant;
  for (int i = 0; i < 6; ++i)
    if (params_.amplitude[i] != 0.0) w[i] += params_.amplitude[i] * std::sin(wt + params_.phase[i]);
  return w;
}

void HarmonicForce::DoCalcForces(const ElementInput& in, const ElementOutput& out) const {
  const Vector6 w = Wrench(in.time);
  out.wrenches[0] = w;
  Eigen::Map<Vector6>(out.outputs) = w;
}

double HarmonicForce::DoCalcPower(const ElementInput& in) const {
  return Wrench(in.time).dot(in.markers[0].velocity);
}

}  // namespace raildyn
