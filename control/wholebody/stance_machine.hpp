// The stance state machine (Section III-A, IV-A): walks the timed stance sequence, decides
// which contacts the whole-body QP holds, which link follows its eq. (16) swing, and when a
// contact counts as made; reports a timeout as a failure.
//
// Transition ν (stance ν → ν+1, over [t_ν, t_ν+1]), as control/stance/sequence.hpp defines it:
// - support: the contacts of stance ν are held while the preview moves the CoM;
// - release: the contacts of stance ν are held, the leaving one is unloaded over the last part
//   of the transition, and dropped at t_ν+1;
// - make: the contacts of stance ν are held, the moving link follows its swing (recomputed from
//   the link's actual position when the swing starts), then approaches along the contact normal
//   until the simulator measures the contact; a contact not made `contact_timeout` after t_ν+1
//   fails the run. A link starting well below its target surface (a hand onto the corniche
//   plank) rises along the normal, moves across and comes down onto it instead of eq. (16);
//   the orientation turns from the link's to the target's over the swing.
// - a released contact that the next transition does not make again (a hand leaving its
//   support for good) withdraws along its surface normal and then moves with the base.
// Contacts on an object (grasps) become reciprocal contacts of the QP once every grasp contact
// of the stance is made (the robot + object switch of Section IV).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "control/model/data.hpp"
#include "control/model/robot_description.hpp"
#include "control/scene/scene.hpp"
#include "control/stance/sequence.hpp"
#include "control/wholebody/config.hpp"
#include "control/wholebody/controller.hpp"
#include "control/wholebody/wholebody_controller.hpp"

namespace corniche::wholebody {

/// Where the machine stands after advance().
struct MachineState {
  Phase phase = Phase::Standing;
  int transition = 0;  ///< ν of the transition under way (== stance count − 1 at the end)
  double phase_start = 0.0;
  bool failed = false;
  bool finished = false;  ///< past the last stance time with every contact made
  std::string failure;
};

/// Where a held object should be once a stance is reached (the carry pose of the controller).
struct ObjectGoal {
  bool valid = false;  ///< false: no object held in that stance
  model::SE3 X_world_object;
};

/// Stance/pickup state machine over a timed stance sequence.
class StanceMachine {
 public:
  /// `surfaces[ν][i]` is the robot-description contact index of contact i of stance ν.
  StanceMachine(const model::RobotDescription& robot, const scene::Scene& scene,
                const ControllerConfig& config);

  /// Starts at time t (stance 0 held). `seq` and `surfaces` must outlive the machine's use.
  void start(const stance::StanceSequence& seq, const std::vector<std::vector<int>>& surfaces,
             double t);

  /// Per-stance goals of the held object (index = stance), or nullptr; must outlive the use.
  /// While an object is held, both palms get frame targets that move it from where it was at
  /// the start of the transition to the goal of the stance being transited to.
  void set_object_goals(const std::vector<ObjectGoal>* goals) { goals_ = goals; }

  /// Moves through phases at time t given the measurement and the model data at the measured
  /// state (frame placements filled). Never allocates.
  void advance(double t, const MeasuredState& m, const model::Data& d);

  /// Writes the active contacts, contact targets and held-object state into `ref`.
  void fill(double t, const MeasuredState& m, const model::Data& d, WholeBodyReference& ref);

  /// Continues after the stances from `first_new` on were replaced (the sequence was rebuilt in
  /// place, `first_new` > the stance being transited to): a machine standing in stance
  /// first_new − 1 (finished or not) starts its new transition at the next advance().
  void resume(int first_new);

  const MachineState& state() const { return s_; }
  /// Index of the scene object held (-1 if none).
  int held_object() const { return held_; }

 private:
  void begin_transition(int nu, double t, const model::Data& d);
  bool contact_measured(int surface, const MeasuredState& m) const;
  model::SE3 contact_target(const stance::Contact& c, const MeasuredState& m) const;
  int object_index(const std::string& name) const;
  void start_retreat(int surface, const Eigen::Vector3d& normal, double t, const MeasuredState& m,
                     const model::Data& d);

  const model::RobotDescription& robot_;
  const scene::Scene& scene_;
  ControllerConfig config_;
  const stance::StanceSequence* seq_ = nullptr;
  const std::vector<std::vector<int>>* surfaces_ = nullptr;
  MachineState s_;
  stance::SwingTrajectory swing_;
  bool swing_ready_ = false;
  // Make transitions: the link orientation at the swing start (slerped to the target's over
  // [swing start, rotation_end_]), the contact point planned for (p1), and, for a surface above
  // the link's start, the descent along −n from p1 + descent_ n over [descent_start_, swing_end_].
  Eigen::Quaterniond swing_q0_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d swing_goal_ = Eigen::Vector3d::Zero();
  double descent_ = 0.0;
  Eigen::Vector3d above_[3] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Zero()};  ///< start, risen, over the contact
  double above_times_[3] = {0.0, 0.0, 0.0};               ///< start of rise, across, descent
  double descent_start_ = 0.0, swing_end_ = 0.0, rotation_start_ = 0.0, rotation_end_ = 0.0;
  bool made_ = false;     ///< the moving contact of a make transition is made
  bool begun_ = false;    ///< the first transition has been started
  bool restart_ = false;  ///< resume(): begin the current transition again at the next advance
  int held_ = -1;
  std::vector<model::SE3> X_object_contact_;  ///< per robot surface, fixed at grasp
  const std::vector<ObjectGoal>* goals_ = nullptr;
  // Withdrawal of released contacts that are not made again at once (per robot surface): the
  // link pose at the release in the base frame, the surface normal in the base frame, the start.
  struct Retreat {
    bool active = false;
    double start = 0.0;
    model::SE3 X_base_link;
    Eigen::Vector3d normal_base = Eigen::Vector3d::UnitZ();
  };
  std::vector<Retreat> retreats_;
  model::SE3 X_object_measured_;  ///< held object at the last advance()
  model::SE3 X_object_from_;      ///< held object at the start of the transition
};

}  // namespace corniche::wholebody
