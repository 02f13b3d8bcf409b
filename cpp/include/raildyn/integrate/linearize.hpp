#pragma once
/// @file
/// Numerical linearisation about a state, and the modes of the linearised system.
///   M dv/dt + C v + K q = F s + ...,   ds/dt = Gq q + Gv v + Gs s
/// M is exact (constant); K = -df/dq, C = -df/dv and the internal-state blocks come from the
/// element-wise central differences of model/jacobian.hpp. The modes are the eigenvalues lambda
/// of the first-order matrix A = dF/dy, y = (q, v, s):
///   natural frequency f = |lambda| / (2 pi),  damping ratio zeta = -Re(lambda) / |lambda|,
///   damped frequency Im(lambda) / (2 pi),
/// one per complex-conjugate pair; each mode names the components that take part in it by
/// their share of the mode's kinetic energy (or of its internal-state amplitude).
#include <complex>
#include <string>
#include <utility>
#include <vector>

#include "raildyn/model/model.hpp"

namespace raildyn {

struct LinearizedSystem {
  MatrixX M, C, K;    // n x n
  MatrixX A;          // (2n + ns) x (2n + ns), first-order Jacobian
};

struct Mode {
  std::complex<double> eigenvalue;
  double frequency = 0.0;         ///< undamped natural frequency |lambda|/(2 pi) [Hz]
  double damped_frequency = 0.0;  ///< Im(lambda)/(2 pi) [Hz]
  double damping_ratio = 0.0;     ///< -Re(lambda)/|lambda|; 0 for a zero eigenvalue
  std::string kind;               ///< "oscillatory", "aperiodic", "rigid-body"
  Eigen::VectorXcd shape;         ///< coordinate part of the eigenvector, n
  std::vector<std::pair<std::string, double>> participation;  ///< component, share (sums to 1)
};

LinearizedSystem Linearize(const Model& model, const State& state);
/// Modes sorted by natural frequency.
std::vector<Mode> CalcModes(const Model& model, const State& state);

}  // namespace raildyn
