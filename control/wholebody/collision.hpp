// Collision avoidance in the whole-body QP (issue 6): velocity dampers on the distances between
// convex link geometries (self pairs from the robot description) and between links and the
// scene's terrain (every surface the link is not planned to touch), after Kanoun et al. and
// mc_rtc's CollisionConstraint. For a monitored pair at distance d < d_i (interval):
//   ḋ + dt d̈ ≥ −ξ (d − d_s) / (d_i − d_s)          (d_s: safety distance, ξ: damping 1/s)
// with ḋ = J_d v, d̈ = J_d q̈ + J̇_d v and J_d = nᵀ (J_p(p_a) − J_p(p_b)) at the witness points,
// written as rows J_d q̈ ≥ b on the robot accelerations. Like the joint-limit dampers, ξ is
// raised when a pair enters the interval faster than the nominal damper allows, so that the
// row is feasible from the current state (no braking asked for in one cycle).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "control/model/data.hpp"
#include "control/model/robot_description.hpp"
#include "control/scene/scene.hpp"
#include "control/wholebody/config.hpp"
#include "control/wholebody/convex_distance.hpp"

namespace corniche::wholebody {

/// Most collision damper rows written into one QP (the closest pairs win).
inline constexpr int kMaxCollisionRows = 16;

/// One collision primitive of a robot link, placed in its body frame.
struct LinkShape {
  std::string link;  ///< URDF link
  int body = 0;      ///< model body carrying it
  model::SE3 X_body_shape;
  ConvexShape shape;
  double bounding = 0.0;  ///< radius of its bounding sphere about the shape origin (m)
};

/// A monitored pair: shape `a` of the robot against shape `b` of the robot, or against terrain
/// element `terrain` of the scene.
struct MonitoredPair {
  int a = -1;              ///< index into shapes()
  int b = -1;              ///< index into shapes(), −1 for an environment pair
  int terrain = -1;        ///< index into the scene's terrain (environment pairs)
  Distance last;           ///< distance at the last update (only when checked by the narrow phase)
  bool checked = false;    ///< narrow phase ran at the last update (bounding spheres within d_i)
  bool active = false;     ///< a row was written at the last update
  double xi = -1.0;        ///< adapted damping gain while inside the interval, −1 outside
  long active_cycles = 0;  ///< updates with this pair's row active
};

/// Builds and evaluates the collision damper rows for one robot (allocation-free per cycle).
class CollisionDampers {
 public:
  /// Collects the link shapes of `robot.collisions` and its self pairs (adjacent or not: the
  /// description chooses). Throws std::invalid_argument for a link without primitives.
  CollisionDampers(const model::Model& model, const model::RobotDescription& robot,
                   const DamperSettings& settings);

  /// Environment pairs: each `collisions.environment` link against each terrain element of
  /// `scene`, except the surfaces a contact of `stances` places that link's body on (a sole on
  /// the floor, a palm on its plank). Scene objects are not monitored (they move; the held one
  /// is touched on purpose). Call at setup and after the stance sequence changes.
  void set_environment(const scene::Scene& scene, const std::vector<scene::Stance>& stances);

  /// Evaluates every pair at the state in `data` (after computeAllTerms(q, v)) and writes the
  /// rows of the pairs closer than the interval: J() rows (1 x nv) and lower() so that
  /// J() q̈ ≥ lower() realises the damper for a control period `dt` (s). Returns rows().
  int update(const model::Data& data, const Eigen::Ref<const Eigen::VectorXd>& v, double dt);

  /// Switches the dampers off (update() then writes no row) or back on (default on).
  void set_enabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }

  /// Copies the rows of the last update into A (≥ rows() x nv; the q̈_robot columns of the QP's
  /// inequality block) and lower (≥ rows()); returns rows().
  int write(Eigen::Ref<Eigen::MatrixXd> A, Eigen::Ref<Eigen::VectorXd> lower) const;

  int rows() const { return rows_; }                   ///< rows of the last update
  const Eigen::MatrixXd& J() const { return J_; }      ///< (kMaxCollisionRows x nv)
  const Eigen::VectorXd& lower() const { return b_; }  ///< (kMaxCollisionRows)
  const std::vector<LinkShape>& shapes() const { return shapes_; }
  const std::vector<MonitoredPair>& pairs() const { return pairs_; }
  /// Index into pairs() of row r of the last update.
  int row_pair(int r) const { return row_pair_[static_cast<std::size_t>(r)]; }
  /// Human-readable name of pair i ("l_hand-chest", "l_forearm-plank").
  std::string pair_name(int i) const;
  long updates() const { return updates_; }                ///< update() calls
  long active_updates() const { return active_updates_; }  ///< updates with ≥ 1 row

  /// Distance of pair i at the state in `data` (narrow phase, world witnesses); `guess`: a
  /// direction from b to a to warm-start GJK with (e.g. the previous normal).
  Distance pair_distance(const model::Data& data, int i, const Eigen::Vector3d* guess = nullptr,
                         double stop_beyond = std::numeric_limits<double>::infinity()) const;
  /// J_d (1 x nv) of a distance result `d` of pair i: ḋ = J_d v. Needs data.J.
  void distance_jacobian(const model::Data& data, int i, const Distance& d,
                         Eigen::Ref<Eigen::RowVectorXd> Jd) const;
  /// J̇_d v of pair i at witnesses `d` (material-point accelerations for q̈ = 0; the rate of
  /// the normal is neglected). Needs data.v_body and data.a_bias_body.
  double distance_bias(const model::Data& data, int i, const Distance& d) const;

 private:
  int shape_of(const std::string& link, std::vector<int>& out) const;
  Eigen::Isometry3d placement(const model::Data& data, int shape) const;

  const model::Model& model_;
  DamperSettings settings_;
  std::vector<LinkShape> shapes_;
  std::vector<std::string> environment_links_;
  std::vector<model::ContactSurface> surfaces_;  // the robot's contact surfaces (exclusions)
  std::vector<MonitoredPair> pairs_;
  int n_self_ = 0;  // pairs_[0, n_self_) are self pairs
  std::vector<scene::Terrain> terrain_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd b_;
  Eigen::RowVectorXd Jrow_;
  std::vector<int> row_pair_;
  std::vector<std::pair<double, int>> candidates_;
  int rows_ = 0;
  bool enabled_ = true;
  long updates_ = 0, active_updates_ = 0;
};

}  // namespace corniche::wholebody
