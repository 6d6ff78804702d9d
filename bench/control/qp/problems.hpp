// Benchmark problem families shaped like Corniche's own QPs, each as a sequence of consecutive
// control cycles (for warm starts): LIPM walking MPC, whole-body QP, multi-contact preview.
#pragma once

#include <vector>

#include "control/qp/solver.hpp"

namespace corniche::qp::bench {

/// A sequence of problems of equal dimensions and what changes between consecutive ones.
struct Sequence {
  std::vector<Problem> problems;
  unsigned changed = UpdateAll;  ///< Update mask valid from one problem to the next
  /// For the preview family, the MPC behind H = Ψᵀ diag(W) Ψ + diag(R) (per stage: A_k, B_k,
  /// W_k on x_{k+1}, R_k on u_k), for qp::CondensedFactor. Empty for the other families.
  std::vector<Eigen::MatrixXd> mpc_A, mpc_B, mpc_W, mpc_R;
};

/// LIPM walking MPC (Wieber 2006): 16 jerk samples of 0.1 s, ZMP bounds as 16 two-sided rows
/// (32 inequalities), x0 advanced in closed loop; only g and the row bounds change.
Sequence lipm_walking(int cycles);

/// Whole-body QP, (q̈, point-contact forces): n = nv + 3 points, friction pyramids and
/// unilateral rows (5 per point), dense task Hessian; every matrix drifts per cycle.
/// Sizes used: (nv 36, 8 points, 36 dynamics rows) → 60/36/40 and
/// (nv 40, 20 points, 6 base + 30 contact rows) → 100/36/100.
Sequence whole_body(int nv, int points, int cycles);

/// Multi-contact preview QP (the paper's MPC): 20 samples × `contacts` × 6 local wrench
/// components, dense Q = ΨᵀW_xΨ + W_u over the centroidal state (CoM, velocity, angular
/// momentum), per contact and sample 8 rows (4 friction, 4 CoP edges) plus f_z ≥ 0 as a bound,
/// one equality per sample on the total vertical force. Contact frames random but realistic
/// (tilted up to 30°). Between replans x0 and the reference move: only vectors change.
Sequence multi_contact_preview(int contacts, int cycles);

}  // namespace corniche::qp::bench
