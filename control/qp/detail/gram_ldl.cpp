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
