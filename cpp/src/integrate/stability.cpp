#include "raildyn/integrate/stability.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <sstream>

#include "raildyn/integrate/integrator.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"

namespace raildyn {

namespace {

constexpr double kScanEnd = 10.0;

double SpectralRadius(const Eigen::Matrix3d& g) {
  return Eigen::EigenSolver<Eigen::Matrix3d>(g, false).eigenvalues().cwiseAbs().maxCoeff();
}

// The first x in (0, kScanEnd] where radius(x) > 1 + 1e-9 (kScanEnd if none).
double FirstUnstable(const std::function<double(double)>& radius) {
  const double tol = 1e-9;
  const int n = 2000;
  double previous = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double x = kScanEnd * i / n;
    if (radius(x) > 1.0 + tol) {
      double lo = previous, hi = x;
      for (int k = 0; k < 50; ++k) {
        const double mid = 0.5 * (lo + hi);
        (radius(mid) > 1.0 + tol ? hi : lo) = mid;
      }
      return hi;
    }
    previous = x;
  }
  return kScanEnd;
}

// Three significant digits: the estimates are "about".
std::string Short(double value) {
  std::ostringstream os;
  os.precision(3);
  os << value;
  return os.str();
}

std::string Frequency(double omega) {
  const double f = omega / (2.0 * M_PI);
  return f >= 1e3 ? Short(f / 1e3) + " kHz" : Short(f) + " Hz";
}

}  // namespace

StabilityLimits LimitsOfSpectralRadius(const std::function<double(double, double)>& radius) {
  StabilityLimits limits;
  limits.oscillation = FirstUnstable([&](double w) { return radius(w, 0.0); });
  limits.decay = FirstUnstable([&](double c) { return radius(0.0, c); });
  return limits;
}

StabilityLimits LimitsOfAmplification(const std::function<Eigen::Matrix3d(double, double)>& amplification) {
  return LimitsOfSpectralRadius([&](double w, double c) { return SpectralRadius(amplification(w, c)); });
}

double RungeKuttaRadius(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, double omega_h, double c_h) {
  using Complex = std::complex<double>;
  const Complex root = std::sqrt(Complex(c_h * c_h - 4.0 * omega_h * omega_h, 0.0));
  double radius = 0.0;
  for (const Complex z : {0.5 * (-c_h + root), 0.5 * (-c_h - root)}) {
    // stages k_i = z (1 + sum_{j<i} a_ij k_j), R = 1 + sum_i b_i k_i
    const int s = static_cast<int>(b.size());
    std::vector<Complex> k(static_cast<size_t>(s));
    Complex r = 1.0;
    for (int i = 0; i < s; ++i) {
      Complex sum = 1.0;
      for (int j = 0; j < i; ++j) sum += a(i, j) * k[static_cast<size_t>(j)];
      k[static_cast<size_t>(i)] = z * sum;
      r += b[i] * k[static_cast<size_t>(i)];
    }
    radius = std::max(radius, std::abs(r));
  }
  return radius;
}

Eigen::Matrix3d ZhaiAmplification(double psi, double phi, double omega_h, double c_h) {
  // h^2 a_n = -(omega h)^2 x_n - (c h) (h v_n); the state's third entry is h^2 a_{n-1}
  const Eigen::RowVector3d a(-omega_h * omega_h, -c_h, 0.0), previous(0.0, 0.0, 1.0);
  Eigen::Matrix3d g;
  g.row(0) = Eigen::RowVector3d(1.0, 1.0, 0.0) + (0.5 + psi) * a - psi * previous;
  g.row(1) = Eigen::RowVector3d(0.0, 1.0, 0.0) + (1.0 + phi) * a - phi * previous;
  g.row(2) = a;
  return g;
}

Eigen::Matrix3d ExplicitNewmarkAmplification(double beta, double gamma, double omega_h, double c_h) {
  // predictor from (x, h v, h^2 a_n), the new acceleration at the predictor, then the corrector
  const Eigen::RowVector3d q(1.0, 1.0, 0.5 - beta), v(0.0, 1.0, 1.0 - gamma);
  const Eigen::RowVector3d a = -omega_h * omega_h * q - c_h * v;
  Eigen::Matrix3d g;
  g.row(0) = q + beta * a;
  g.row(1) = v + gamma * a;
  g.row(2) = a;
  return g;
}

