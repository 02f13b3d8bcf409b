#pragma once
/// @file
/// SUNDIALS CVODE, BDF of variable order (1-5) and step with Newton iteration, on
/// y' = F(t, y). Linear solver "dense" (SUNDIALS dense LU) or "sparse" (KLU), both with the
/// element-assembled Jacobian (see model/jacobian.hpp). The stiff reference integrator.
#include "raildyn/integrate/integrator.hpp"
#include "raildyn/integrate/sundials_support.hpp"

namespace raildyn {

class CvodeBdfIntegrator final : public Integrator {
 public:
  CvodeBdfIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options);
  ~CvodeBdfIntegrator() override;
  std::string name() const override { return "cvode"; }
  bool is_fixed_step() const override { return false; }
  void Initialize(const State& initial) override;
  void AdvanceTo(double t_out, State& state) override;
  IntegratorStatistics Statistics() const override;

 private:
  void Check(int flag, const char* call, double t) const;
  sundials::Context context_;
  FirstOrderSystem system_;
  NVectorPtr y_;
  SUNMatrixPtr matrix_;
  SUNLinearSolverPtr solver_;
  void* memory_ = nullptr;
  SundialsErrorLog log_;
  bool initialized_ = false;
};

}  // namespace raildyn
