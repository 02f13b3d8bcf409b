#pragma once
/// @file
/// Zhai's explicit two-step method (W. Zhai, "Two simple fast integration methods for
/// large-scale dynamic problems in engineering", Int. J. Numer. Meth. Eng. 39, 1996):
///   q_{n+1} = q_n + v_n h + (1/2 + psi) a_n h^2 - psi a_{n-1} h^2
///   v_{n+1} = v_n + (1 + phi) a_n h - phi a_{n-1} h
/// with a_n = M^-1 f(t_n, q_n, v_n, s_n). The first step, which has no a_{-1}, uses
/// psi = phi = 0 (Zhai's start). Internal states follow the velocity formula:
///   s_{n+1} = s_n + (1 + phi) g_n h - phi g_{n-1} h.
/// psi = phi = 0.5 gives second-order accuracy; one evaluation per step; conditionally stable.
#include "raildyn/integrate/integrator.hpp"

namespace raildyn {

class ZhaiIntegrator final : public FixedStepIntegrator {
 public:
  ZhaiIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options);
  std::string name() const override { return "zhai"; }
  void Initialize(const State& initial) override;
  IntegratorStatistics Statistics() const override;
  StabilityLimits stability_limits() const override;

 private:
  void Step() override;
  const State& current_state() const override { return x_; }
  void ShiftTrack(int shifts) override;
  State x_;
  Workspace ws_;
  VectorX a_prev_, g_prev_;
  bool have_previous_ = false;
  long evaluations_ = 0;
};

}  // namespace raildyn
