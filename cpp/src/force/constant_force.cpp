#include "raildyn/force/constant_force.hpp"

#include <cmath>

namespace raildyn {

ConstantForce::ConstantForce(std::string name, MarkerIndex marker, const Vector6& wrench)
    : ForceElement(std::move(name), {marker}, {"fx", "fy", "fz", "mx", "my", "mz"},
                   {"N", "N", "N", "N m", "N m", "N m"}),
      wrench_(wrench) {
  static const char* kFields[6] = {"fx", "fy", "fz", "mx", "my", "mz"};
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(wrench_[i]))
      ThrowInvalid(std::string("wrench.") + kFields[i], wrench_[i],
                   i < 3 ? "a finite force in N" : "a finite moment in N m");
}

void ConstantForce::DoCalcForces(const ElementInput&, const ElementOutput& out) const {
  out.wrenches[0] = wrench_;
  Eigen::Map<Vector6>(out.outputs) = wrench_;
}

double ConstantForce::DoCalcPotentialEnergy(const ElementInput& in) const {
  return -wrench_.dot(in.markers[0].displacement);
}

double ConstantForce::DoCalcPower(const ElementInput&) const { return 0.0; }

}  // namespace raildyn
