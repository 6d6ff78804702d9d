// Triangular factor of a condensed MPC Hessian by a backward Riccati recursion, without forming
// the Hessian: the structure-exploiting path of Solver::solve_factored for preview controllers.
//
// Model x_{k+1} = A_k x_k + B_k u_k (k = 0 … K−1), U = (u_0, …, u_{K−1}); the part of the cost
// quadratic in U is Σ_{k=0}^{K−1} x_{k+1}ᵀ W_k x_{k+1} + u_kᵀ R_k u_k (x_0 = 0), i.e.
// H = Ψᵀ diag(W) Ψ + diag(R) with Ψ the block lower-triangular prediction matrix. Completing
// the square stage by stage from the end (P_K = W_{K−1}; R̃_k = R_k + B_kᵀ P B_k = Λ_k Λ_kᵀ,
// Z_k = Λ_k⁻¹ B_kᵀ P A_k, P ← W_{k−1} + A_kᵀ P A_k − Z_kᵀ Z_k) writes the cost as
// Σ_k ‖Λ_kᵀ u_k + Z_k x_k‖² = ‖G U‖², G block lower triangular with G_kk = Λ_kᵀ and
// G_ki = Z_k A_{k−1} ⋯ A_{i+1} B_i. With Λ_k upper triangular, F = Gᵀ is upper triangular and
// H = F Fᵀ: O(K² nu² nx) flops instead of the O(K³ nu³) of forming and factorising H.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace corniche::qp {

/// Inputs and workspace of the recursion, sized once for K stages of nx states and nu controls.
class CondensedFactor {
 public:
  /// Allocates every buffer (the only allocation).
  CondensedFactor(int stages, int states, int controls);

  int stages() const { return K_; }
  int states() const { return nx_; }
  int controls() const { return nu_; }

  std::vector<Eigen::MatrixXd> A;  ///< (K) nx x nx: x_{k+1} = A_k x_k + B_k u_k
  std::vector<Eigen::MatrixXd> B;  ///< (K) nx x nu
  std::vector<Eigen::MatrixXd> W;  ///< (K) nx x nx symmetric PSD: weight on x_{k+1}
  std::vector<Eigen::MatrixXd> R;  ///< (K) nu x nu symmetric positive definite: weight on u_k
  /// (K) controls in use at stage k (default nu): the first active[k] columns of B_k. F is
  /// then laid out packed: stage k's active controls at columns Σ_{j<k} active[j], then every
  /// inactive control (stage by stage) decoupled, with F = √R_k(j, j) (its R must not couple
  /// it to the active ones). Padded contact slots cost nothing in the solver that way.
  std::vector<int> active;

  /// Writes the upper triangle of F (K nu x K nu, H = F Fᵀ; the strict lower part is not
  /// written). Returns -1 on success, else the stage k whose R̃_k is not positive definite.
  /// Never allocates.
  int compute(Eigen::Ref<Eigen::MatrixXd> F);

 private:
  int K_, nx_, nu_;
  Eigen::MatrixXd P_, PA_, PB_, S_, Rt_, Lam_;  // nx/nu-sized scratch
  Eigen::MatrixXd T_, T_next_;                  // nx x K nu: T_ik for the current row block i
  std::vector<Eigen::MatrixXd> Zt_;             // (K) nx x nu: Z_kᵀ
  std::vector<int> off_;  // (K+1) first column of each stage's active controls
};

}  // namespace corniche::qp
