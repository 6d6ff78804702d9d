// The whole-body QP of Sections III-A and IV-A, assembled from numerical inputs only (the
// model-facing adapter fills WholeBodyInput, so this file knows no rigid-body algorithm).
//
//   variables  x = [q̈_r, q̈_o, λ, τ]                                           (eq. 18)
//   equalities M_r q̈_r + h_r = Sᵀτ + Σ_c J_cᵀ W_c λ_c                          (eq. 19, robot)
//              M_o q̈_o + h_o = − Σ_{c on object} J_{o,c}ᵀ W_c λ_c             (eq. 19, object)
//              J_c q̈_r + J̇_c v = −k_d J_c v                 (non-sliding, environment contacts)
//              J_c q̈_r + J̇_c v = J_{o,c} q̈_o + J̇_{o,c} v_o − k_d (relative twist)   (eqs. 20–21)
//   bounds     λ ≥ 0,  |τ| ≤ τ_max,  q̈_lo ≤ q̈_joints ≤ q̈_hi (joint-limit velocity dampers)
//   rows       collision velocity dampers  n_dᵀ (J q̈ + J̇ v) ≥ a_min
//   cost       Σ_tasks ‖diag(√w) (J_t q̈ − a*_t)‖² + posture + force tasks + regularisation
//
// Two formulations of the same problem (WholeBodyInput::eliminate_torques):
//   reduced (default)  τ = (M q̈ + h − Σ Jᵀ W λ)_joints is affine in (q̈, λ): τ is not a variable;
//                      only the 6 floating-base rows of eq. (19) stay equalities, the torque
//                      limits become the rows −τ_max ≤ τ(q̈, λ) ≤ τ_max, the τ regularisation
//                      the quadratic term of τ(q̈, λ). τ is computed after the solve.
//   full               x = [q̈_r, q̈_o, λ, τ] exactly as eq. (18) (the reference path).
// Both have the same minimiser; the reduced QP has nv − 6 fewer variables and equalities.
//
// Generalized velocities follow the model's convention: the first 6 entries are the floating
// base, the remaining nv − 6 are the actuated joints (S = [0 I]).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "control/qp/solver.hpp"
#include "control/wholebody/layout.hpp"