FastestMode EstimateFastestMode(const Model& model, const State& at, const std::vector<char>& explicit_coordinates,
                                int iterations) {
  FastestMode result;
  const int n = model.num_coordinates();
  if (n == 0) return result;
  auto included = [&](int i) { return explicit_coordinates.empty() || explicit_coordinates[static_cast<size_t>(i)]; };
  VectorX mass(n);  // the mass matrix's diagonal, for each coordinate's share of a mode
  for (size_t b = 0; b < model.bodies().size(); ++b)
    mass.segment(model.body_offset(BodyIndex(static_cast<int>(b))), model.bodies()[b].num_dofs()) =
        model.bodies()[b].MassMatrix().diagonal();
  for (size_t s = 0; s < model.structures().size(); ++s)
    mass.segment(model.structure_offset(StructureIndex(static_cast<int>(s))), model.structures()[s].num_dofs()) =
        model.structures()[s].mass();
  Workspace ws = model.MakeWorkspace();
  State trial = at;
  Evaluate(model, trial, ws, EvaluationScope::kDynamics);
  const VectorX a0 = ws.accelerations;
  if (!a0.allFinite()) return result;
  const double eps = 1e-7;  // [m, rad, m/s, rad/s] along a direction of unit maximum norm
  for (const bool velocity : {false, true}) {
    VectorX x(n);
    for (int i = 0; i < n; ++i) x[i] = included(i) ? 1.0 + 0.5 * std::sin(1.7 * i) : 0.0;
    // Rayleigh quotient in the (diagonal) mass metric, x^T M y / x^T M x: exact for the mode
    // once x is one, and closer than |y| / |x| before
    double lambda = 0.0;
    for (int it = 0; it < iterations; ++it) {
      trial = at;
      (velocity ? trial.v : trial.q) += eps * x;
      Evaluate(model, trial, ws, EvaluationScope::kDynamics);
      VectorX y = -(ws.accelerations - a0) / eps;
      for (int i = 0; i < n; ++i)
        if (!included(i)) y[i] = 0.0;
      const double norm = y.lpNorm<Eigen::Infinity>();
      if (!(norm > 0.0) || !std::isfinite(norm)) break;
      const double xx = x.cwiseProduct(mass).dot(x);
      lambda = xx > 0.0 ? std::abs(x.cwiseProduct(mass).dot(y)) / xx : norm;
      x = y / norm;
    }
    int dominant = -1;
    double share = 0.0;
    for (int i = 0; i < n; ++i)
      if (mass[i] * x[i] * x[i] > share) {
        share = mass[i] * x[i] * x[i];
        dominant = i;
      }
    if (velocity) {
      result.rate = lambda;
      result.rate_coordinate = dominant;
    } else {
      result.omega = std::sqrt(lambda);
      result.omega_coordinate = dominant;
    }
  }
  return result;
}

std::string DivergenceHint(const Model& model, const Integrator& integrator, const State& start,
                           const DivergenceError& error) {
  try {
    const StabilityLimits limits = integrator.stability_limits();
    const FastestMode mode = EstimateFastestMode(model, start, integrator.explicit_coordinates());
    auto name = [&](int i) { return i >= 0 ? model.coordinate_names()[static_cast<size_t>(i)] : std::string("?"); };
    const std::string method = integrator.name();
    const std::string where = integrator.explicit_coordinates().empty() ? "" : " of its explicit coordinates";
    const std::string fastest = "the fastest mode" + where + " (about " + Frequency(mode.omega) + ", mostly " +
                                name(mode.omega_coordinate) + ")";
    const double h = integrator.step();
    if (integrator.is_fixed_step() && (std::isfinite(limits.oscillation) || std::isfinite(limits.decay)) &&
        (mode.omega > 0.0 || mode.rate > 0.0)) {
      const double h_oscillation = mode.omega > 0.0 ? limits.oscillation / mode.omega : INFINITY;
      const double h_decay = mode.rate > 0.0 ? limits.decay / mode.rate : INFINITY;
      const bool by_oscillation = h_oscillation <= h_decay;
      const double h_stable = std::min(h_oscillation, h_decay);
      const std::string cause =
          by_oscillation ? fastest + ": omega h = " + Short(mode.omega * h) + " against " +
                               Short(limits.oscillation)
                         : "the strongest damping" + where + " (c/m about " + Short(mode.rate) +
                               " 1/s, mostly " + name(mode.rate_coordinate) + "): c h = " +
                               Short(mode.rate * h) + " against " + Short(limits.decay);
      if (h > h_stable)
        return "h = " + Short(h) + " s is above the stable step of the " + method + " method, about " +
               Short(h_stable) + " s, set by " + cause + ": reduce the step (solver.step) below about " +
               Short(h_stable) + " s";
      return "h = " + Short(h) + " s is within the stable step of the " + method + " method (about " +
             Short(h_stable) + " s, set by " + cause + "), so the step alone does not explain it: look " +
             "for an unstable mode, a negative stiffness or a strong nonlinearity at '" + error.component() + "'";
    }
    const std::string kind = integrator.is_fixed_step() ? "unconditionally stable on linear modes"
                                                        : "error-controlled";
    const std::string omega_h =
        mode.omega > 0.0 && integrator.is_fixed_step() ? ", omega h = " + Short(mode.omega * h) : std::string();
    return "the " + method + " method is " + kind + ", so the step does not explain it: look for an unstable " +
           "mode, a negative stiffness or a strong nonlinearity at '" + error.component() + "' (" + fastest +
           omega_h + ")";
  } catch (...) {
    return {};
  }
}

}  // namespace raildyn
