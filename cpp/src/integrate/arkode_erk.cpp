#include "raildyn/integrate/arkode_erk.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>

#include <cstdlib>

#include "raildyn/model/errors.hpp"

namespace raildyn {
namespace {

int ErkRhs(double t, N_Vector y, N_Vector ydot, void* user_data) {
  return static_cast<FirstOrderSystem*>(user_data)->Rhs(t, y, ydot);
}

std::string FlagName(int flag) {
  char* name = ERKStepGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

}  // namespace

ArkodeErkIntegrator::ArkodeErkIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options)
    : Integrator(model, options), system_(model) {
  y_.reset(N_VNew_Serial(system_.size(), context_));
  if (!y_) throw SolverError("arkode: could not allocate the state vector");
}

ArkodeErkIntegrator::~ArkodeErkIntegrator() {
  if (memory_) ERKStepFree(&memory_);
}

void ArkodeErkIntegrator::Check(int flag, const char* call, double t) const {
  CheckSundials(flag, "arkode", call, FlagName(flag), log_, t);
}

void ArkodeErkIntegrator::Initialize(const State& initial) {
  model_->CheckFinite(initial);
  system_.Pack(initial, y_.get());
  system_.set_track_shift(initial.track_shift);
  t0_ = initial.time;
  if (memory_) ERKStepFree(&memory_);
  memory_ = ERKStepCreate(ErkRhs, initial.time, y_.get(), context_);
  if (!memory_) throw SolverError("arkode: ERKStepCreate failed");
  Check(ERKStepSetUserData(memory_, &system_), "ERKStepSetUserData", t0_);
  Check(ERKStepSetErrHandlerFn(memory_, &SundialsErrorLog::Handler, &log_), "ERKStepSetErrHandlerFn", t0_);
  Check(ERKStepSStolerances(memory_, options_.rtol, options_.atol), "ERKStepSStolerances", t0_);
  Check(ERKStepSetMaxNumSteps(memory_, options_.max_num_steps), "ERKStepSetMaxNumSteps", t0_);
  if (options_.order > 0) Check(ERKStepSetOrder(memory_, options_.order), "ERKStepSetOrder", t0_);
  if (options_.max_step > 0) Check(ERKStepSetMaxStep(memory_, options_.max_step), "ERKStepSetMaxStep", t0_);
  if (options_.fixed_step) {
    Check(ERKStepSetFixedStep(memory_, options_.step), "ERKStepSetFixedStep", t0_);
  } else if (options_.step > 0) {
    Check(ERKStepSetInitStep(memory_, options_.step), "ERKStepSetInitStep", t0_);
  }
}

void ArkodeErkIntegrator::AdvanceTo(double t_out, State& state) {
  double t_reached = t_out;
  if (options_.fixed_step) Check(ERKStepSetStopTime(memory_, t_out), "ERKStepSetStopTime", t_out);
  const int flag = ERKStepEvolve(memory_, t_out, y_.get(), &t_reached, ARK_NORMAL);
  system_.RethrowPending();
  Check(flag, "ERKStepEvolve", t_reached);
  system_.Unpack(t_out, y_.get(), state);
  model_->CheckFinite(state, options_.divergence_limit);
  // The window shifts at output times (the solver's history is restarted after a relabelling).
  const int shifts = TrackShiftsDue(*model_, window_, state);
  if (shifts > 0) {
    ShiftState(window_, shifts, state, shift_scratch_);
    track_shifts_ += shifts;
    system_.set_track_shift(state.track_shift);
    system_.Pack(state, y_.get());
    Check(ERKStepReInit(memory_, ErkRhs, t_out, y_.get()), "ERKStepReInit", t_out);
  }
}

StabilityLimits ArkodeErkIntegrator::stability_limits() const {
  ARKodeButcherTable table = nullptr;
  if (!options_.fixed_step || !memory_ || ERKStepGetCurrentButcherTable(memory_, &table) != ARK_SUCCESS || !table)
    return {};
  const int s = table->stages;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(s, s);
  Eigen::VectorXd b(s);
  for (int i = 0; i < s; ++i) {
    b[i] = table->b[i];
    for (int j = 0; j < i; ++j) a(i, j) = table->A[i][j];
  }
  return LimitsOfSpectralRadius([&](double w, double c) { return RungeKuttaRadius(a, b, w, c); });
}

IntegratorStatistics ArkodeErkIntegrator::Statistics() const {
  long steps = 0, attempts = 0, nfe = 0, fails = 0;
  double last = 0.0;
  if (memory_) {
    ERKStepGetNumSteps(memory_, &steps);
    ERKStepGetNumStepAttempts(memory_, &attempts);
    ERKStepGetNumRhsEvals(memory_, &nfe);
    ERKStepGetNumErrTestFails(memory_, &fails);
    ERKStepGetLastStep(memory_, &last);
  }
  return {{"steps", static_cast<double>(steps)},
          {"step_attempts", static_cast<double>(attempts)},
          {"rhs_evaluations", static_cast<double>(nfe)},
          {"error_test_failures", static_cast<double>(fails)},
          {"last_step_size", last},
          {"track_shifts", static_cast<double>(track_shifts_)},
          {"rtol", options_.rtol},
          {"atol", options_.atol}};
}

}  // namespace raildyn
