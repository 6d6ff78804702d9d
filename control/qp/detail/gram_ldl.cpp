#include "control/qp/detail/gram_ldl.hpp"

namespace corniche::qp::detail {

GramLdl::GramLdl(int capacity)
    : capacity_(capacity),
      L_(Eigen::MatrixXd::Zero(capacity, capacity)),
      D_(Eigen::VectorXd::Zero(capacity)),
      l_new_(Eigen::VectorXd::Zero(capacity)),
      work_(Eigen::VectorXd::Zero(capacity)) {}

double GramLdl::prepare(const double* r, double s) {
  // forward substitution L w = r, then l = D⁻¹ w and the pivot s - Σ w_i l_i
  double d = s;
  for (int i = 0; i < size_; ++i) {
    double wi = r[i];
    const double* Li = L_.row(i).data();
    for (int j = 0; j < i; ++j) wi -= Li[j] * work_[j];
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

namespace {
// Lᵀ c = c in place with L unit lower and row-major: sweeping rows from the bottom keeps every
// access contiguous (c_j -= L_ij c_i for j < i once c_i is final).
void back_substitute(
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& L, int size,
    double* c) {
  for (int i = size - 1; i > 0; --i) {
    const double ci = c[i];
    if (ci == 0.0) continue;
    const double* Li = L.row(i).data();
    for (int j = 0; j < i; ++j) c[j] -= Li[j] * ci;
  }
}
}  // namespace

void GramLdl::coefficients(double* c) const {
  for (int i = 0; i < size_; ++i) c[i] = l_new_[i];
  back_substitute(L_, size_, c);
}

void GramLdl::remove(int k) {
  const int n = size_;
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
  for (int i = 0; i < size_; ++i) {
    const double* Li = L_.row(i).data();
    double bi = b[i];
    for (int j = 0; j < i; ++j) bi -= Li[j] * b[j];
    b[i] = bi;
  }
  for (int i = 0; i < size_; ++i) b[i] /= D_[i];
  back_substitute(L_, size_, b);
}

}  // namespace corniche::qp::detail
