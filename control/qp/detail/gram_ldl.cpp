#include "control/qp/detail/gram_ldl.hpp"

#include <algorithm>

namespace corniche::qp::detail {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

using CMap = Eigen::Map<const Eigen::VectorXd>;
// Σ_{j<i} L_ij y_j: row i of L is contiguous (row-major), so this is one vectorised dot.
double row_dot(const RowMajor& L, int i, const double* y) {
  return i > 0 ? CMap(L.row(i).data(), i).dot(CMap(y, i)) : 0.0;
}

// Lᵀ c = c in place with L unit lower and row-major: sweeping rows from the bottom keeps every
// access contiguous (c_j -= L_ij c_i for j < i once c_i is final); the compiler vectorises it.
void back_substitute(const RowMajor& L, int size, double* c) {
  for (int i = size - 1; i > 0; --i) {
    const double ci = c[i];
    if (ci == 0.0) continue;
    const double* Li = L.row(i).data();
    for (int j = 0; j < i; ++j) c[j] -= Li[j] * ci;
  }
}

}  // namespace

GramLdl::GramLdl(int capacity)
    : capacity_(capacity),
      L_(Eigen::MatrixXd::Zero(capacity, capacity)),
      D_(Eigen::VectorXd::Zero(capacity)),
      l_new_(Eigen::VectorXd::Zero(capacity)),
      work_(Eigen::VectorXd::Zero(capacity)),
      fwd_(Eigen::VectorXd::Zero(capacity)) {}

double GramLdl::prepare(const double* r, double s) {
  // forward substitution L w = r, then l = D⁻¹ w and the pivot s - Σ w_i l_i
  double d = s;
  for (int i = 0; i < size_; ++i) {
    const double wi = r[i] - row_dot(L_, i, work_.data());
    work_[i] = wi;
    l_new_[i] = wi / D_[i];
    d -= wi * l_new_[i];
  }
  d_new_ = d;
  return d;
}

void GramLdl::append() {
  double* Ln = L_.row(size_).data();
  for (int j = 0; j < size_; ++j) Ln[j] = l_new_[j];
  Ln[size_] = 1.0;
  D_[size_] = d_new_;
  ++size_;
}

void GramLdl::coefficients(double* c) const {
  for (int i = 0; i < size_; ++i) c[i] = l_new_[i];
  back_substitute(L_, size_, c);
}

int GramLdl::factor(Eigen::Ref<Eigen::MatrixXd> G, double tol, int cap, char* keep) {
  const int k = static_cast<int>(G.rows());
  size_ = 0;
  fwd_valid_ = 0;
  // right-looking LDLᵀ on the columns of G (each trailing update one contiguous column axpy);
  // a skipped row is never a pivot, so the kept rows' factor is that of their own Gram matrix
  double* s = work_.data();  // ‖m_j‖², the scale of the dependence test
  for (int j = 0; j < k; ++j) s[j] = G(j, j);
  int kept = 0;
  for (int j = 0; j < k; ++j) {
    if (!keep[j]) continue;
    const double d = G(j, j);
    if (kept == cap || !(d > tol * s[j])) {
      keep[j] = 0;
      continue;
    }
    ++kept;
    const int r = k - j - 1;
    if (r == 0) continue;
    auto l = G.col(j).tail(r);
    l /= d;
    for (int c = j + 1; c < k; ++c)
      if (keep[c]) G.col(c).segment(c, k - c).noalias() -= (l[c - j - 1] * d) * l.tail(k - c);
  }
  // gather the kept rows into the row-major factor
  int p = 0;
  for (int j = 0; j < k; ++j) {
    if (!keep[j]) continue;
    double* Lp = L_.row(p).data();
    int q = 0;
    for (int i = 0; i < j; ++i)
      if (keep[i]) Lp[q++] = G(j, i);
    Lp[p] = 1.0;
    D_[p] = G(j, j);
    ++p;
  }
  size_ = kept;
  return kept;
}

void GramLdl::remove(int k) {
  const int n = size_;
  fwd_valid_ = std::min(fwd_valid_, k);  // rows from k on change
  // rank-one update of the trailing factor by D_k l lᵀ, l = column k below the diagonal
  double alpha = D_[k];
  for (int i = k + 1; i < n; ++i) work_[i] = L_(i, k);
  for (int j = k + 1; j < n; ++j) {
    const double p = work_[j];
    const double dj = D_[j] + alpha * p * p;
    const double beta = p * alpha / dj;
    alpha = D_[j] * alpha / dj;
    D_[j] = dj;
    for (int i = j + 1; i < n; ++i) {
      work_[i] -= p * L_(i, j);
      L_(i, j) += beta * work_[i];
    }
  }
  // drop row and column k
  for (int i = k + 1; i < n; ++i) {
    double* src = L_.row(i).data();
    double* dst = L_.row(i - 1).data();
    for (int j = 0; j < k; ++j) dst[j] = src[j];
    for (int j = k + 1; j < i; ++j) dst[j - 1] = src[j];
    dst[i - 1] = 1.0;
    D_[i - 1] = D_[i];
  }
  --size_;
}

void GramLdl::solve(double* b) const {
  for (int i = 1; i < size_; ++i) b[i] -= row_dot(L_, i, b);
  for (int i = 0; i < size_; ++i) b[i] /= D_[i];
  back_substitute(L_, size_, b);
}

void GramLdl::solve_incremental(const double* b, double* x) {
  double* y = fwd_.data();
  for (int i = fwd_valid_; i < size_; ++i) y[i] = b[i] - row_dot(L_, i, y);
  fwd_valid_ = size_;
  for (int i = 0; i < size_; ++i) x[i] = y[i] / D_[i];
  back_substitute(L_, size_, x);
}

}  // namespace corniche::qp::detail
