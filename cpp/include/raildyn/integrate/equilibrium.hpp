#pragma once
/// @file
/// Static equilibrium (preload): find q and s with v = 0 such that
///   R(z) = (f(t0, q, 0, s), g(t0, q, 0, s)) = 0,   z = (q, s),
/// at the fixed time t0 of the start: a moving marker (a rail point under a wheel) stays where it
/// is at t0, so a car on a flexible track settles together with the track (the marker's
/// velocity at v = 0 keeps its convective part V dJ/dx q, as in the dynamics at t0).
///
/// Method "newton": Newton's method with the sparse static Jacobian J = dR/dz =
/// [[-K, Fs], [Gq, Gs]] (sparse LU), every step
///   1. bounded so that every element stays inside its range (ForceElement::CalcStepLimit: a
///      wheel-rail contact inside its contact table, its wheel's height changing by at most
///      2 mm): z + lambda dz, lambda <= the smallest limit;
///   2. with a backtracking line search on max |R_i| that takes only a lower residual (a trial
///      the model refuses counts as worse; a step the bounds cut below 1e-3 of itself is not
///      taken: it points along a nearly free motion);
///   3. when Newton stalls (a singular J, e.g. a wheelset lifted off both rails; a step that no
///      backtracking makes better), pseudo-transient continuation (Kelley and Keyes, SIAM J.
///      Numer. Anal. 35 (1998) 508-523) as the implicit Euler step from rest of the damped motion
///      M q'' = f(q, q', s), s' = g(q, q', s) with q' = dq / tau, q'' = dq / tau^2:
///        [[-K - C / tau - M_d / tau^2, Fs], [Gq + Gv / tau, Gs - I / tau]] dz = -R
///      (M_d: the mass matrix's diagonal; C = -df/dv, Gv = dg/dv). A free motion falls a bounded
///      distance g tau^2 instead of an infinite one, and the damping (the suspension's and the
///      creep forces' at the travel speed) keeps the circulatory creep stiffness (a yaw angle's
///      lateral force) from the flutter that the undamped steps show. Its steps are taken as
///      they are (bounded);
///      tau starts at tau0, follows the residual's ratio ("switched evolution relaxation",
///      tau_k+1 = tau_k |R_k| / |R_k+1|, Mulder and van Leer 1985) clamped to [0.2, 10] and at
///      least doubling while the residual does not rise, shrinks as sqrt(f) after a step the
///      bounds cut to a fraction f and by 10 after a refused one; beyond 1e4 tau0 the step is
///      Newton's again.
/// Continuation from the smooth track (EquilibriumOptions::continuation). Method "kinsol":
/// SUNDIALS KINSOL (line search, KLU) without the bounds and the continuations.
///
/// Before solving, every element checks the start (ForceElement::CheckStaticStart): a start
/// outside an element's range (a shift beyond a contact table) or with no wheel on its rail is
/// refused with what is wrong and how to start. Coordinates without any stiffness (a free
/// rigid-body motion) make the problem singular: they are named in the error.
#include <map>
#include <string>
#include <vector>

#include "raildyn/model/model.hpp"

namespace raildyn {

struct EquilibriumOptions {
  std::string method = "newton";  ///< "newton" or "kinsol"
  double tolerance = 1e-8;        ///< on the scaled residual max |f_i| / force scale
  int max_iterations = 100;
  /// Coordinates held at their start values (e.g. a wheelset's spin perturbation, which has no
  /// static stiffness); their residual, the force that would hold them, is left unbalanced.
  /// Only with method "newton".
  std::vector<int> held;
  /// Continuation from the smooth track (newton only; kinsol ignores it). The contacts read the
  /// irregularity times a scale lambda (Workspace::irregularity_scale). When the start does not
  /// sit on the irregular track (a wheel off its rail, a shift beyond a table) but does on the
  /// smooth one, solve at lambda = 0 first (the start is checked there), then ramp lambda to 1,
  /// each stage from the tangent predictor z - J^-1 dR/dlambda dlambda, a failed stage retried
  /// at half the increment (down to 1/16, at most 8 retries); otherwise solve at lambda = 1 and
  /// ramp only if that fails.
  bool continuation = true;
  /// First pseudo-time step tau0 of the pseudo-transient continuation [s] (newton only).
  double pseudo_time_step = 0.01;
};

struct EquilibriumResult {
  State state;
  int iterations = 0;
  double residual = 0.0;  ///< final max-norm of the residual [N, N m, ...]
  /// iterations, newton_steps, pseudo_transient_steps, bounded_steps (steps cut to an element's
  /// range), continuation_stages, continuation_retries, residual_evaluations, jacobian_evaluations
  std::map<std::string, double> statistics;
};

EquilibriumResult SolveEquilibrium(std::shared_ptr<const Model> model, const State& initial,
                                   const EquilibriumOptions& options = {});

}  // namespace raildyn
