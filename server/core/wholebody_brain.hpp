// The closed-loop controller of control/wholebody as the loop's Brain: measurements in the
// model's terms in, PD targets and feed-forward torques out; stance edits checked here first
// (names, surfaces, locked stances: stance_edit.hpp) and then by the controller itself (its
// preview feasibility), pickups checked for name and reach before the controller sees them.
#pragma once

#include <memory>
#include <vector>

#include "control/model/robot_description.hpp"
#include "control/wholebody/controller.hpp"
#include "server/core/world.hpp"

namespace corniche::core {

class WholebodyBrain final : public Brain {
 public:
  /// `robot` and `scene` must outlive the brain; throws what the controller throws.
  WholebodyBrain(const model::RobotDescription& robot, std::shared_ptr<const scene::Scene> scene,
                 const wholebody::ControllerConfig& config = {});

  void reset(const PlantState& measured) override;
  void update(const PlantState& measured, double t, JointTargets& out) override;
  const BrainStatus& status() const override { return status_; }
  std::shared_ptr<const StanceSequenceView> stances() const override { return view_; }
  Reply apply(const Command& c, std::uint64_t step, const PlantState& measured) override;
  BrainTimings timings() const override;

 private:
  void fill_measured(const PlantState& p);
  void refresh_status();
  void refresh_view(bool force);
  void refresh_stances();

  const model::RobotDescription& robot_;
  std::shared_ptr<const scene::Scene> scene_;
  wholebody::Controller controller_;
  wholebody::MeasuredState measured_;
  std::vector<std::string> surfaces_;
  std::vector<scene::Stance> stances_;
  std::shared_ptr<const StanceSequenceView> view_;
  std::uint32_t revision_ = 0;
  int view_current_ = -1, view_target_ = -1;
  BrainStatus status_;
  double plan_key_ = -1.0;
};

}  // namespace corniche::core
