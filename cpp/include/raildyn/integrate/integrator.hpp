#pragma once
/// @file
/// One interface for all time integrators, chosen per run by name:
///   "zhai"               Zhai's explicit two-step method (Zhai 1996), fixed step
///   "newmark"            Newmark-beta (implicit, Newton with the sparse Jacobian), fixed step
///   "generalized_alpha"  Chung-Hulbert generalised-alpha (implicit), fixed step
///   "arkode"             SUNDIALS ARKODE explicit Runge-Kutta (ERKStep), adaptive or fixed step
///   "cvode"              SUNDIALS CVODE BDF, adaptive, dense or sparse (KLU) linear solver
/// The second-order system integrated is  q' = v,  M v' = f(t, q, v, s),  s' = g(t, q, v, s).
#include <map>
#include <memory>
#include <string>

#include "raildyn/integrate/stability.hpp"
#include "raildyn/integrate/track_window.hpp"
#include "raildyn/model/model.hpp"

namespace raildyn {

struct IntegratorOptions {
  std::string method = "zhai";
  double step = 1e-4;  ///< fixed step [s]; initial step for adaptive methods (0: solver's choice)
  // Zhai
  double psi = 0.5;
  double phi = 0.5;
  // Newmark-beta
  double beta = 0.25;
  double gamma = 0.5;
  /// imex_newmark: the linear track implicit (rails, sleepers, ballast, slabs with the pads',
  /// supports' and mortar's own terms; linear_blocks.hpp), else the structures' own K, C only
  bool implicit_track = true;
  /// imex_newmark: a contact on a flexible rail implicit on both sides (the body on its far side,
  /// a wheelset or a wheel, solved with the rails' blocks), else on the rail's side only
  bool implicit_contacts = true;
  /// imex_newmark: explicit bodies joined by linear couplings stiff at the step (a wheelset and
  /// its axle boxes on their bearings; linear_blocks.hpp StiffBodyGroups) solved as one implicit
  /// group with the couplings' K and C, the contacts' Woodbury using the group's A_G^-1
  bool implicit_stiff_couplings = true;
  /// imex_newmark: the implicit blocks solved in sequence (slabs and stiff groups, then the rails
  /// with their contacts), each with the linear couplings to those solved before it at t_{n+1}
  /// (one block Gauss-Seidel sweep: a rail on a slab's pads stable at any step), else every
  /// coupling between blocks at the predictor (block Jacobi: the flagship's slab track stable
  /// to about 7e-4 s)
  bool sequential_blocks = true;
  /// imex_newmark: the acceleration channels read the step's own a_{n+1} (the blocks' from their
  /// implicit solve, the explicit coordinates' M^-1 f~), else a whole evaluation at each sample
  bool step_accelerations = true;
  // generalised-alpha: spectral radius at infinite frequency, 0..1
  double rho_infinity = 0.8;
  // Newton (implicit fixed-step methods)
  int max_newton_iterations = 8;
  double newton_rtol = 1e-8;
  double newton_atol = 1e-12;
  // SUNDIALS
  double rtol = 1e-6;
  double atol = 1e-9;
  double max_step = 0.0;      ///< 0: unlimited
  long max_num_steps = 500000;  ///< per output interval
  std::string linear_solver = "dense";  ///< CVODE: "dense" or "sparse" (KLU)
  int order = 0;              ///< ARKODE ERK order (0: default 4); CVODE maximum BDF order (0: 5)
  bool fixed_step = false;    ///< ARKODE: fixed steps of `step`
  /// A coordinate or velocity of magnitude >= this after a step (per output time for the
  /// SUNDIALS methods) is a runaway: DivergenceError (m, rad, m/s, rad/s; inf: only non-finite
  /// values). 1e4 is far beyond any coordinate of the small-displacement model in its
  /// track-following frame (raise it for, e.g., the pitch angle of a wheel sliding for minutes).
  double divergence_limit = 1e4;
  /// Wall time per stage (kinematics, force elements, generalised forces, accelerations, the
  /// implicit solves; the run's sampling and output) in the statistics as "seconds_*" (a clock
  /// read per stage: about 0.2 us per step).
  bool profile = false;
};

/// Solver statistics, stored with the results ("steps", "rhs_evaluations", ...).
using IntegratorStatistics = std::map<std::string, double>;

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual bool is_fixed_step() const = 0;
  /// The fixed step, or the initial step of an adaptive method [s].
  double step() const { return options_.step; }
  const IntegratorOptions& options() const { return options_; }
  const Model& model() const { return *model_; }

  /// Starts from `initial` (its time included).
  virtual void Initialize(const State& initial) = 0;
  /// Integrates to t_out and writes the state there into `state`. Throws DivergenceError when
  /// the state becomes non-finite, SolverError when the solver fails.
  virtual void AdvanceTo(double t_out, State& state) = 0;
  virtual IntegratorStatistics Statistics() const = 0;
  /// The method's own accelerations of every coordinate at the state last written by AdvanceTo
  /// (or Initialize), where it has them as part of its solution (imex_newmark's a_{n+1}); the
  /// sensors read them instead of evaluating the model again. nullptr: the method has none.
  virtual const VectorX* accelerations() const { return nullptr; }
  /// The method's stability on the test equations (stability.hpp): unlimited (infinity) for an
  /// implicit or error-controlled method. For the hint of a DivergenceError, not per step.
  virtual StabilityLimits stability_limits() const { return {}; }
  /// 1 for the coordinates the limits apply to (integrated explicitly); empty: all of them.
  virtual std::vector<char> explicit_coordinates() const { return {}; }
  /// Lets the track travel with the vehicle (see track_window.hpp); validated against the model.
  void SetTrackWindow(TrackWindow window);
  long track_shifts() const { return track_shifts_; }
  /// The stage times of a profiled run (IntegratorOptions::profile), added to `statistics`.
  void AddStageTimes(IntegratorStatistics& statistics) const;

 protected:
  Integrator(std::shared_ptr<const Model> model, IntegratorOptions options);
  std::shared_ptr<const Model> model_;
  IntegratorOptions options_;
  TrackWindow window_;
  long track_shifts_ = 0;
  VectorX shift_scratch_;
  StageTimes stage_times_;    // the evaluations' (Workspace::timing points here when profiling)
  double solve_seconds_ = 0;  // a method's own solves (imex_newmark's implicit blocks)
};

/// Base of the fixed-step methods: time is t0 + k h (no accumulation), and an output time must be
/// a whole number of steps from the start.
class FixedStepIntegrator : public Integrator {
 public:
  bool is_fixed_step() const override { return true; }
  void AdvanceTo(double t_out, State& state) override;

 protected:
  using Integrator::Integrator;
  /// One step from current_state() at t0 + k h to t0 + (k + 1) h; increments steps_.
  virtual void Step() = 0;
  virtual const State& current_state() const = 0;
  /// Relabels the integrator's state and history for `shifts` window shifts.
  virtual void ShiftTrack(int shifts) = 0;
  double t0_ = 0.0;
  long steps_ = 0;
};

/// Throws ModelError naming the field for an unknown method or an invalid option.
std::unique_ptr<Integrator> MakeIntegrator(std::shared_ptr<const Model> model,
                                           const IntegratorOptions& options);

/// Sets the internal states of force elements to their equilibrium for the state's q and v.
void InitializeInternalStates(const Model& model, State& state);

}  // namespace raildyn
