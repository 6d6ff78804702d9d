// The Bullet world of server/sim as the loop's Plant: PD targets in, measurements out in the
// loop's terms (world-frame contact wrenches, link poses, CoM and centroidal momentum from the
// robot model).
#pragma once

#include <memory>

#include "control/model/data.hpp"
#include "control/model/robot_description.hpp"
#include "server/core/world.hpp"
#include "server/sim/world.hpp"

namespace corniche::core {

class BulletPlant final : public Plant {
 public:
  /// A Bullet world for `robot` in `scene` (both must outlive the plant); throws what
  /// sim::World throws.
  /// `mode`: PositionPd takes the targets' q, v and feed-forward torques; Torque applies their
  /// torques alone (no joint PD).
  BulletPlant(const model::RobotDescription& robot, const scene::Scene& scene,
              const sim::WorldOptions& options = {},
              sim::JointMode mode = sim::JointMode::PositionPd);

  const RobotLayout& layout() const override { return layout_; }
  double dt() const override { return world_.options().dt; }
  void reset() override {
    world_.reset();
    world_.set_mode(mode_);
  }
  void command(const JointTargets& t) override;
  void step() override { world_.step(); }
  void measure(PlantState& out) const override;

 private:
  const model::RobotDescription& robot_;
  sim::World world_;
  sim::JointMode mode_;
  RobotLayout layout_;
  mutable model::Data data_;
  mutable std::vector<sim::LinkTouch> touches_;  ///< reused by measure()
};

}  // namespace corniche::core
