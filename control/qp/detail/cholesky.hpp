// In-place Cholesky factorisation that never allocates (Eigen's LLT does above ~400 columns).
#pragma once

#include <Eigen/Core>

namespace corniche::qp::detail {

/// Overwrites the lower triangle of the symmetric A (n x n, lower triangle read) with L, A = LLᵀ.
/// Returns -1 on success, else the column whose pivot was not positive. Allocation-free.
int cholesky_lower_inplace(Eigen::Ref<Eigen::MatrixXd> A);

}  // namespace corniche::qp::detail
