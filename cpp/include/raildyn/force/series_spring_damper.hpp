#pragma once
/// @file
/// Damper with series stiffness along one track axis (a hydraulic damper with its rubber end
/// bushes, e.g. a secondary lateral or yaw damper), between marker i and marker j.
///
///   d = e^T (u_j - u_i)    element elongation along axis e [m]
///   s                      internal state: the damper's own elongation [m]
///   F = k (d - s) = c s'   force in the element [N], tension positive
///   s' = (k / c) (d - s)   internal state equation
///   w_j = -F e, w_i = +F e
///
/// Potential energy V = 1/2 k (d - s)^2; power P = -c s'^2.
/// Outputs: force (tension positive) [N], damper_elongation s [m].
#include "raildyn/force/force_element.hpp"

namespace raildyn {

class SeriesSpringDamper final : public ForceElement {
 public:
  /// axis: 0 = x, 1 = y, 2 = z. stiffness > 0 [N/m], damping > 0 [N s/m].
  SeriesSpringDamper(std::string name, MarkerIndex marker_i, MarkerIndex marker_j, int axis,
                     double stiffness, double damping);
  std::string kind() const override { return "series spring-damper"; }
  void CalcEquilibriumInternalStates(const ElementInput& in, double* states) const override;

 private:
  double Elongation(const ElementInput& in) const;
  void DoCalcForces(const ElementInput& in, const ElementOutput& out) const override;
  double DoCalcPotentialEnergy(const ElementInput& in) const override;
  double DoCalcPower(const ElementInput& in) const override;
  int axis_;
  double stiffness_;
  double damping_;
};

}  // namespace raildyn
