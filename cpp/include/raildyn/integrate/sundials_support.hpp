#pragma once
/// @file
/// RAII and the first-order system shared by the SUNDIALS-based solvers (ARKODE, CVODE, KINSOL).
/// y = (q, v, s);  y' = (v, M^-1 f(t, q, v, s), g(t, q, v, s)). Every return code is checked;
/// an exception raised inside a callback is stored and rethrown once the solver has returned.
#include <sundials/sundials_context.hpp>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <exception>
#include <memory>
#include <string>

#include "raildyn/model/jacobian.hpp"
#include "raildyn/model/model.hpp"

namespace raildyn {

struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct SUNMatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SUNLinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using SUNMatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, SUNMatrixDeleter>;
using SUNLinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SUNLinearSolverDeleter>;

/// Collects the last message of a SUNDIALS error handler (instead of printing it).
struct SundialsErrorLog {
  std::string last_message;
  static void Handler(int error_code, const char* module, const char* function, char* msg, void* data);
};

/// Throws SolverError "<solver>: <call> failed with <FLAG> (code) at t = ...: <message>" if flag < 0.
void CheckSundials(int flag, const std::string& solver, const std::string& call,
                   const std::string& flag_name, const SundialsErrorLog& log, double time);

/// Copies a sparse Eigen matrix into a SUNDIALS sparse (CSC) or dense matrix.
void CopyToSunMatrix(const SparseMatrix& source, SUNMatrix target);

class FirstOrderSystem {
 public:
  explicit FirstOrderSystem(std::shared_ptr<const Model> model);
  int size() const { return 2 * n_ + ns_; }
  const Model& model() const { return *model_; }
  void Pack(const State& state, N_Vector y) const;
  void Unpack(double t, N_Vector y, State& state) const;
  /// y' = F(t, y). Returns 0, or -1 with the exception stored (non-finite result: DivergenceError).
  int Rhs(double t, N_Vector y, N_Vector ydot);
  /// J = dF/dy into a dense or sparse SUNMatrix. Returns 0 or -1 with the exception stored.
  int Jacobian(double t, N_Vector y, SUNMatrix jac);
  /// Static residual for equilibrium: z = (q, s), R = (f(q, 0, s), g(q, 0, s)).
  int StaticResidual(N_Vector z, N_Vector r);
  int StaticJacobian(N_Vector z, SUNMatrix jac);
  /// Sparse static Jacobian [[-K, Fs], [Gq, Gs]] at v = 0, moving markers frozen at the state's
  /// time (MovingMarkers::kAtTime); with `velocity_jacobian`, also d(f, g)/dv = [[-C, 0], [Gv, 0]]
  /// in the same (n + ns) square layout.
  SparseMatrix CalcStaticJacobian(const State& state, SparseMatrix* velocity_jacobian = nullptr);
  void RethrowPending();
  bool has_pending() const { return static_cast<bool>(pending_); }
  long rhs_evaluations() const { return rhs_evaluations_; }
  long jacobian_evaluations() const { return jacobian_evaluations_; }
  /// Number of structural non-zeros of the first-order Jacobian (for sparse matrix allocation).
  int JacobianNonZeros();
  int StaticJacobianNonZeros(double time);  ///< at the reference state at `time`
  State& scratch_state() { return x_; }
  /// The track window's shift that every unpacked state carries (see track_window.hpp).
  void set_track_shift(double shift) { track_shift_ = shift; }
  /// The irregularity's scale of every evaluation (Workspace::irregularity_scale).
  void set_irregularity_scale(double scale) { ws_.irregularity_scale = scale; }

 private:
  void CheckResult(double t, const VectorX& values, const char* what);
  void UnpackStatic(N_Vector z);  // z = (q, s), v = 0
  std::shared_ptr<const Model> model_;
  int n_ = 0, ns_ = 0;
  State x_;
  Workspace ws_;
  std::exception_ptr pending_;
  long rhs_evaluations_ = 0, jacobian_evaluations_ = 0;
  double track_shift_ = 0.0;
};

}  // namespace raildyn
