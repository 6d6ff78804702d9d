// The two halves of a simulated world as the loop drives them: the plant (the physics, a
// robot in a scene) and the brain (the controller that turns measurements into joint targets
// and owns the stance sequence). Concrete ones: BulletPlant (server/sim), WholebodyBrain
// (control/wholebody) and HoldBrain (holds the initial posture); tests use small fakes.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/scene/scene.hpp"
#include "server/core/command.hpp"
#include "server/core/snapshot.hpp"

namespace corniche::core {

/// What the plant measures after a step (sized once by the plant; filled in place).
/// A robot link without a contact surface pressed by the terrain or a scene object (issue 6's
/// fall criterion: only planned links touch the environment).
struct LinkTouch {
  std::string link;           ///< the link (model body name)
  std::string touching;       ///< terrain element or scene object
  double normal_force = 0.0;  ///< N, summed over the pair's contact points
};

struct PlantState {
  scene::Pose base;                                        ///< floating base pose
  Eigen::Matrix<double, 6, 1> base_twist;                  ///< world linear, world angular
  Eigen::VectorXd q, dq, tau;                              ///< (n_joints)
  std::vector<scene::Pose> link_poses;                     ///< (n_links), layout order
  std::vector<scene::Pose> object_poses;                   ///< (n_objects), scene order
  std::vector<Eigen::Matrix<double, 6, 1>> object_twists;  ///< (n_objects) world lin, ang
  std::vector<ContactWrench> contacts;                     ///< robot surfaces touching something
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 6, 1> momentum = Eigen::Matrix<double, 6, 1>::Zero();  ///< lin, ang@CoM
  /// Generalized state in the robot model's convention (control/model/model.hpp), for brains
  /// built on the model: q_model (nq), v_model (nv). Empty for plants without a model.
  Eigen::VectorXd q_model, v_model;
  /// (n_surfaces, layout order) wrench on the robot at each surface, in the surface frame
  /// [force; moment], and whether the surface touches the environment.
  std::vector<Eigen::Matrix<double, 6, 1>> surface_wrench;
  std::vector<bool> surface_in_contact;
  /// Links without a contact surface pressed by the environment at the last step (plants that
  /// cannot tell leave it empty).
  std::vector<LinkTouch> link_touches;
};

/// Joint targets for the plant's PD loop plus feed-forward torques (n_joints each).
struct JointTargets {
  Eigen::VectorXd q, v, tau;
};

/// The simulated robot in its scene. Deterministic: same targets, same states.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Names of joints, links, objects and robot surfaces.
  virtual const RobotLayout& layout() const = 0;
  /// Physics period, s.
  virtual double dt() const = 0;
  /// Back to the scene's initial state.
  virtual void reset() = 0;
  /// Sets the targets used by the following steps.
  virtual void command(const JointTargets& targets) = 0;
  /// Advances the physics by one period.
  virtual void step() = 0;
  /// Fills `out` with the current measurements.
  virtual void measure(PlantState& out) const = 0;
};

/// What the brain reports after an update.
struct BrainStatus {
  std::string phase = "hold";
  int active_stance = 0;  ///< stance held or in progress
  std::uint32_t stances_done = 0;
  bool completed = false;  ///< the sequence is finished and the robot settled
  bool failed = false;     ///< the controller gave up (fall, repeated QP failure)
  std::string failure;
  std::string held_object;
  bool has_com_plan = false;
  Eigen::Vector3d com_plan = Eigen::Vector3d::Zero();  ///< planned CoM now (CoM error figure)
  /// true when com_measured is the brain's own measured CoM (else the loop uses the plant's)
  bool has_com_measured = false;
  Eigen::Vector3d com_measured = Eigen::Vector3d::Zero();  ///< CoM the brain tracks the plan with
  std::shared_ptr<const PlanView> plan;                    ///< latest plan, null if none
  /// L̇z about the CoM along the preferred axis (the paper's Fig. 5), N m: the whole body's by
  /// finite difference and the preview's a-posteriori value; has_lz false when not computed.
  bool has_lz = false;
  double lz_dot_wholebody = 0.0, lz_dot_preview = 0.0;
};

/// Timing figures of the controller, ms (zero when it has none).
struct BrainTimings {
  double wbc_ms_median = 0.0, wbc_ms_p99 = 0.0, preview_ms_median = 0.0;
  double wbc_ms_total = 0.0, preview_ms_total = 0.0;  ///< sums over the run (time split)
  std::size_t wbc_cycles = 0, preview_replans = 0;    ///< whole-body QP steps and replans run
};

/// The controller side of a world.
class Brain {
 public:
  virtual ~Brain() = default;
  /// Starts from the measured initial state at time 0.
  virtual void reset(const PlantState& measured) = 0;
  /// One physics step at sim time t: fills `out` with targets. Never throws.
  virtual void update(const PlantState& measured, double t, JointTargets& out) = 0;
  /// Status after the last update.
  virtual const BrainStatus& status() const = 0;
  /// The stance sequence in force (a new object after every change; never null).
  virtual std::shared_ptr<const StanceSequenceView> stances() const = 0;
  /// Checks a stance edit, pickup or release against the current state and applies it, or
  /// rejects it changing nothing. `step` is the step it takes effect at.
  virtual Reply apply(const Command& c, std::uint64_t step, const PlantState& measured) = 0;
  /// Timing figures so far.
  virtual BrainTimings timings() const { return {}; }
};

/// A plant and a brain for one robot in one scene.
struct World {
  std::shared_ptr<const void> resources;  ///< what plant and brain refer to (destroyed last)
  std::shared_ptr<const scene::Scene> scene;
  std::unique_ptr<Plant> plant;
  std::unique_ptr<Brain> brain;
};

/// Builds a world for a scene file (setup: throws std::exception with a message naming the
/// file and the reason). The loop calls it at start and for `load_scene` commands.
using WorldFactory = std::function<World(const std::filesystem::path& scene_file)>;

}  // namespace corniche::core
