#pragma once
/// @file
/// Implicit-explicit Newmark method (T. J. R. Hughes, W. K. Liu, "Implicit-explicit finite
/// elements in transient analysis", J. Appl. Mech. 45, 1978, 371-378 and 375-378): the linear
/// structures of the model (the rails: constant lumped mass M_s, stiffness K_s, damping C_s) are
/// integrated implicitly, every other force (bodies, force elements, contact, modal bodies)
/// explicitly, evaluated at the predictor:
///   q~ = q_n + h v_n + h^2 (1/2 - beta) a_n,   v~ = v_n + h (1 - gamma) a_n,   s~ = s_n + h g_n
///   f~ = f(t_{n+1}, q~, v~, s~)      (every force, the structures' -K_s q~ - C_s v~ included)
///   structure coordinates:  (M_s + gamma h C_s + beta h^2 K_s) a_{n+1} = f~_s
///   every other coordinate: M a_{n+1} = f~
///   q_{n+1} = q~ + beta h^2 a_{n+1},  v_{n+1} = v~ + gamma h a_{n+1}
///   s_{n+1} = s_n + h ((1 - gamma) g_n + gamma g~)      (explicit trapezoidal, Heun for gamma = 1/2)
/// One evaluation and one banded solve per structure per step (the matrix is factorised once).
/// With beta = 1/4, gamma = 1/2 (default) the structures' part is the trapezoidal rule,
/// unconditionally stable and second-order; the explicit part is stable for omega h < 2 (central
/// difference) where omega are the frequencies of the explicit forces on their masses. The rail's
/// rotary inertia and short elements, which set h = 1e-5 s for Zhai's method, drop out of the
/// step limit. gamma > 1/2 (with beta = (gamma + 1/2)^2 / 4) adds numerical dissipation at first
/// order.
#include <Eigen/SparseCholesky>

#include "raildyn/integrate/integrator.hpp"
#include "raildyn/model/banded.hpp"

namespace raildyn {

class ImexNewmarkIntegrator final : public FixedStepIntegrator {
 public:
  ImexNewmarkIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options);
  std::string name() const override { return "imex_newmark"; }
  void Initialize(const State& initial) override;
  IntegratorStatistics Statistics() const override;
  /// The explicit part's limits; they apply to every coordinate but the structures'.
  StabilityLimits stability_limits() const override;
  std::vector<char> explicit_coordinates() const override;

 private:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  void Step() override;
  const State& current_state() const override { return x_; }
  void ShiftTrack(int shifts) override;
  State x_;
  State predicted_;
  Workspace ws_;
  VectorX a_, g_;
  // per structure: its offset in q and the factorised M_s + gamma h C_s + beta h^2 K_s (banded
  // Cholesky for a beam numbered along its line, else sparse LDL^T)
  std::vector<int> structure_offsets_;
  std::vector<SymmetricBand> band_factors_;
  std::vector<std::unique_ptr<Eigen::SimplicialLDLT<Sparse>>> factors_;
  VectorX rhs_;
  long evaluations_ = 0;
};

}  // namespace raildyn
