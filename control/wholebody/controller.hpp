// The top-level closed-loop controller: stance/pickup state machine + preview replans +
// whole-body QP, called by the server loop once per physics step (Section III-A, Fig. 2).
//
// Usage (one simulation thread):
//   Controller c(model, robot, scene, config);   // setup: may throw on bad input
//   c.reset(measured);                           // once, with the initial measured state
//   loop: cmd = c.update(measured, t);           // every physics step (rates handled inside)
//         apply cmd.q_target / cmd.tau to the simulator
//   between steps: c.edit_stance(...), c.pickup("box"), c.release("box")
// Nothing on the update() path allocates or throws.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "control/wholebody/config.hpp"

namespace corniche::model {
struct Model;
struct RobotDescription;
}  // namespace corniche::model
namespace corniche::scene {
struct Scene;
struct Stance;
}  // namespace corniche::scene
namespace corniche::stance {
struct StanceSequence;
}  // namespace corniche::stance
namespace corniche::preview {
struct PreviewPlan;
}  // namespace corniche::preview

namespace corniche::wholebody {

/// Measured (or estimated) state given to the controller each physics step.
struct MeasuredState {
  /// (model nq) configuration in the model's convention: floating base then joints.
  Eigen::VectorXd q;
  /// (model nv) generalized velocity in the model's convention (base twist then joints).
  Eigen::VectorXd v;
  /// (n robot contact surfaces of the description, in its order) measured contact wrench on the
  /// robot at each surface frame, expressed in that frame as (force; moment), N and N·m.
  std::vector<Eigen::Matrix<double, 6, 1>> surface_wrench;
  /// (same size) true when the simulator reports that surface touching the environment.
  std::vector<bool> surface_in_contact;
  /// (n scene objects, in scene order) object pose: position (3) and quaternion (x, y, z, w).
  std::vector<Eigen::Matrix<double, 7, 1>> object_pose;
  /// (n scene objects) object twist in the world: linear (3) then angular (3).
  std::vector<Eigen::Matrix<double, 6, 1>> object_twist;

