// The brain used when no closed-loop controller is available: it holds the initial posture with
// the plant's PD loop, keeps and edits the stance sequence (same checks as every brain), and
// rejects pickups it cannot perform. Lets the server run end to end before the controller walks.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "server/core/world.hpp"

namespace corniche::core {

class HoldBrain final : public Brain {
 public:
  /// Holds the posture measured at reset; `robot_surfaces` are the description's surfaces.
  HoldBrain(std::shared_ptr<const scene::Scene> scene, std::vector<std::string> robot_surfaces);

  void reset(const PlantState& measured) override;
  void update(const PlantState& measured, double t, JointTargets& out) override;
  const BrainStatus& status() const override { return status_; }
  std::shared_ptr<const StanceSequenceView> stances() const override { return view_; }
  Reply apply(const Command& c, std::uint64_t step, const PlantState& measured) override;

 private:
  void publish_sequence(std::vector<scene::Stance> stances);

  std::shared_ptr<const scene::Scene> scene_;
  std::vector<std::string> robot_surfaces_;
  std::shared_ptr<const StanceSequenceView> view_;
  BrainStatus status_;
  JointTargets hold_;
  std::uint32_t revision_ = 0;
};

/// Horizontal reach check shared by brains: the object's centre within `reach` m (in the
/// ground plane) of the base; the rejection names `object`.
std::optional<Reply> check_reach(const Command& c, const scene::Scene& s,
                                 const PlantState& measured, double reach = 0.8);

}  // namespace corniche::core
