// The condensed QP of eqs. (7), (8), (15): X = Φ x0 + Ψ U + c, cost
// (X − X̄)ᵀ W_x (X − X̄) + Uᵀ W_u U = Uᵀ Q U + 2 Uᵀ v + γ, built by backward recursions on the
// per-sample matrices instead of forming Ψ (O(K² nu²·6) instead of O(K³)).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace corniche::preview {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Workspace of condense(), sized once for K samples of nu controls each.
struct Condensed {
  Condensed(int samples, int controls_per_sample);
  int K, nu;
  std::vector<Matrix6d> P;          ///< (K) Σ_{k>j} Φ(k,j+1)ᵀ W_x Φ(k,j+1)
  std::vector<Eigen::MatrixXd> PB;  ///< (K) P_j B_j, 6 x nu
  Eigen::MatrixXd D, D_next;        ///< 6 x nu: Φ(j+1, i+1) B_i for the current (i, j)
};

/// Writes Q = Ψᵀ W_x Ψ + W_u into the lower triangle of H (K nu x K nu) and v = Ψᵀ W_x (free − X̄)
/// into g (K nu). A, B, free (K+1, free response x̂ with x̂_0 = x0), ref (K+1, entry 0 unused).
/// `wx` (6) is the per-state weight, `wu` (nu) the per-control weight of one sample.
/// Writes only g = Ψᵀ W_x (free − X̄) (K nu) by the backward λ recursion: the gradient of the
/// structured path, whose Hessian factor comes from qp::CondensedFactor instead of H.
void condense_gradient(const std::vector<Matrix6d>& A, const std::vector<Eigen::MatrixXd>& B,
                       const std::vector<Vector6d>& free, const std::vector<Vector6d>& ref,
                       const Vector6d& wx, Eigen::VectorXd& g);

void condense(const std::vector<Matrix6d>& A, const std::vector<Eigen::MatrixXd>& B,
              const std::vector<Vector6d>& free, const std::vector<Vector6d>& ref,
              const Vector6d& wx, const Eigen::VectorXd& wu, Condensed& ws, Eigen::MatrixXd& H,
              Eigen::VectorXd& g);

}  // namespace corniche::preview