namespace corniche::wholebody {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// One active contact (robot surface on the environment or on the held object).
struct ContactInput {
  Matrix6Xd J;      ///< (6 x nv) Jacobian of the robot contact frame, LOCAL (twist in the frame)
  Vector6d Jdot_v;  ///< (6) J̇ v of the contact frame, LOCAL
  Vector6d twist;   ///< (6) J v, for drift damping
  Matrix6Xd W;      ///< (6 x max generators) generators in the contact frame; first n_gen used
  int n_gen = 0;    ///< generators in use (kConeEdges · vertices)
  bool on_object = false;  ///< true: reciprocal contact with the held object (eqs. 20-21)
  Matrix6d J_object =
      Matrix6d::Zero();  ///< (6 x 6) object twist → object's twist at the contact frame, in it
  Vector6d Jdot_v_object = Vector6d::Zero();  ///< (6) J̇_{o,c} v_o
  Vector6d twist_object = Vector6d::Zero();   ///< (6) J_{o,c} v_o
  double normal_force_target = 0.0;  ///< force task: desired Σ normal force (N); weight below
  double normal_force_weight = 0.0;  ///< 0 disables the force task of this contact
  double force_weight = 0.0;         ///< extra λ regularisation on this contact (e.g. release)
};

/// A weighted acceleration task J ẍ = a* on the accelerations [q̈_r, q̈_o] (up to 6 rows).
struct TaskInput {
  int rows = 0;  ///< 1..6
  Matrix6Xd J;   ///< (rows x (nv + 6)) on [q̈_r, q̈_o]; object cols used if held
  Vector6d rhs = Vector6d::Zero();     ///< (rows) desired J ẍ, i.e. a* − J̇ v
  Vector6d weight = Vector6d::Zero();  ///< (rows) weights ≥ 0
  bool active = false;
};

/// A velocity-damper row n_dᵀ J q̈ ≥ lower (collision avoidance on a pair distance).
struct DamperRow {
  Eigen::RowVectorXd J;  ///< (1 x nv) distance Jacobian ḋ = J v
  double lower = 0.0;    ///< lower bound on d̈ minus J̇ v terms
};

/// Everything the QP needs in one cycle (filled by the adapter; sized once by WholeBodyQp).
struct WholeBodyInput {
  Eigen::MatrixXd M;                   ///< (nv x nv) robot mass matrix (CRBA)
  Eigen::VectorXd h;                   ///< (nv) robot bias C(q, v) v + g(q) (RNEA with zero q̈)
  Eigen::VectorXd qdd_lo, qdd_hi;      ///< (nv) acceleration bounds (±inf on the base)
  Eigen::VectorXd tau_max;             ///< (nv − 6) torque limits (> 0)
  std::vector<ContactInput> contacts;  ///< kMaxContacts entries; first n_contacts active
  int n_contacts = 0;
  bool has_object = false;
  Matrix6d M_object = Matrix6d::Identity();  ///< (6 x 6) object inertia (world-aligned twist)
  Vector6d h_object = Vector6d::Zero();      ///< (6) object bias (gravity, gyroscopic)
  std::vector<TaskInput> tasks;              ///< max_tasks entries; inactive ones skipped
  Eigen::VectorXd posture_rhs;               ///< (nv) desired q̈ of the posture task
  Eigen::VectorXd posture_weight;            ///< (nv) weights (0 on rows without posture)
  double object_acc_weight = 0.0;            ///< V-C penalty on q̈_o
  std::vector<DamperRow> dampers;            ///< max_dampers entries; first n_dampers active
  int n_dampers = 0;
  double lambda_reg = 1e-6, tau_reg = 1e-7, qdd_reg = 1e-6;  ///< regularisation weights
  double contact_damping = 20.0;  ///< 1/s: non-sliding rows ask for J q̈ + J̇ v = −k_d J v
  /// true: τ eliminated (the reduced QP, see the header); false: eq. (18) with τ variables.
  bool eliminate_torques = true;
};

/// Sizes the QP is built for.
struct WholeBodySizes {
  int nv = 0;
  int max_contacts = 4;     ///< ≤ kMaxContacts
  int max_generators = 32;  ///< per contact (kConeEdges · max vertices)
  int max_tasks = 8;
  int max_dampers = 16;
};

/// The whole-body QP: builds and solves the problem described in this file's header.
class WholeBodyQp {
 public:
  /// Allocates everything for `sizes` (the only allocations, besides the first solve of each
  /// new contact configuration, which sizes its Problem once).
  explicit WholeBodyQp(const WholeBodySizes& sizes, const qp::Settings& settings = {});
  ~WholeBodyQp();

  /// The sizes this QP was built for.
  const WholeBodySizes& sizes() const { return sizes_; }
  /// The input to fill before solve().
  WholeBodyInput& input() { return in_; }
  const WholeBodyInput& input() const { return in_; }

  /// Assembles and solves; on success the solution accessors below are updated, on failure
  /// they keep the last successful solution. Never throws.
  qp::Result solve();

  /// Layout of the last successful solution (x(), qdd(), tau(), contact_wrench()); always that
  /// of eq. (18), τ included, whichever formulation was solved.
  const VariableLayout& layout() const { return layout_; }
  /// The last assembled problem (for tests and failure reports): the reduced QP on
  /// [λ, q̈_r, q̈_o] (layout().tau() variables, VariableLayout::lambda_first) or the full one,
  /// as last solved.
  const qp::Problem& problem() const;
  /// Full solution x of the last successful solve (layout().n()).
  const Eigen::VectorXd& x() const { return x_; }
  /// (nv) robot accelerations of the last successful solve.
  Eigen::Ref<const Eigen::VectorXd> qdd() const { return x_.segment(0, layout_.nv); }
  /// (6) held-object acceleration (zero size when none).
  Eigen::Ref<const Eigen::VectorXd> qdd_object() const {
    return x_.segment(layout_.qdd_object(), layout_.n_object);
  }
  /// (nv − 6) joint torques.
  Eigen::Ref<const Eigen::VectorXd> tau() const { return x_.segment(layout_.tau(), layout_.n_tau); }
  /// Contact i's wrench on the robot, in its contact frame (W_i λ_i).
  Vector6d contact_wrench(int i) const;
  /// Forces λ_j fixed at 0 (taken out of the problem) in the last solve's final round, and the
  /// number of rounds it took (1 when the fixed ones predicted from the previous cycle all had
  /// bound multipliers of the right sign); 0 / 1 for eq. (18).
  int fixed_forces() const { return fixed_count_; }
  int elimination_rounds() const { return rounds_; }
  /// Describes equality row r of the last problem in words ("dynamics row 3", "contact 1 row 2").
  const char* describe_equality(int r) const;

