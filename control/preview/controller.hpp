// The multi-contact model preview controller (Section II, III-C, IV of the paper).
//
// Each replan: sample grid aligned on contact changes → per-sample flywheel model (eqs. 12–14)
// → condensed prediction (eq. 15) and cost (eq. 8) → constraints (3), (9)–(11) → QP (control/qp,
// warm-started) → plan. Sized once for K samples and S contact slots; replan never allocates.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "control/preview/plan.hpp"
#include "control/preview/schedule.hpp"
#include "control/preview/settings.hpp"

namespace corniche::preview {

/// The measured state the plan starts from (world frame).
struct MeasuredState {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();               ///< (3) m
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();      ///< (3) m/s
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  ///< (3) about the CoM, kg m²/s
};

/// What one replan did. On failure the output plan is left untouched (keep the previous one).
struct ReplanResult {
  Status status = Status::InvalidInput;
  char reason[192] = "";  ///< human-readable cause of a failure (empty when ok)
  double build_ms = 0.0;  ///< grid + model + condensing + constraints
  double solve_ms = 0.0;  ///< QP solve
  int qp_iterations = 0;
  bool ok() const { return status == Status::Ok; }
};

/// Receding-horizon preview controller with a workspace sized once.
class PreviewController {
 public:
  /// Allocates every buffer for `settings.samples` samples and `settings.max_contacts` slots.
  explicit PreviewController(const Settings& settings = {});
  ~PreviewController();
  PreviewController(PreviewController&&) noexcept;
  PreviewController& operator=(PreviewController&&) noexcept;
  PreviewController(const PreviewController&) = delete;
  PreviewController& operator=(const PreviewController&) = delete;

  /// Plans the window [t, t + horizon] from `state` and writes `plan` on success (the plan must
  /// come from make_plan()). Never allocates, never throws.
  ReplanResult replan(const Schedule& schedule, double t, const MeasuredState& state,
                      PreviewPlan& plan);

  /// True when `replan_period` has passed since the last successful replan (or none yet).
  bool replan_due(double t) const;
  /// A plan sized for this controller.
  PreviewPlan make_plan() const;

  const Settings& settings() const;
  /// Forgets the QP working set (the next replan starts cold).
  void reset_warm_start();

  /// The QP of the last replan (for tests and the IPOPT comparison of the benchmark; on the
  /// structured path its H is formed from the factor on the first call, which allocates).
  const qp::Problem& last_problem() const;
  /// First QP column of the local wrench (6) of contact slot `slot` at sample `sample` in
  /// last_problem() (the structured path packs the active slots first).
  int wrench_column(int sample, int slot) const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> w_;
};

}  // namespace corniche::preview
