// The output of the preview controller: a plain struct the whole-body controller tracks and the
// server publishes. Sized once (PreviewPlan(max_samples, max_contacts)), refilled by each
// successful replan without allocating.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace corniche::preview {

/// Outcome of a replan.
enum class Status {
  Ok,
  InvalidInput,          ///< NaN state, inconsistent schedule, sizes beyond the controller's
  NoSupport,             ///< a sample of the window has no support contact
  Infeasible,            ///< constraints (3), (9)–(11) admit no wrench sequence
  SolverFailure,         ///< the QP solver stopped without an optimum (iteration limit...)
  ReferenceUnreachable,  ///< the CoM plan cannot follow its reference (far outside support)
};

/// Lower-case name of a status ("ok", "infeasible", ...).
const char* to_string(Status s);

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// The plan evaluated at one time, world frame, consistent with the discrete model.
struct PlanPoint {
  double t = 0.0;
  double mass = 0.0;                                                ///< kg, model mass at t
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                    ///< m
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();           ///< m/s
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();       ///< m/s²
  Eigen::Vector3d linear_momentum = Eigen::Vector3d::Zero();        ///< m ṙ, kg m/s
  Eigen::Vector3d linear_momentum_rate = Eigen::Vector3d::Zero();   ///< N
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();       ///< L at the CoM, kg m²/s
  Eigen::Vector3d angular_momentum_rate = Eigen::Vector3d::Zero();  ///< N m
  double lz_dot = 0.0;  ///< L̇ along w3: uncontrolled, computed a posteriori (Fig. 5), N m
};

/// A planned trajectory over the preview window: K samples of piecewise-constant wrenches.
struct PreviewPlan {
  PreviewPlan() = default;
  /// Reserves every array for up to `max_samples` samples and `max_contacts` contacts each.
  PreviewPlan(int max_samples, int max_contacts);

  bool valid = false;                                   ///< true once a replan succeeded
  int num_samples = 0;                                  ///< K
  int max_contacts = 0;                                 ///< slots per sample
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  ///< rows w1, w2, w3 (world)

  std::vector<double> times;  ///< (K+1) sample boundaries t_0 … t_K, s
  /// (K+1) state of eq. (13) [m r1, m ṙ1, m r2, m ṙ2, L1, L2] at t_k, after a mass change at t_k
  /// if there is one; the last entry is the end of the window.
  std::vector<Vector6d> states;
  std::vector<double> mass;                       ///< (K) model mass during sample k, kg
  std::vector<Eigen::Vector3d> com;               ///< (K+1) W coordinates at t_k, m
  std::vector<Eigen::Vector3d> com_velocity;      ///< (K+1) W coordinates, m/s
  std::vector<Eigen::Vector3d> com_acceleration;  ///< (K) W coordinates, constant per sample
  std::vector<Eigen::Vector3d> angular_momentum;  ///< (K+1) W coordinates; L3 a posteriori
  /// (3K) L̇(s) = d0 + d1 s + d2 s² on sample k (s = t − t_k), W coordinates: entries 3k..3k+2.
  std::vector<Eigen::Vector3d> momentum_rate_poly;
  std::vector<double> lz_dot;            ///< (K) mean L̇ along w3 over sample k (Fig. 5), N m
  std::vector<double> prescribed_force;  ///< (K) Σ f along w3 imposed by eq. (3), N
  std::vector<int> contact_count;        ///< (K) active contacts of sample k
  std::vector<int> contact_ids;          ///< (K·max_contacts) Schedule contact index per slot
  std::vector<Vector6d> wrench_local;    ///< (K·max_contacts) (f̃, l̃) in the contact frame
  std::vector<Vector6d> wrench_world;    ///< (K·max_contacts) (f, l) in world, at the contact
  std::vector<double> stance_times;      ///< t_ν of the stance sequence, s

  double build_ms = 0.0, solve_ms = 0.0;  ///< timings of the replan that produced this plan
  int qp_iterations = 0;
  double cost = 0.0;  ///< ½UᵀQU + vᵀU of the solution (eq. 8 without γ, halved)

  /// Index k of the sample containing t (clamped to [0, K−1]).
  int sample_index(double t) const;
  /// The plan at time t (held constant after the window, before t_0 the start state).
  PlanPoint sample(double t) const;
  /// Local wrench of slot `slot` of sample k.
  const Vector6d& wrench(int k, int slot) const { return wrench_local[k * max_contacts + slot]; }
};

}  // namespace corniche::preview