  /// Called at the end of every solve() of any WholeBodyQp of the process with its input and
  /// result; for tools recording the QPs a closed loop solves (the carry bench replays them).
  /// nullptr (the default) for none. Not thread-safe: set it before the loop runs.
  using SolveObserver = void (*)(const WholeBodyQp& qp, const qp::Result& result, void* user);
  static void set_solve_observer(SolveObserver observer, void* user);

 private:
  VariableLayout make_layout(bool lambda_first) const;
  void assemble(const VariableLayout& L, qp::Problem& p) const;
  void assemble_reduced(const VariableLayout& L, qp::Problem& p);  // uses dyn_
  // The parts both formulations share, on the variables [q̈_r, q̈_o, λ] (the first
  // L.tau() entries of either): costs, bounds, non-sliding rows from equality row `row0`, the
  // object's dynamics rows at `object_row` and the contact forces' columns −Jᵀ W in the robot
  // dynamics rows written to `dyn` (nv x L.tau(), the robot dynamics' λ part).
  void assemble_shared(const VariableLayout& L, qp::Problem& p, int row0, int object_row) const;
  void contact_force_columns(const VariableLayout& L, Eigen::Ref<Eigen::MatrixXd> dyn) const;
  // H += ρ D_aᵀ D_a (lower triangle), g += ρ D_aᵀ h_a on D_a's (na x ny) sparsity.
  void torque_regularisation(const Eigen::Ref<const Eigen::MatrixXd>& Da,
                             const Eigen::Ref<const Eigen::VectorXd>& ha, qp::Problem& p);

  // The reduced QP solved on its free variables: the forces λ_j predicted at their bound 0
  // (fixed_, from the last cycle) are taken out; the others' solution is checked against the
  // full problem's multipliers and re-solved with the wrongly fixed ones freed. Writes the
  // full-size solution to y (p's variables).
  qp::Result solve_without_fixed_forces(const VariableLayout& L, const qp::Problem& p,
                                        Eigen::Ref<Eigen::VectorXd> y);
  // Sets the solver's warm start for a problem on the variables keep_[0, nk) from the states
  // recorded in full indexing, and records them back after a solve.
  void load_states(int nk, int n_ineq);
  void store_states(int nk, int n_ineq);

  WholeBodySizes sizes_;
  WholeBodyInput in_;
  VariableLayout layout_;
  qp::Solver solver_;
  struct Cache;
  std::unique_ptr<Cache> cache_;
  qp::Problem* problem_ = nullptr;
  VariableLayout problem_layout_;  // layout of *problem_
  bool problem_reduced_ = false;   // *problem_ is the reduced QP
  Eigen::MatrixXd dyn_;  // (nv x max n) robot dynamics [M, 0, −Jᵀ W] of the reduced QP
  Eigen::VectorXd x_;    // (max n) last successful solution
  Eigen::VectorXd y_;    // (max n) the last solve's solution on the problem's variables
  // torque_regularisation's workspace: a run's column set and its rows gathered
  std::vector<int> reg_cols_;     // (max n)
  Eigen::MatrixXd reg_rows_;      // (nv x max n)
  Eigen::VectorXd reg_acc_;       // (max n) one Gram column
  std::vector<char> reg_in_set_;  // (max n) columns of the run
  // force elimination (solve_without_fixed_forces), in the reduced QP's full indexing
  std::unique_ptr<Cache> free_cache_;      // problems on the free variables, one per size
  std::vector<char> fixed_;                // (max n) λ_j fixed at 0 in the next solve
  std::vector<int> keep_;                  // (max n) free variable → full index
  std::vector<signed char> bound_states_;  // (max n) last bound states, full indexing
  std::vector<signed char> ineq_states_;   // (max n_ineq) last row states
  int fixed_count_ = 0, rounds_ = 1;
};

}  // namespace corniche::wholebody
