#include "raildyn/integrate/cvode_bdf.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <cstdlib>

#include "raildyn/model/errors.hpp"

namespace raildyn {
namespace {

int CvRhs(double t, N_Vector y, N_Vector ydot, void* user_data) {
  return static_cast<FirstOrderSystem*>(user_data)->Rhs(t, y, ydot);
}

int CvJac(double t, N_Vector y, N_Vector, SUNMatrix jac, void* user_data, N_Vector, N_Vector, N_Vector) {
  return static_cast<FirstOrderSystem*>(user_data)->Jacobian(t, y, jac);
}

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

}  // namespace

CvodeBdfIntegrator::CvodeBdfIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options)
    : Integrator(model, options), system_(model) {
  if (options_.linear_solver != "dense" && options_.linear_solver != "sparse")
    throw ModelError("integrator 'cvode': field 'linear_solver' = '" + options_.linear_solver +
                     "' is invalid: expected dense or sparse");
  if (options_.order < 0 || options_.order > 5)
    throw ModelError(InvalidField("integrator", "cvode", "order", FormatNumber(options_.order),
                                  "a maximum BDF order 1..5 (0: 5)"));
  const int n = system_.size();
  y_.reset(N_VNew_Serial(n, context_));
  if (!y_) throw SolverError("cvode: could not allocate the state vector");
  if (options_.linear_solver == "dense") {
    matrix_.reset(SUNDenseMatrix(n, n, context_));
    solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), context_));
  } else {
    matrix_.reset(SUNSparseMatrix(n, n, std::max(1, system_.JacobianNonZeros()), CSC_MAT, context_));
    solver_.reset(SUNLinSol_KLU(y_.get(), matrix_.get(), context_));
  }
  if (!matrix_ || !solver_) throw SolverError("cvode: could not create the " + options_.linear_solver + " linear solver");
  memory_ = CVodeCreate(CV_BDF, context_);
  if (!memory_) throw SolverError("cvode: CVodeCreate failed");
}

CvodeBdfIntegrator::~CvodeBdfIntegrator() {
  if (memory_) CVodeFree(&memory_);
}

void CvodeBdfIntegrator::Check(int flag, const char* call, double t) const {
  CheckSundials(flag, "cvode", call, FlagName(flag), log_, t);
}

void CvodeBdfIntegrator::Initialize(const State& initial) {
  model_->CheckFinite(initial);
  system_.Pack(initial, y_.get());
  system_.set_track_shift(initial.track_shift);
  const double t0 = initial.time;
  if (!initialized_) {
    Check(CVodeInit(memory_, CvRhs, t0, y_.get()), "CVodeInit", t0);
    Check(CVodeSetUserData(memory_, &system_), "CVodeSetUserData", t0);
    Check(CVodeSetErrHandlerFn(memory_, &SundialsErrorLog::Handler, &log_), "CVodeSetErrHandlerFn", t0);
    Check(CVodeSetLinearSolver(memory_, solver_.get(), matrix_.get()), "CVodeSetLinearSolver", t0);
    Check(CVodeSetJacFn(memory_, CvJac), "CVodeSetJacFn", t0);
    initialized_ = true;
  } else {
    Check(CVodeReInit(memory_, t0, y_.get()), "CVodeReInit", t0);
  }
  Check(CVodeSStolerances(memory_, options_.rtol, options_.atol), "CVodeSStolerances", t0);
  Check(CVodeSetMaxNumSteps(memory_, options_.max_num_steps), "CVodeSetMaxNumSteps", t0);
  if (options_.order > 0) Check(CVodeSetMaxOrd(memory_, options_.order), "CVodeSetMaxOrd", t0);
  if (options_.max_step > 0) Check(CVodeSetMaxStep(memory_, options_.max_step), "CVodeSetMaxStep", t0);
  if (options_.step > 0) Check(CVodeSetInitStep(memory_, options_.step), "CVodeSetInitStep", t0);
}

void CvodeBdfIntegrator::AdvanceTo(double t_out, State& state) {
  double t_reached = t_out;
  const int flag = CVode(memory_, t_out, y_.get(), &t_reached, CV_NORMAL);
  system_.RethrowPending();
  Check(flag, "CVode", t_reached);
  system_.Unpack(t_out, y_.get(), state);
  model_->CheckFinite(state, options_.divergence_limit);
  const int shifts = TrackShiftsDue(*model_, window_, state);
  if (shifts > 0) {  // relabel and restart the solver's history at the output time
    ShiftState(window_, shifts, state, shift_scratch_);
    track_shifts_ += shifts;
    system_.set_track_shift(state.track_shift);
    system_.Pack(state, y_.get());
    Check(CVodeReInit(memory_, t_out, y_.get()), "CVodeReInit", t_out);
  }
}

IntegratorStatistics CvodeBdfIntegrator::Statistics() const {
  long steps = 0, nfe = 0, setups = 0, fails = 0, iters = 0, conv_fails = 0, jevals = 0;
  int order = 0;
  double last = 0.0;
  if (initialized_) {
    CVodeGetNumSteps(memory_, &steps);
    CVodeGetNumRhsEvals(memory_, &nfe);
    CVodeGetNumLinSolvSetups(memory_, &setups);
    CVodeGetNumErrTestFails(memory_, &fails);
    CVodeGetNumNonlinSolvIters(memory_, &iters);
    CVodeGetNumNonlinSolvConvFails(memory_, &conv_fails);
    CVodeGetNumJacEvals(memory_, &jevals);
    CVodeGetLastOrder(memory_, &order);
    CVodeGetLastStep(memory_, &last);
  }
  return {{"steps", static_cast<double>(steps)},
          {"rhs_evaluations", static_cast<double>(nfe)},
          {"linear_solver_setups", static_cast<double>(setups)},
          {"error_test_failures", static_cast<double>(fails)},
          {"newton_iterations", static_cast<double>(iters)},
          {"newton_convergence_failures", static_cast<double>(conv_fails)},
          {"jacobian_evaluations", static_cast<double>(jevals)},
          {"last_order", static_cast<double>(order)},
          {"last_step_size", last},
          {"rtol", options_.rtol},
          {"atol", options_.atol},
          {"sparse_linear_solver", options_.linear_solver == "sparse" ? 1.0 : 0.0}};
}

}  // namespace raildyn
