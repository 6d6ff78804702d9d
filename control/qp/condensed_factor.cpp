#include "control/qp/condensed_factor.hpp"

#include "control/qp/detail/cholesky.hpp"

namespace corniche::qp {

CondensedFactor::CondensedFactor(int stages, int states, int controls)
    : A(stages, Eigen::MatrixXd::Identity(states, states)),
      B(stages, Eigen::MatrixXd::Zero(states, controls)),
      W(stages, Eigen::MatrixXd::Zero(states, states)),
      R(stages, Eigen::MatrixXd::Identity(controls, controls)),
      K_(stages),
      nx_(states),
      nu_(controls),
      P_(Eigen::MatrixXd::Zero(states, states)),
      PA_(Eigen::MatrixXd::Zero(states, states)),
      PB_(Eigen::MatrixXd::Zero(states, controls)),
      S_(Eigen::MatrixXd::Zero(controls, states)),
      Rt_(Eigen::MatrixXd::Zero(controls, controls)),
      Lam_(Eigen::MatrixXd::Zero(controls, controls)),
      T_(Eigen::MatrixXd::Zero(states, stages * controls)),
      T_next_(Eigen::MatrixXd::Zero(states, stages * controls)),
      Zt_(stages, Eigen::MatrixXd::Zero(states, controls)) {}

int CondensedFactor::compute(Eigen::Ref<Eigen::MatrixXd> F) {
  const int K = K_, nu = nu_;
  // backward sweep: diagonal blocks Λ_k and the gains Z_k
  P_ = W[K - 1];
  for (int k = K - 1; k >= 0; --k) {
    PB_.noalias() = P_ * B[k];
    Rt_ = R[k];
    Rt_.noalias() += B[k].transpose() * PB_;
    // R̃ = Λ Λᵀ with Λ upper: the Cholesky factor of the reversed matrix, reversed back
    Lam_ = Rt_.reverse();
    if (detail::cholesky_lower_inplace(Lam_) >= 0) return k;
    Rt_ = Lam_.reverse();  // Λ in the upper triangle (the strict lower part is not read)
    F.block(k * nu, k * nu, nu, nu).triangularView<Eigen::Upper>() = Rt_;
    if (k == 0) break;
    S_.noalias() = PB_.transpose() * A[k];  // B_kᵀ P A_k
    Rt_.triangularView<Eigen::Upper>().solveInPlace(S_);
    Zt_[k] = S_.transpose();
    PA_.noalias() = P_ * A[k];
    P_ = W[k - 1];
    P_.noalias() += A[k].transpose() * PA_;
    P_.noalias() -= S_.transpose() * S_;
    PA_ = P_.transpose();  // keep P symmetric against rounding
    P_ = 0.5 * (P_ + PA_);
  }
  // blocks above the diagonal, one row block at a time: F_ik = B_iᵀ T_ik (i < k) with
  // T_ik = A_{i+1}ᵀ ⋯ A_{k−1}ᵀ Z_kᵀ, i.e. T_{i,i+1} = Z_{i+1}ᵀ and T_ik = A_{i+1}ᵀ T_{i+1,k}:
  // two wide products per row block instead of K²/2 small ones
  for (int i = K - 2; i >= 0; --i) {
    const int c0 = (i + 1) * nu, m = (K - 1 - i) * nu;
    if (m > nu)
      T_next_.middleCols(c0 + nu, m - nu).noalias() =
          A[i + 1].transpose() * T_.middleCols(c0 + nu, m - nu);
    T_next_.middleCols(c0, nu) = Zt_[i + 1];
    T_.swap(T_next_);
    F.block(i * nu, c0, nu, m).noalias() = B[i].transpose() * T_.middleCols(c0, m);
  }
  return -1;
}

}  // namespace corniche::qp
