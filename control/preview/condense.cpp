#include "control/preview/condense.hpp"

namespace corniche::preview {

Condensed::Condensed(int samples, int controls_per_sample)
    : K(samples),
      nu(controls_per_sample),
      P(samples),
      PB(samples, Eigen::MatrixXd::Zero(6, controls_per_sample)),
      D(Eigen::MatrixXd::Zero(6, controls_per_sample)),
      D_next(Eigen::MatrixXd::Zero(6, controls_per_sample)) {}

void condense_gradient(const std::vector<Matrix6d>& A, const std::vector<Eigen::MatrixXd>& B,
                       const std::vector<Vector6d>& free, const std::vector<Vector6d>& ref,
                       const Vector6d& wx, Eigen::VectorXd& g) {
  const int K = static_cast<int>(B.size()), nu = static_cast<int>(B[0].cols());
  const auto W = wx.asDiagonal();
  // λ_{K−1} = W (x̂_K − X̄_K), λ_j = A_{j+1}ᵀ λ_{j+1} + W (x̂_{j+1} − X̄_{j+1}), g_j = B_jᵀ λ_j
  Vector6d lambda = W * (free[K] - ref[K]);
  for (int j = K - 1; j >= 0; --j) {
    if (j < K - 1) lambda = A[j + 1].transpose() * lambda + W * (free[j + 1] - ref[j + 1]);
    g.segment(j * nu, nu).noalias() = B[j].transpose() * lambda;
  }
}

void condense(const std::vector<Matrix6d>& A, const std::vector<Eigen::MatrixXd>& B,
              const std::vector<Vector6d>& free, const std::vector<Vector6d>& ref,
              const Vector6d& wx, const Eigen::VectorXd& wu, Condensed& ws, Eigen::MatrixXd& H,
              Eigen::VectorXd& g) {
  const int K = ws.K, nu = ws.nu;
  const auto W = wx.asDiagonal();
  // P_{K−1} = W, P_j = W + A_{j+1}ᵀ P_{j+1} A_{j+1};  λ likewise with W (x̂ − X̄).
  Vector6d lambda = W * (free[K] - ref[K]);
  ws.P[K - 1] = W;
  for (int j = K - 1; j >= 0; --j) {
    if (j < K - 1) {
      ws.P[j].noalias() = A[j + 1].transpose() * ws.P[j + 1] * A[j + 1];
      ws.P[j] += Matrix6d(W);
      lambda = A[j + 1].transpose() * lambda + W * (free[j + 1] - ref[j + 1]);
    }
    ws.PB[j].noalias() = ws.P[j] * B[j];
    g.segment(j * nu, nu).noalias() = B[j].transpose() * lambda;
  }
  // Q_ji (j ≥ i) = (P_j B_j)ᵀ Φ(j+1, i+1) B_i: one column block at a time, D carried forward.
  for (int i = 0; i < K; ++i) {
    ws.D = B[i];
    for (int j = i; j < K; ++j) {
      if (j > i) {
        ws.D_next.noalias() = A[j] * ws.D;
        ws.D.swap(ws.D_next);
      }
      H.block(j * nu, i * nu, nu, nu).noalias() = ws.PB[j].transpose() * ws.D;
    }
    H.block(i * nu, i * nu, nu, nu).diagonal() += wu;
  }
}

}  // namespace corniche::preview
