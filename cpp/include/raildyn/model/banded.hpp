#pragma once
/// @file
/// A symmetric band matrix (the rails' stiffness, damping and iteration matrices: a beam's
/// element matrices couple neighbouring nodes only, so with its coordinates numbered along the
/// line the half bandwidth b is 2 stride - 1, 3 for a vertical rail, 9 in 3D). Stored by full
/// rows of 2 b + 1 entries, so a product is n independent dot products. The substitutions are a
/// chain of dependent rows; their rows are kept scaled by the reciprocal diagonal (no division
/// or multiplication on the chain) and the previous row's term is taken last, so the chain costs
/// one multiply-add per row. O(n b), no allocation.
#include <Eigen/SparseCore>

#include "raildyn/model/types.hpp"

namespace raildyn {

class SymmetricBand {
 public:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  SymmetricBand() = default;
  /// The band of a symmetric sparse matrix `a`; false (and empty) if its half bandwidth exceeds
  /// `max_bandwidth` (the caller then keeps the sparse form).
  static bool FromSparse(const Sparse& a, int max_bandwidth, SymmetricBand& out);
  int size() const { return n_; }
  int bandwidth() const { return b_; }
  bool empty() const { return n_ == 0; }
  /// y += scale A x (x, y of size n, not aliased). Each row is one independent dot product (of
  /// fixed length, unrolled, inside the matrix for half bandwidths up to 9).
  void MultiplyAdd(const double* x, double* y, double scale) const;
  /// y += scale (A x + B v) in one pass over the rows when B (may be null: A x alone) has A's size
  /// and half bandwidth (a structure's K q and C v), else one product after the other.
  static void MultiplyAdd(const SymmetricBand& a, const double* x, const SymmetricBand* b, const double* v,
                          double* y, double scale);
  /// Factorises A = L L^T (Cholesky, kept beside A); false if A is not positive definite.
  bool FactorCholesky();
  /// After FactorCholesky(): x <- A^-1 x, in place.
  void SolveInPlace(double* x) const;
  /// The same for `columns` right-hand sides at once, stored by rows (x[i * columns + c]): the
  /// substitutions' dependent chains run side by side (in passes of up to 8 columns; the rows'
  /// terms unrolled for half bandwidths up to 9).
  void SolveInPlace(double* x, int columns) const;

 private:
  // full rows: row(i)[b + d] = A(i, i + d), d = -b..b (zero outside the matrix)
  double full(int i, int d) const { return full_[static_cast<size_t>(i) * (2 * b_ + 1) + b_ + d]; }
  // Cholesky factor by rows (while factorising): lower(i)[d] = L(i, i - d), d = 0..b
  double& lower(int i, int d) { return lower_[static_cast<size_t>(i) * (b_ + 1) + d]; }
  double lower(int i, int d) const { return lower_[static_cast<size_t>(i) * (b_ + 1) + d]; }
  int n_ = 0;
  int b_ = 0;
  std::vector<double> full_;             // n x (2 b + 1)
  std::vector<double> lower_;            // n x (b + 1), after FactorCholesky()
  // the substitutions' rows scaled by 1 / L(i, i), by rows of b + 1: forward(i)[0] = 1 / L(i, i),
  // forward(i)[d] = L(i, i - d) / L(i, i); backward(i)[d] = L(i + d, i) / L(i, i) (zero outside)
  std::vector<double> forward_, backward_;
};

}  // namespace raildyn
