// The swing trajectory of eq. (16): a cubic from the link's start point through a lifted
// waypoint to the contact's target point, arriving with zero velocity.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace corniche::stance {

/// Waypoint constants of eq. (16), paper defaults.
struct SwingParameters {
  double d_parallel = 0.1;  ///< d∥: fraction of p1 − p0 travelled at the waypoint
  double d_perp = 0.15;     ///< d⊥: lift along (p1 − p0)^⊥, as a fraction of |p1 − p0|
  /// The paper writes v^⊥ = n/‖n‖ × v with n in plane(v, z), n·v = 0, n·z ≥ 0. Taken literally
  /// that cross product is normal to plane(v, z) (sideways for a horizontal step) and does not
  /// lift the link. By default we use v^⊥ = ‖v‖ n/‖n‖ (the lift direction the paper's n
  /// defines); set true to use the literal cross product.
  bool literal_cross_product = false;
};

/// v^⊥ of eq. (16) for v = p1 − p0 and the approach direction `up` (unit): zero when v ∥ up.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& v, const Eigen::Vector3d& up,
                              bool literal_cross_product);

/// A position trajectory p(t) on [t0, t1], cubic in time on each piece.
///
/// Built as a cubic in s = (t − t0)/(t1 − t0) with p(0) = p0, p(s_wp) = p_wp, p(1) = p1,
/// p'(1) = 0, where s_wp is the chord-length parameter of the waypoint
/// (|p_wp − p0| / (|p_wp − p0| + |p1 − p_wp|)). Replanning from the link's actual position
/// (`replan`) keeps the target, the arrival time and the zero final velocity.
class SwingTrajectory {
 public:
  SwingTrajectory() = default;
  /// The swing from p0 at t0 to p1 at t1 (t1 > t0) lifted along `up`, eq. (16).
  SwingTrajectory(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& up,
                  double t0, double t1, const SwingParameters& params = {});

  /// Recomputes the remaining trajectory from the link's actual position at time t: through the
  /// waypoint if it is still ahead, else a Hermite cubic matching the nominal velocity at t.
  void replan(const Eigen::Vector3d& p_actual, double t);
  /// Eq. (16) again from the link's actual position at time t: a new waypoint between it and the
  /// target, with the same target, approach direction, parameters and arrival time (III-B: the
  /// starting point "depends on the actual position of the robot"). For a transition's start,
  /// where the planned start (the link's last contact pose, or its place in the initial posture
  /// for a link that was never in contact) can be far from the link. Holds the target at t ≥ t1.
  void restart(const Eigen::Vector3d& p_actual, double t);

  Eigen::Vector3d position(double t) const;      ///< (3) m, clamped outside [t0, t1]
  Eigen::Vector3d velocity(double t) const;      ///< (3) m/s, zero outside [t0, t1]
  Eigen::Vector3d acceleration(double t) const;  ///< (3) m/s², zero outside [t0, t1]
  /// Length of the path still ahead (the l of eq. (17) before any replan), m: composite Simpson
  /// quadrature (64 intervals) of the speed.
  double length() const;

  double start_time() const { return t0_; }
  double end_time() const { return t1_; }
  const Eigen::Vector3d& waypoint() const { return waypoint_; }
  double waypoint_time() const { return t_wp_; }
  const Eigen::Vector3d& target() const { return target_; }

 private:
  // p(t) = c0 + c1 τ + c2 τ² + c3 τ³ with τ = t − piece start; one piece from t0_ (or from the
  // last replan time) to t1_.
  Eigen::Vector3d c_[4] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                           Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double piece_start_ = 0.0;
  double t0_ = 0.0, t1_ = 1.0, t_wp_ = 0.0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d waypoint_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
  SwingParameters params_;

  void fit_through_waypoint(const Eigen::Vector3d& p_start, double t_start);
};

}  // namespace corniche::stance
