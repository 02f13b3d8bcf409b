#include "raildyn/integrate/sundials_support.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <cstdlib>

#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"

namespace raildyn {

void SundialsErrorLog::Handler(int, const char* module, const char* function, char* msg, void* data) {
  auto* log = static_cast<SundialsErrorLog*>(data);
  log->last_message = std::string(module ? module : "") + "." + (function ? function : "") + ": " +
                      (msg ? msg : "");
}

void CheckSundials(int flag, const std::string& solver, const std::string& call,
                   const std::string& flag_name, const SundialsErrorLog& log, double time) {
  if (flag >= 0) return;
  throw SolverError(solver + ": " + call + " failed with " + flag_name + " (" + std::to_string(flag) +
                    ") at t = " + FormatNumber(time) + " s" +
                    (log.last_message.empty() ? "" : ": " + log.last_message));
}

void CopyToSunMatrix(const SparseMatrix& source, SUNMatrix target) {
  if (SUNMatGetID(target) == SUNMATRIX_DENSE) {
    SUNMatZero(target);
    for (int c = 0; c < source.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(source, c); it; ++it)
        SM_ELEMENT_D(target, it.row(), it.col()) = it.value();
    return;
  }
  SparseMatrix m = source;
  m.makeCompressed();
  const sunindextype nnz = m.nonZeros();
  if (SM_NNZ_S(target) < nnz && SUNSparseMatrix_Reallocate(target, nnz) != 0)
    throw SolverError("sparse Jacobian: could not allocate " + std::to_string(nnz) + " non-zeros");
  sunindextype* colptrs = SM_INDEXPTRS_S(target);
  sunindextype* rows = SM_INDEXVALS_S(target);
  double* data = SM_DATA_S(target);
  for (int c = 0; c <= m.cols(); ++c) colptrs[c] = m.outerIndexPtr()[c];
  for (sunindextype k = 0; k < nnz; ++k) {
    rows[k] = m.innerIndexPtr()[k];
    data[k] = m.valuePtr()[k];
  }
}

FirstOrderSystem::FirstOrderSystem(std::shared_ptr<const Model> model)
    : model_(std::move(model)), n_(model_->num_coordinates()), ns_(model_->num_internal_states()),
      x_(model_->MakeState()), ws_(model_->MakeWorkspace()) {}

void FirstOrderSystem::Pack(const State& state, N_Vector y) const {
  double* d = N_VGetArrayPointer(y);
  Eigen::Map<VectorX>(d, n_) = state.q;
  Eigen::Map<VectorX>(d + n_, n_) = state.v;
  Eigen::Map<VectorX>(d + 2 * n_, ns_) = state.s;
}

void FirstOrderSystem::Unpack(double t, N_Vector y, State& state) const {
  const double* d = N_VGetArrayPointer(y);
  state.time = t;
  state.track_shift = track_shift_;
  state.q = Eigen::Map<const VectorX>(d, n_);
  state.v = Eigen::Map<const VectorX>(d + n_, n_);
  state.s = Eigen::Map<const VectorX>(d + 2 * n_, ns_);
}

void FirstOrderSystem::CheckResult(double t, const VectorX& values, const char* what) {
  if (values.allFinite()) return;
  for (int i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i])) continue;
    const bool coordinate = i < n_;
    const std::string component = coordinate ? model_->coordinate_owner(i) : model_->internal_state_owner(i - n_);
    const std::string name = coordinate ? model_->coordinate_names()[i] : model_->internal_state_names()[i - n_];
    throw DivergenceError(t, component, std::string("non-finite ") + what + " of " + name + " = " +
                                            FormatNumber(values[i]));
  }
}

int FirstOrderSystem::Rhs(double t, N_Vector y, N_Vector ydot) {
  try {
    Unpack(t, y, x_);
    model_->CheckFinite(x_);
    Evaluate(*model_, x_, ws_, EvaluationScope::kDynamics);
    ++rhs_evaluations_;
    CheckFiniteEvaluation(*model_, x_, ws_);
    double* d = N_VGetArrayPointer(ydot);
    Eigen::Map<VectorX>(d, n_) = x_.v;
    Eigen::Map<VectorX>(d + n_, n_) = ws_.accelerations;
    Eigen::Map<VectorX>(d + 2 * n_, ns_) = ws_.internal_state_derivatives;
    return 0;
  } catch (...) {
    if (!pending_) pending_ = std::current_exception();
    return -1;
  }
}

