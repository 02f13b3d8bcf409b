#pragma once
/// @file
/// Harmonic load at a marker, e.g. the cooling-fan excitation of under-chassis equipment
/// (seed 002: 25 Hz, 3200 N in three directions).
///
///   w(t) = A sin(2 pi f t + phi) + w0  (6-vector amplitudes A [N, N m], phases phi [rad],
///                                       static part w0), applied to the marker
///
/// Power P = w(t)^T u' (work done by the load on the system); no potential energy.
/// Outputs: fx, fy, fz, mx, my, mz of the applied wrench.
#include "raildyn/force/force_element.hpp"

namespace raildyn {

struct HarmonicForceParams {
  Vector6 amplitude = Vector6::Zero();
  Vector6 phase = Vector6::Zero();
  Vector6 constant = Vector6::Zero();
  double frequency = 0.0;  // [Hz]
};

class HarmonicForce final : public ForceElement {
 public:
  HarmonicForce(std::string name, MarkerIndex marker, const HarmonicForceParams& params);
  std::string kind() const override { return "harmonic force"; }

 private:
  Vector6 Wrench(double t) const;
  void DoCalcForces(const ElementInput& in, const ElementOutput& out) const override;
  double DoCalcPower(const ElementInput& in) const override;
  HarmonicForceParams params_;
};

}  // namespace raildyn
