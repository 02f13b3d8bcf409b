#pragma once
/// @file
/// A constant load at a marker: a static wheel load on a rail, a car's weight on a wheelset, a
/// steady wind wrench on a carbody.
///
///   w = w0   (6-vector: forces [N] along the track axes x, y, z, then moments [N m] about them;
///             z downward, so a weight is +fz), applied to the marker
///
/// A constant force is conservative: potential energy V = -w0^T u (u the marker's small
/// displacement, translations and rotations), power P = 0, like gravity. On a moving marker u
/// changes with time at fixed coordinates, and the work of that change (w0^T V du/dx) is not in
/// P. Outputs: fx, fy, fz, mx, my, mz of the applied wrench. On a marker with a constant Jacobian
/// (a body, a node, a structure node) the element joins the assembled preload of
/// Model::linear_forces() (no evaluation per step).
#include "raildyn/force/force_element.hpp"

namespace raildyn {

class ConstantForce final : public ForceElement {
 public:
  /// Throws ModelError naming the field for a non-finite entry of `wrench`.
  ConstantForce(std::string name, MarkerIndex marker, const Vector6& wrench);
  std::string kind() const override { return "constant force"; }
  const Vector6& wrench() const { return wrench_; }

 private:
  void DoCalcForces(const ElementInput& in, const ElementOutput& out) const override;
  double DoCalcPotentialEnergy(const ElementInput& in) const override;
  double DoCalcPower(const ElementInput& in) const override;
  Vector6 wrench_;
};

}  // namespace raildyn