int FirstOrderSystem::Jacobian(double t, N_Vector y, SUNMatrix jac) {
  try {
    Unpack(t, y, x_);
    const SystemJacobian sj = CalcSystemJacobian(*model_, x_, ws_);
    ++jacobian_evaluations_;
    CopyToSunMatrix(FirstOrderJacobian(*model_, sj), jac);
    return 0;
  } catch (...) {
    if (!pending_) pending_ = std::current_exception();
    return -1;
  }
}

SparseMatrix FirstOrderSystem::CalcStaticJacobian(const State& state, SparseMatrix* velocity_jacobian) {
  const SystemJacobian sj = CalcSystemJacobian(*model_, state, ws_, MovingMarkers::kAtTime);
  ++jacobian_evaluations_;
  std::vector<Eigen::Triplet<double>> t;
  auto add = [&](const SparseMatrix& m, int r0, int c0, double scale) {
    for (int c = 0; c < m.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(m, c); it; ++it)
        t.emplace_back(r0 + it.row(), c0 + it.col(), scale * it.value());
  };
  if (velocity_jacobian) {  // d(f, g)/dv = [[-C], [Gv]], padded to the columns of z = (q, s)
    add(sj.C, 0, 0, -1.0);
    add(sj.Gv, n_, 0, 1.0);
    velocity_jacobian->resize(n_ + ns_, n_ + ns_);
    velocity_jacobian->setFromTriplets(t.begin(), t.end());
    t.clear();
  }
  add(sj.K, 0, 0, -1.0);
  add(sj.Fs, 0, n_, 1.0);
  add(sj.Gq, n_, 0, 1.0);
  add(sj.Gs, n_, n_, 1.0);
  SparseMatrix j(n_ + ns_, n_ + ns_);
  j.setFromTriplets(t.begin(), t.end());
  return j;
}

void FirstOrderSystem::UnpackStatic(N_Vector z) {
  const double* d = N_VGetArrayPointer(z);
  x_.q = Eigen::Map<const VectorX>(d, n_);
  x_.v.setZero();
  x_.s = Eigen::Map<const VectorX>(d + n_, ns_);
}

int FirstOrderSystem::StaticResidual(N_Vector z, N_Vector r) {
  try {
    UnpackStatic(z);
    model_->CheckFinite(x_);
    Evaluate(*model_, x_, ws_, EvaluationScope::kDynamics);
    ++rhs_evaluations_;
    CheckResult(x_.time, ws_.f_total, "force");
    double* out = N_VGetArrayPointer(r);
    Eigen::Map<VectorX>(out, n_) = ws_.f_total;
    Eigen::Map<VectorX>(out + n_, ns_) = ws_.internal_state_derivatives;
    return 0;
  } catch (...) {
    if (!pending_) pending_ = std::current_exception();
    return -1;
  }
}

int FirstOrderSystem::StaticJacobian(N_Vector z, SUNMatrix jac) {
  try {
    UnpackStatic(z);
    CopyToSunMatrix(CalcStaticJacobian(x_), jac);
    return 0;
  } catch (...) {
    if (!pending_) pending_ = std::current_exception();
    return -1;
  }
}

int FirstOrderSystem::JacobianNonZeros() {
  State zero = model_->MakeState();
  return static_cast<int>(FirstOrderJacobian(*model_, CalcSystemJacobian(*model_, zero, ws_)).nonZeros());
}

int FirstOrderSystem::StaticJacobianNonZeros(double time) {
  State zero = model_->MakeState();
  zero.time = time;
  return static_cast<int>(CalcStaticJacobian(zero).nonZeros());
}

void FirstOrderSystem::RethrowPending() {
  if (!pending_) return;
  std::exception_ptr p = pending_;
  pending_ = nullptr;
  std::rethrow_exception(p);
}

}  // namespace raildyn
