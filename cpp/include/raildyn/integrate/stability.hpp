#pragma once
/// @file
/// The step an explicit method can take on a model: the hint of a DivergenceError.
///
/// Test equations (unit mass): an undamped mode x'' = -omega^2 x and a damped one x'' = -c x'.
/// A fixed-step method is stable on them for omega h < oscillation and c h < decay, its
/// StabilityLimits, found from the spectral radius of its amplification matrix G(omega h, c h)
/// (one step maps (x, h v, h^2 a) to the next): Zhai's method with psi = phi = 1/2 gives 2 and 1
/// (W. Zhai, Int. J. Numer. Meth. Eng. 39, 1996, states omega h <= 2 for the undamped case); the
/// explicit part of imex_newmark with beta = 1/4, gamma = 1/2 gives 2 and 2 (central difference);
/// ARKODE's fixed-step explicit Runge-Kutta methods from their Butcher tables (classical RK4:
/// 2.83 and 2.79). Implicit and error-controlled methods have no limit (infinity).
///
/// The model's fastest mode about a state: power iteration on M^-1 K and on M^-1 C, where K x and
/// C x are finite differences of the accelerations along x (matrix-free; `iterations`
/// evaluations each), restricted to the coordinates a method integrates explicitly. It gives
/// omega_max = sqrt(|lambda_max(M^-1 K)|), c_max = |lambda_max(M^-1 C)| and the coordinate with the
/// largest share m_i x_i^2 of each mode. A power iteration approaches the largest eigenvalue from
/// below: the stable step it gives is an estimate ("about"), not a bound. Used after a failure
/// only, never per step.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "raildyn/model/model.hpp"

namespace raildyn {

class Integrator;
class DivergenceError;

struct StabilityLimits {
  double oscillation = std::numeric_limits<double>::infinity();  ///< stable for omega h below this
  double decay = std::numeric_limits<double>::infinity();        ///< stable for c h below this
};

/// The limits of a method whose spectral radius on the test equations is radius(omega h, c h):
/// the first omega h (at c = 0) and the first c h (at omega = 0) where it exceeds 1 + 1e-9, by a
/// scan up to 10 refined by bisection (10 if stable throughout).
StabilityLimits LimitsOfSpectralRadius(const std::function<double(double omega_h, double c_h)>& radius);
/// The same for a one-step map x_{n+1} = G(omega h, c h) x_n.
StabilityLimits LimitsOfAmplification(const std::function<Eigen::Matrix3d(double omega_h, double c_h)>& amplification);
/// The spectral radius of an explicit Runge-Kutta method (strictly lower triangular `a`, weights
/// `b`) on the test equations: max |R(z)| over z = h lambda, lambda the roots of
/// lambda^2 + c lambda + omega^2 = 0, with R(z) = 1 + z b^T (I - z A)^-1 1.
double RungeKuttaRadius(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double omega_h, double c_h);

/// The amplification matrix of Zhai's method on the state (x_n, h v_n, h^2 a_{n-1}).
Eigen::Matrix3d ZhaiAmplification(double psi, double phi, double omega_h, double c_h);
/// The amplification matrix of the explicit part of the Newmark predictor-corrector (imex_newmark)
/// on the state (x_n, h v_n, h^2 a_n).
Eigen::Matrix3d ExplicitNewmarkAmplification(double beta, double gamma, double omega_h, double c_h);

struct FastestMode {
  double omega = 0.0;          ///< largest sqrt(|eigenvalue|) of M^-1 K [rad/s]
  int omega_coordinate = -1;   ///< the coordinate with the largest share of that mode
  double rate = 0.0;           ///< largest |eigenvalue| of M^-1 C [1/s]
  int rate_coordinate = -1;
};

/// See the file comment. `explicit_coordinates`: 1 for a coordinate to include (empty: all).
FastestMode EstimateFastestMode(const Model& model, const State& at, const std::vector<char>& explicit_coordinates,
                                int iterations = 60);

/// The hint of a DivergenceError `error` of a run by `integrator` that started at `start`: the
/// step against the stable step of the fastest mode for an explicit method ("h = 1e-3 s is above
/// the stable step of zhai, about 2.7e-5 s, ...: reduce the step"), or, when the step is within
/// it or the method has no limit, where else to look. Never throws (an empty hint if the estimate
/// fails).
std::string DivergenceHint(const Model& model, const Integrator& integrator, const State& start,
                           const DivergenceError& error);

}  // namespace raildyn
