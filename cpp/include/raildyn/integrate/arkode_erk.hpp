#pragma once
/// @file
/// SUNDIALS ARKODE explicit Runge-Kutta (ERKStep) on y' = F(t, y): adaptive with error control
/// (rtol, atol), or fixed steps (`fixed_step`), of the chosen order (default 4). A reference for
/// the fixed-step methods and for smooth non-stiff problems.
#include "raildyn/integrate/integrator.hpp"
#include "raildyn/integrate/sundials_support.hpp"

namespace raildyn {

class ArkodeErkIntegrator final : public Integrator {
 public:
  ArkodeErkIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options);
  ~ArkodeErkIntegrator() override;
  std::string name() const override { return "arkode"; }
  bool is_fixed_step() const override { return options_.fixed_step; }
  void Initialize(const State& initial) override;
  void AdvanceTo(double t_out, State& state) override;
  IntegratorStatistics Statistics() const override;
  /// With fixed steps, the limits of the Butcher table in use (after Initialize); else unlimited.
  StabilityLimits stability_limits() const override;

 private:
  void Check(int flag, const char* call, double t) const;
  sundials::Context context_;
  FirstOrderSystem system_;
  NVectorPtr y_;
  void* memory_ = nullptr;
  SundialsErrorLog log_;
  double t0_ = 0.0;
};

}  // namespace raildyn
