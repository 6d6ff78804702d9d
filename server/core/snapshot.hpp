// The latest state of the simulation as an immutable value, and the buffer through which the
// simulation thread hands it to readers (DDS publisher, renderer, HTTP) without ever waiting.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "control/scene/scene.hpp"

namespace corniche::core {

/// How the simulation thread paces its steps.
enum class ClockMode {
  Realtime,  ///< one physics step per physics period of wall time
  Fast,      ///< as fast as possible
  Stepped,   ///< only on request (`step N` commands)
};

/// Where each stance of the sequence is in its execution.
enum class StanceStatus { Done, Active, Future };

/// Names that do not change while one robot in one scene runs (shared by many snapshots).
struct RobotLayout {
  std::filesystem::path robot_description;  ///< robot YAML file
  std::filesystem::path urdf;               ///< URDF file named by the robot YAML
  std::vector<std::string> joint_names;     ///< (n_joints) actuated joints, state order
  std::vector<std::string> link_names;      ///< (n_links) URDF links, `link_poses` order
  std::vector<std::string> object_names;    ///< (n_objects) scene objects, `object_poses` order
  std::vector<std::string> surface_names;   ///< robot contact surfaces of the description
  /// (n_surfaces) contact polygon of each surface in its frame (x, y), m, counter-clockwise
  std::vector<std::vector<Eigen::Vector2d>> surface_polygons;
  std::vector<double> surface_friction;  ///< (n_surfaces) Coulomb coefficient of each surface
};

/// The stance sequence as the controller currently holds it (changes only between steps,
/// at an accepted edit, a reset or a scene load; shared by the snapshots in between).
struct StanceSequenceView {
  std::uint32_t revision = 0;          ///< bumps at each change
  std::vector<scene::Stance> stances;  ///< (n_stances)
  std::vector<StanceStatus> status;    ///< (n_stances)
  int active = -1;                     ///< stance in progress, -1 if none
  std::uint32_t done = 0;              ///< number of executed stances
};

/// One sample of the preview controller's plan.
struct PlanSample {
  double time = 0.0;                                           ///< s, absolute sim time
  Eigen::Vector3d com = Eigen::Vector3d::Zero();               ///< (3) m
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();      ///< (3) m/s
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  ///< (3) about the CoM
  int stance = -1;                                             ///< stance in support
};

/// The last preview plan (changes at each replan; shared by the snapshots in between).
struct PlanView {
  std::uint64_t step = 0;  ///< step at which it was computed
  double sim_time = 0.0;
  bool feasible = true;
  std::string status;
  double solve_ms = 0.0;
  std::vector<PlanSample> samples;
};

/// A measured contact wrench (world frame, about the robot surface frame origin).
struct ContactWrench {
  std::string robot_surface;
  std::string environment_surface;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< (3) N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< (3) N m
  scene::Pose pose;  ///< measured world pose of the robot surface frame
};

/// Everything a reader may want about one instant of the simulation. Immutable once published.
struct Snapshot {
  std::uint64_t step = 0;  ///< physics steps since the last reset or scene load
  double sim_time = 0.0;   ///< s
  double dt = 0.001;       ///< s, physics period

  std::shared_ptr<const scene::Scene> scene;  ///< the scene being simulated
  std::shared_ptr<const RobotLayout> layout;  ///< names for the arrays below

  scene::Pose base;  ///< floating base (URDF root)
  Eigen::Matrix<double, 6, 1> base_twist = Eigen::Matrix<double, 6, 1>::Zero();  ///< lin, ang
  Eigen::VectorXd q;                      ///< (n_joints) rad or m
  Eigen::VectorXd dq;                     ///< (n_joints)
  Eigen::VectorXd tau;                    ///< (n_joints) applied joint torques
  std::vector<scene::Pose> link_poses;    ///< (n_links) world pose of each link frame
  std::vector<scene::Pose> object_poses;  ///< (n_objects) world pose of each object centre

  Eigen::Vector3d com = Eigen::Vector3d::Zero();                               ///< (3) m
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();                      ///< (3) m/s
  Eigen::Matrix<double, 6, 1> momentum = Eigen::Matrix<double, 6, 1>::Zero();  ///< lin, ang@CoM
  std::vector<ContactWrench> contacts;  ///< measured contacts

  std::string phase;       ///< whole-body state-machine phase ("hold" without a controller)
  int active_stance = -1;  ///< -1 if none
  std::uint32_t stances_done = 0;
  std::string held_object;  ///< empty if none
  bool paused = false;
  bool fallen = false;
  bool done = false;  ///< the stance sequence has been executed to its end
  ClockMode clock = ClockMode::Realtime;
  double realtime_factor = 0.0;  ///< sim time / wall time over the last second

  std::shared_ptr<const StanceSequenceView> stances;  ///< never null once published
  std::shared_ptr<const PlanView> plan;               ///< null before the first plan
};

/// A fixed set of snapshots recycled once no reader holds them, so that the simulation thread
/// publishes at up to the physics rate without allocating: a recycled snapshot keeps the storage
/// of its vectors and strings, which same-sized assignments reuse. Simulation thread only.
class SnapshotPool {
 public:
  /// `size` snapshots, allocated now (readers holding more than size - 1 at once make it grow).
  explicit SnapshotPool(std::size_t size = 8);

  /// A snapshot that no reader holds (its previous contents still in place, to be overwritten
  /// field by field); allocates a new one only when every snapshot of the pool is held.
  std::shared_ptr<Snapshot> acquire();

  /// Snapshots owned by the pool (grows only when readers hold them all).
  std::size_t size() const { return pool_.size(); }

 private:
  std::vector<std::shared_ptr<Snapshot>> pool_;
  std::size_t next_ = 0;  // round robin: the oldest snapshot is the likeliest to be free
};

/// Holds the latest published snapshot. One writer (the simulation thread), any number of
/// readers; a reader only copies a shared_ptr under a short lock and never delays the writer
/// by more than that.
class SnapshotBuffer {
 public:
  /// Replaces the latest snapshot and wakes the waiting readers (simulation thread only).
  void publish(std::shared_ptr<const Snapshot> s);

  /// The latest snapshot, or null before the first one.
  std::shared_ptr<const Snapshot> latest() const;

  /// The number of snapshots published so far (a reader's cursor for `wait_newer`).
  std::uint64_t generation() const;

  /// Waits until a snapshot newer than `generation` is published or `timeout` passes; returns
  /// the latest snapshot (possibly not newer on timeout) and updates `generation`.
  std::shared_ptr<const Snapshot> wait_newer(std::uint64_t& generation,
                                             std::chrono::milliseconds timeout) const;

  /// Wakes every waiting reader for good: later `wait_newer` calls return at once (shutdown).
  void close();
  /// True after close().
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::shared_ptr<const Snapshot> latest_;
  std::uint64_t generation_ = 0;
  bool closed_ = false;
};

}  // namespace corniche::core