  /// A state sized for `model` and `scene` (all zeros, identity quaternions).
  static MeasuredState zeros(const model::Model& model, const model::RobotDescription& robot,
                             const scene::Scene& scene);
};

/// Joint commands for the simulator, in the model's actuated-joint order.
struct JointCommand {
  Eigen::VectorXd q_target;  ///< (n actuated joints) position targets for the PD loop, rad
  Eigen::VectorXd v_target;  ///< (n actuated joints) velocity targets for the PD loop, rad/s
  Eigen::VectorXd tau;       ///< (n actuated joints) QP torques (torque mode / feed-forward), N·m
};

/// The outcome of one update().
enum class Status {
  Running,    ///< tracking the stance sequence
  Holding,    ///< the last QP failed: the previous safe command is held (see failure reason)
  Completed,  ///< the stance sequence reached its last stance and the robot is settled
  Failed,     ///< a transition failed (contact timeout, fall, repeated QP failure): stopped
};

/// Lower-case name ("running", "holding", "completed", "failed").
const char* to_string(Status s);

/// What the state machine is doing.
enum class Phase {
  Idle,          ///< before reset()
  Standing,      ///< holding the current stance (no transition under way)
  Support,       ///< support transition: CoM moves, contacts held
  MoveRelease,   ///< move transition: unloading then lifting the moving link
  MoveSwing,     ///< move transition: the link follows its eq. (16) swing trajectory
  MoveApproach,  ///< move transition: waiting for the contact to be measured
  PickupReach,   ///< pickup: reaching the pre-grasp posture
  PickupGrasp,   ///< pickup: closing both hands on the object
  PickupLift,    ///< pickup: carrying (robot + object model)
  Releasing,     ///< release: putting the object down and opening the hands
  Done,          ///< the sequence is finished
  Failed,        ///< stopped after a failure
};

/// Lower-case name of a phase ("standing", "support", "move_swing", ...).
const char* to_string(Phase p);

/// Read-only view of the controller after the last update().
struct Snapshot {
  Status status = Status::Running;
  Phase phase = Phase::Idle;
  int stance_index = 0;     ///< index in the stance sequence of the current stance
  int target_stance = 0;    ///< index of the stance being transited to (== stance_index if none)
  double time = 0.0;        ///< controller time of the last update, s
  double phase_time = 0.0;  ///< time spent in the current phase, s
  std::string failure;      ///< why the last failure happened ("" if none); stable until next
  /// (3) measured CoM, m: of the robot and the held object while one is held (the plan's model)
  Eigen::Vector3d com_measured = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_plan = Eigen::Vector3d::Zero();           ///< (3) preview CoM at time, m
  Eigen::Vector3d com_velocity_plan = Eigen::Vector3d::Zero();  ///< (3) m/s
  double lz_dot_wholebody = 0.0;  ///< finite-difference L̇z of the whole-body model, N·m
  double lz_dot_preview = 0.0;    ///< the preview's a-posteriori L̇z at time, N·m
  /// The last replan's measured state minus the previous plan's state at that time (world; zero
  /// when it had no previous plan of the same mass): CoM (m), velocity (m/s), L (kg m²/s). What
  /// the whole-body step tracked late or early, which a replan from the measured state adopts.
  Eigen::Vector3d replan_com_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d replan_velocity_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d replan_momentum_offset = Eigen::Vector3d::Zero();
  int qp_failures = 0;      ///< whole-body QP failures so far
  int holding_object = -1;  ///< scene object index held, -1 if none
  /// Latest preview plan (refilled in place by every replan; valid while the controller lives).
  const preview::PreviewPlan* plan = nullptr;
  /// The timed stance sequence in force (valid until the next command or update), or nullptr.
  const stance::StanceSequence* sequence = nullptr;
};

/// Timing figures of the run (ms), from the preallocated rings.
struct Timings {
  double wbc_ms_median = 0.0, wbc_ms_p99 = 0.0;  ///< whole-body step (model + build + solve)
  double preview_ms_median = 0.0;                ///< preview replan
  std::size_t wbc_cycles = 0, preview_replans = 0;
  double wbc_ms_total = 0.0, preview_ms_total = 0.0;  ///< sums over the run
};

/// Reply to a command applied between steps.
struct CommandReply {
  bool accepted = false;
  std::string reason;  ///< why it was rejected ("" when accepted)
};

/// Where a commanded pickup can take an object from (in the frame of the supports of the stance
/// it starts from: x forward, y left, z up, origin at their midpoint) and how long it takes.
struct PickupReach {
  double ahead_min = 0.15, ahead_max = 0.6;   ///< m, object centre ahead of the feet
  double lateral_max = 0.2;                   ///< m, |object centre left of the feet|
  double height_min = 0.5, height_max = 1.2;  ///< m, object centre above the feet
  double hand_span_max = 0.45;                ///< m, widest object between the palms
  double grasp_from_back = 0.045;  ///< m, palm centre from the object's face towards the robot (the
                                   ///< wrists stay behind it: they are thicker than the hands)
  double reach_time = 1.5;         ///< s per hand to reach and make its contact
  double lift_time = 1.5;          ///< s to lift (and to put down)
};

/// Closed-loop multi-contact controller (stance/pickup state machine, preview, whole-body QP).
class Controller {
 public:
  /// Builds the controller for a robot and a scene (setup: throws std::runtime_error naming the
  /// cause if the scene's stances cannot be used with this robot). References must outlive it.
  Controller(const model::Model& model, const model::RobotDescription& robot,
             const scene::Scene& scene, const ControllerConfig& config = {});
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  /// Starts from `measured` at time 0: the first stance is taken as held, the first plan made.
  void reset(const MeasuredState& measured);

  /// One physics step at simulation time `t` (s): runs the state machine, replans when due,
  /// runs the whole-body QP when due, and returns the joint commands. Never allocates or throws.
  const JointCommand& update(const MeasuredState& measured, double t);

  /// The status and phase after the last update().
  const Snapshot& snapshot() const;
  /// Timing medians of the whole-body step and the preview replans so far.
  Timings timings() const;

  /// Replaces stance `index` (> current stance) of the sequence with `stance`; the plan is
  /// recomputed at the next update. Rejected if it is the current or a past stance, or invalid.
  CommandReply edit_stance(int index, const scene::Stance& stance);
  /// Replaces the stances [first, end) by `tail` (so stances can be inserted or deleted),
  /// first > the stance being transited to; rebuilds postures and timings, then plans the
  /// edited sequence with the preview from `measured` to its end and rejects, restoring the
  /// sequence, with the preview's reason if a window fails. Command time (allocates).
  CommandReply replace_future_stances(int first, const std::vector<scene::Stance>& tail,
                                      const MeasuredState& measured);
  /// Picks up the named scene object with both hands after the stance being transited to:
  /// reach with the left palm, grasp with the right, lift (robot + object model from the
  /// grasp); the later stances carry it. Rejected ("out of reach: ...") when the object is
  /// outside pickup_reach() or no posture takes it; accepted unchanged when the sequence
  /// already takes it. Command time (allocates).
  CommandReply pickup(const std::string& object);
  /// Puts the held object down after the stance being transited to (lowered back to its grasp
  /// height over the supports, then the hands open one by one; the later stances without it).
  /// `object` may be empty (the held one).
  CommandReply release(const std::string& object);
  /// Reach and timing of commanded pickups (editable before a command).
  PickupReach& pickup_reach();

  /// The configuration in force.
  const ControllerConfig& config() const;
  /// The stance sequence in force, in the scene's form (changed by edits, commanded pickups and
  /// releases); valid until the next command.
  const std::vector<scene::Stance>& stances() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace corniche::wholebody
