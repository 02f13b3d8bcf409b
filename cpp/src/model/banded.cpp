#include "raildyn/model/banded.hpp"

#include <algorithm>
#include <cmath>

namespace raildyn {

bool SymmetricBand::FromSparse(const Sparse& a, int max_bandwidth, SymmetricBand& out) {
  out = SymmetricBand();
  int b = 0;
  for (int c = 0; c < a.outerSize(); ++c)
    for (Sparse::InnerIterator it(a, c); it; ++it) b = std::max(b, std::abs(static_cast<int>(it.row()) - c));
  if (b > max_bandwidth || a.rows() != a.cols()) return false;
  out.n_ = static_cast<int>(a.rows());
  out.b_ = b;
  out.full_.assign(static_cast<size_t>(out.n_) * (2 * b + 1), 0.0);
  for (int c = 0; c < a.outerSize(); ++c)
    for (Sparse::InnerIterator it(a, c); it; ++it)
      out.full_[static_cast<size_t>(it.row()) * (2 * b + 1) + b + (c - static_cast<int>(it.row()))] = it.value();
  return true;
}

namespace {

// y[i] += scale (A x + B v)[i] for the rows i in [begin, end) whose bands lie inside the matrix
// (b <= i < n - b): a fixed-length dot product per row, unrolled for the half bandwidth B.
// `second` null: A x alone.
template <int B>
void InteriorRows(const double* first, const double* x, const double* second, const double* v, double* y,
                  double scale, int begin, int end) {
  constexpr int w = 2 * B + 1;
  for (int i = begin; i < end; ++i) {
    const double* r = first + static_cast<size_t>(i) * w;
    const double* xi = x + (i - B);
    double s = 0.0;
    for (int d = 0; d < w; ++d) s += r[d] * xi[d];
    if (second) {
      const double* c = second + static_cast<size_t>(i) * w;
      const double* vi = v + (i - B);
      for (int d = 0; d < w; ++d) s += c[d] * vi[d];
    }
    y[i] += scale * s;
  }
}

using InteriorKernel = void (*)(const double*, const double*, const double*, const double*, double*, double, int, int);

InteriorKernel Interior(int b) {
  switch (b) {
    case 1: return InteriorRows<1>;
    case 2: return InteriorRows<2>;
    case 3: return InteriorRows<3>;
    case 4: return InteriorRows<4>;
    case 5: return InteriorRows<5>;
    case 6: return InteriorRows<6>;
    case 7: return InteriorRows<7>;
    case 8: return InteriorRows<8>;
    case 9: return InteriorRows<9>;
    default: return nullptr;
  }
}

}  // namespace

void SymmetricBand::MultiplyAdd(const double* x, double* y, double scale) const {
  MultiplyAdd(*this, x, nullptr, nullptr, y, scale);
}

void SymmetricBand::MultiplyAdd(const SymmetricBand& a, const double* x, const SymmetricBand* b, const double* v,
                                double* y, double scale) {
  if (b && (b->n_ != a.n_ || b->b_ != a.b_)) {  // different bands: one after the other
    a.MultiplyAdd(x, y, scale);
    b->MultiplyAdd(v, y, scale);
    return;
  }
  const int n = a.n_, bw = a.b_, w = 2 * bw + 1;
  const double* second = b ? b->full_.data() : nullptr;
  // the rows whose band reaches past an end of the matrix, with their bounds
  auto edge = [&](int i) {
    const int d0 = std::max(-bw, -i), d1 = std::min(bw, n - 1 - i);
    const double* r = a.full_.data() + static_cast<size_t>(i) * w + bw;
    double s = 0.0;
    for (int d = d0; d <= d1; ++d) s += r[d] * x[i + d];
    if (second) {
      const double* c = second + static_cast<size_t>(i) * w + bw;
      for (int d = d0; d <= d1; ++d) s += c[d] * v[i + d];
    }
    y[i] += scale * s;
  };
  const InteriorKernel kernel = Interior(bw);
  const int begin = std::min(bw, n), end = std::max(begin, n - bw);
  if (!kernel) {
    for (int i = 0; i < n; ++i) edge(i);
    return;
  }
  for (int i = 0; i < begin; ++i) edge(i);
  kernel(a.full_.data(), x, second, v, y, scale, begin, end);
  for (int i = end; i < n; ++i) edge(i);
}

bool SymmetricBand::FactorCholesky() {
  lower_.assign(static_cast<size_t>(n_) * (b_ + 1), 0.0);
  std::vector<double> inverse_diagonal(static_cast<size_t>(n_), 0.0);
  for (int j = 0; j < n_; ++j) {
    // row j of L: L(j, k) for k = j - b .. j, left to right
    for (int d = std::min(b_, j); d >= 0; --d) {
      const int k = j - d;
      double s = full(j, -d);
      // L(j, m) L(k, m) over the columns m < k inside both rows' bands
      for (int m = std::max(0, j - b_); m < k; ++m) s -= lower(j, j - m) * lower(k, k - m);
      if (d > 0) {
        lower(j, d) = s * inverse_diagonal[static_cast<size_t>(k)];
      } else {
        if (!(s > 0.0) || !std::isfinite(s)) return false;
        lower(j, 0) = std::sqrt(s);
        inverse_diagonal[static_cast<size_t>(j)] = 1.0 / lower(j, 0);
      }
    }
  }
  // the substitutions' rows, scaled by the reciprocal diagonal
  const int w = b_ + 1;
  forward_.assign(static_cast<size_t>(n_) * w, 0.0);
  backward_.assign(static_cast<size_t>(n_) * w, 0.0);
  for (int i = 0; i < n_; ++i) {
    const double r = inverse_diagonal[static_cast<size_t>(i)];
    forward_[static_cast<size_t>(i) * w] = r;
    backward_[static_cast<size_t>(i) * w] = r;
    for (int d = 1; d <= b_; ++d) {
      if (d <= i) forward_[static_cast<size_t>(i) * w + d] = lower(i, d) * r;
      if (i + d < n_) backward_[static_cast<size_t>(i) * w + d] = lower(i + d, d) * r;
    }
  }
  return true;
}

// One substitution pass over the rows for M right-hand sides (columns c0 .. c0 + M - 1 of x, by
// rows of `stride`; forward: from row 0, the rows i - d; backward: from row n - 1, the rows i + d):
// x_i <- r_i x_i - sum_d (l_id r_i) x_(i -+ d). The values accumulate in registers (x's rows may
// alias, so accumulating in x would store and reload on every term) and the previous row's term
// is taken last from a register: the chain from row to row is one multiply-add per column, the
// other terms (rows computed two or more rows before) run beside it. B > 0 is the half bandwidth
// fixed at compile time (the rows past the first B then have B terms, an unrolled loop); B = 0
// reads it from `b`.
template <int Step, int M, int B>
static void Substitute(int n, int b, const double* rows, double* x, int stride, int c0) {
  if (B > 0) b = B;
  const int w = b + 1;
  double previous[M] = {};
  auto row = [&](int k, int terms) {
    const int i = Step > 0 ? k : n - 1 - k;
    const double* f = rows + static_cast<size_t>(i) * w;
    double* xi = x + static_cast<size_t>(i) * stride + c0;
    double t[M];
    for (int c = 0; c < M; ++c) t[c] = f[0] * xi[c];
    for (int d = terms; d >= 2; --d) {
      const double l = f[d];
      const double* xd = x + static_cast<size_t>(i - Step * d) * stride + c0;
      for (int c = 0; c < M; ++c) t[c] -= l * xd[c];
    }
    const double l1 = b > 0 ? f[1] : 0.0;  // 0 on the first row
    for (int c = 0; c < M; ++c) {
      previous[c] = t[c] - l1 * previous[c];
      xi[c] = previous[c];
    }
  };
  const int head = std::min(b, n);
  for (int k = 0; k < head; ++k) row(k, k);
  if (B > 0) {
    for (int k = head; k < n; ++k) row(k, B);  // B a constant: the loop over d unrolls
  } else {
    for (int k = head; k < n; ++k) row(k, b);
  }
}

template <int M, int B>
static void SolveColumns(int n, int b, const double* forward, const double* backward, double* x, int stride, int c0) {
  Substitute<1, M, B>(n, b, forward, x, stride, c0);    // L Y = X
  Substitute<-1, M, B>(n, b, backward, x, stride, c0);  // L^T Z = Y
}

// SolveColumns<M, B> for the half bandwidth b: fixed for b up to 9 (a 3D rail), else read at run time.
template <int M>
static void SolveColumns(int n, int b, const double* forward, const double* backward, double* x, int stride, int c0) {
  switch (b) {
    case 1: return SolveColumns<M, 1>(n, b, forward, backward, x, stride, c0);
    case 2: return SolveColumns<M, 2>(n, b, forward, backward, x, stride, c0);
    case 3: return SolveColumns<M, 3>(n, b, forward, backward, x, stride, c0);
    case 4: return SolveColumns<M, 4>(n, b, forward, backward, x, stride, c0);
    case 5: return SolveColumns<M, 5>(n, b, forward, backward, x, stride, c0);
    case 6: return SolveColumns<M, 6>(n, b, forward, backward, x, stride, c0);
    case 7: return SolveColumns<M, 7>(n, b, forward, backward, x, stride, c0);
    case 8: return SolveColumns<M, 8>(n, b, forward, backward, x, stride, c0);
    case 9: return SolveColumns<M, 9>(n, b, forward, backward, x, stride, c0);
    default: return SolveColumns<M, 0>(n, b, forward, backward, x, stride, c0);
  }
}

void SymmetricBand::SolveInPlace(double* x) const { SolveInPlace(x, 1); }

void SymmetricBand::SolveInPlace(double* x, int columns) const {
  const double* f = forward_.data();
  const double* r = backward_.data();
  int c0 = 0;
  for (; columns - c0 >= 8; c0 += 8) SolveColumns<8>(n_, b_, f, r, x, columns, c0);
  switch (columns - c0) {
    case 1: return SolveColumns<1>(n_, b_, f, r, x, columns, c0);
    case 2: return SolveColumns<2>(n_, b_, f, r, x, columns, c0);
    case 3: return SolveColumns<3>(n_, b_, f, r, x, columns, c0);
    case 4: return SolveColumns<4>(n_, b_, f, r, x, columns, c0);
    case 5: return SolveColumns<5>(n_, b_, f, r, x, columns, c0);
    case 6: return SolveColumns<6>(n_, b_, f, r, x, columns, c0);
    case 7: return SolveColumns<7>(n_, b_, f, r, x, columns, c0);
    default: return;
  }
}

}  // namespace raildyn
