#include "control/qp/condensed_factor.hpp"

#include <algorithm>
#include <cmath>

#include "control/qp/detail/cholesky.hpp"

namespace corniche::qp {

CondensedFactor::CondensedFactor(int stages, int states, int controls)
    : A(stages, Eigen::MatrixXd::Identity(states, states)),
      B(stages, Eigen::MatrixXd::Zero(states, controls)),
      W(stages, Eigen::MatrixXd::Zero(states, states)),
      R(stages, Eigen::MatrixXd::Identity(controls, controls)),
      active(stages, controls),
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
      Zt_(stages, Eigen::MatrixXd::Zero(states, controls)),
      off_(stages + 1, 0) {}

int CondensedFactor::compute(Eigen::Ref<Eigen::MatrixXd> F) {
  const int K = K_;
  // packed layout: stage k's active[k] controls at columns off[k], then the inactive ones
  int total = 0;
  for (int k = 0; k < K; ++k) {
    off_[k] = total;
    total += std::clamp(active[k], 0, nu_);
  }
  off_[K] = total;
  // backward sweep: diagonal blocks Λ_k and the gains Z_k
  P_ = W[K - 1];
  for (int k = K - 1; k >= 0; --k) {
    const int a = off_[k + 1] - off_[k], o = off_[k];
    const auto Bk = B[k].leftCols(a);
    auto PB = PB_.leftCols(a);
    auto Rt = Rt_.topLeftCorner(a, a);
    auto Lam = Lam_.topLeftCorner(a, a);
    auto S = S_.topRows(a);
    PB.noalias() = P_ * Bk;
    Rt = R[k].topLeftCorner(a, a);
    Rt.noalias() += Bk.transpose() * PB;
    // R̃ = Λ Λᵀ with Λ upper: the Cholesky factor of the reversed matrix, reversed back
    Lam = Rt.reverse();
    if (detail::cholesky_lower_inplace(Lam) >= 0) return k;
    Rt = Lam.reverse();  // Λ in the upper triangle (the strict lower part is not read)
    F.block(o, o, a, a).triangularView<Eigen::Upper>() = Rt;
    if (k == 0) break;
    S.noalias() = PB.transpose() * A[k];  // B_kᵀ P A_k
    Rt.triangularView<Eigen::Upper>().solveInPlace(S);
    Zt_[k].leftCols(a) = S.transpose();
    PA_.noalias() = P_ * A[k];
    P_ = W[k - 1];
    P_.noalias() += A[k].transpose() * PA_;
    P_.noalias() -= S.transpose() * S;
    PA_ = P_.transpose();  // keep P symmetric against rounding
    P_ = 0.5 * (P_ + PA_);
  }
  // blocks above the diagonal, one row block at a time: F_ik = B_iᵀ T_ik (i < k) with
  // T_ik = A_{i+1}ᵀ ⋯ A_{k−1}ᵀ Z_kᵀ, i.e. T_{i,i+1} = Z_{i+1}ᵀ and T_ik = A_{i+1}ᵀ T_{i+1,k}:
  // two wide products per row block instead of K²/2 small ones
  for (int i = K - 2; i >= 0; --i) {
    const int c0 = off_[i + 1], c1 = off_[i + 2], m = total - c0;
    if (total > c1)
      T_next_.middleCols(c1, total - c1).noalias() =
          A[i + 1].transpose() * T_.middleCols(c1, total - c1);
    T_next_.middleCols(c0, c1 - c0) = Zt_[i + 1].leftCols(c1 - c0);
    T_.swap(T_next_);
    const int a = off_[i + 1] - off_[i];
    F.block(off_[i], c0, a, m).noalias() = B[i].leftCols(a).transpose() * T_.middleCols(c0, m);
  }
  // inactive controls: decoupled (their B columns are not used), F = √R on the diagonal
  int col = total;
  for (int k = 0; k < K; ++k)
    for (int j = std::clamp(active[k], 0, nu_); j < nu_; ++j, ++col) {
      F.col(col).head(col).setZero();
      if (!(R[k](j, j) > 0.0)) return k;
      F(col, col) = std::sqrt(R[k](j, j));
    }
  return -1;
}

}  // namespace corniche::qp
