#pragma once
/// @file
/// Three-direction linear spring-damper (bushing) between marker i and marker j, such as a primary
/// spring, an air spring's shear stiffness or a rubber mount of under-chassis equipment.
///
///   d = u_j - u_i           relative displacement (translations [m], rotations [rad]), track axes
///   w_j = -(K d + C d') + p  wrench on marker j [N, N m];  w_i = -w_j (moments about the markers,
///                          which the small-displacement formulation takes as coincident)
///   K = diag(kx, ky, kz, krx, kry, krz) [N/m, N m/rad],  C = diag(cx, ..., crz) [N s/m, N m s/rad]
///   p = preload wrench on j (e.g. the static load a spring carries at the reference configuration)
///
/// Potential energy V = 1/2 d^T K d - p^T d; power P = -d'^T C d' (dissipation).
/// Outputs: fx, fy, fz, mx, my, mz = the wrench on marker i (the force the element transmits
/// from j to i; a spring in compression under gravity of the upper body pushes i downwards: fz > 0).
#include "raildyn/force/force_element.hpp"

namespace raildyn {

struct SpringDamperParams {
  Vector6 stiffness = Vector6::Zero();
  Vector6 damping = Vector6::Zero();
  Vector6 preload = Vector6::Zero();
};

class SpringDamper final : public ForceElement {
 public:
  SpringDamper(std::string name, MarkerIndex marker_i, MarkerIndex marker_j,
               const SpringDamperParams& params);
  std::string kind() const override { return "spring-damper"; }
  const SpringDamperParams& params() const { return params_; }

 private:
  void DoCalcForces(const ElementInput& in, const ElementOutput& out) const override;
  double DoCalcPotentialEnergy(const ElementInput& in) const override;
  double DoCalcPower(const ElementInput& in) const override;
  SpringDamperParams params_;
};

}  // namespace raildyn
