#include "control/qp/detail/cholesky.hpp"

#include <algorithm>
#include <cmath>

namespace corniche::qp::detail {
namespace {
// Block width: keeps Eigen's GEMM packing buffers on the stack (below its 128 KiB limit) for
// panels up to ~500 rows, so that the trailing update performs no heap allocation.
constexpr int kBlock = 32;
}  // namespace

int cholesky_lower_inplace(Eigen::Ref<Eigen::MatrixXd> A) {
  const int n = static_cast<int>(A.rows());
  for (int k = 0; k < n; k += kBlock) {
    const int b = std::min(kBlock, n - k);
    const int rem = n - k - b;
    // unblocked left-looking factorisation of the diagonal block
    for (int j = k; j < k + b; ++j) {
      double d = A(j, j) - A.row(j).segment(k, j - k).squaredNorm();
      if (!(d > 0.0) || !std::isfinite(d)) return j;
      d = std::sqrt(d);
      A(j, j) = d;
      const int r = k + b - j - 1;
      if (r > 0) {
        A.col(j).segment(j + 1, r).noalias() -=
            A.block(j + 1, k, r, j - k) * A.row(j).segment(k, j - k).transpose();
        A.col(j).segment(j + 1, r) /= d;
      }
    }
    if (rem == 0) break;
    // panel below the block: L21 = A21 L11⁻ᵀ
    auto L11 = A.block(k, k, b, b);
    auto A21 = A.block(k + b, k, rem, b);
    L11.triangularView<Eigen::Lower>().adjoint().template solveInPlace<Eigen::OnTheRight>(A21);
    // trailing update A22 -= L21 L21ᵀ, lower part only, in column strips of kBlock
    for (int j = 0; j < rem; j += kBlock) {
      const int c = std::min(kBlock, rem - j);
      A.block(k + b + j, k + b + j, rem - j, c).noalias() -=
          A21.middleRows(j, rem - j) * A21.middleRows(j, c).transpose();
    }
  }
  return -1;
}

}  // namespace corniche::qp::detail
