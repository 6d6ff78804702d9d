#include "server/core/wholebody_brain.hpp"

#include <algorithm>

#include "control/preview/plan.hpp"
#include "server/core/hold_brain.hpp"
#include "server/core/stance_edit.hpp"

namespace corniche::core {

WholebodyBrain::WholebodyBrain(const model::RobotDescription& robot,
                               std::shared_ptr<const scene::Scene> scene,
                               const wholebody::ControllerConfig& config)
    : robot_(robot),
      scene_(std::move(scene)),
      controller_(robot.model, robot, *scene_, config),
      measured_(wholebody::MeasuredState::zeros(robot.model, robot, *scene_)),
      stances_(scene_->stances) {
  for (const model::ContactSurface& c : robot.contacts) surfaces_.push_back(c.name);
  refresh_view(true);
}

void WholebodyBrain::fill_measured(const PlantState& p) {
  measured_.q = p.q_model;
  measured_.v = p.v_model;
  for (std::size_t i = 0; i < measured_.surface_wrench.size() && i < p.surface_wrench.size(); ++i) {
    measured_.surface_wrench[i] = p.surface_wrench[i];
    measured_.surface_in_contact[i] = p.surface_in_contact[i];
  }
  for (std::size_t i = 0; i < measured_.object_pose.size() && i < p.object_poses.size(); ++i) {
    const scene::Pose& o = p.object_poses[i];
    measured_.object_pose[i] << o.position, o.orientation.coeffs();  // x y z w
    measured_.object_twist[i] = p.object_twists[i];
  }
}

void WholebodyBrain::reset(const PlantState& measured) {
  fill_measured(measured);
  controller_.reset(measured_);
  stances_ = scene_->stances;
  revision_ = 0;
  plan_key_ = -1.0;
  status_ = BrainStatus{};
  refresh_status();
  refresh_view(true);
}

void WholebodyBrain::update(const PlantState& measured, double t, JointTargets& out) {
  fill_measured(measured);
  const wholebody::JointCommand& cmd = controller_.update(measured_, t);
  out.q = cmd.q_target;
  out.v = cmd.v_target;
  out.tau = cmd.tau;
  refresh_status();
  refresh_view(false);
}

void WholebodyBrain::refresh_status() {
  const wholebody::Snapshot& s = controller_.snapshot();
  status_.phase = wholebody::to_string(s.phase);
  status_.active_stance = s.stance_index;
  status_.stances_done = static_cast<std::uint32_t>(std::max(0, s.stance_index));
  status_.completed = s.status == wholebody::Status::Completed;
  status_.failed = s.status == wholebody::Status::Failed;
  status_.failure = s.failure;
  status_.held_object.clear();
  if (s.holding_object >= 0 && s.holding_object < static_cast<int>(scene_->objects.size())) {
    status_.held_object = scene_->objects[s.holding_object].name;
  }
  const preview::PreviewPlan* plan = s.plan;
  status_.has_com_plan = plan != nullptr && plan->valid;
  status_.com_plan = s.com_plan;
  // the CoM error figure compares the controller's own measured CoM with its plan at the same
  // time (the figure of tests/closed_loop), not the plant's CoM at the end of the step
  status_.has_com_measured = true;
  status_.com_measured = s.com_measured;
  // Fig. 5: the whole-body finite-difference L̇z against the preview's a-posteriori value
  status_.has_lz = status_.has_com_plan;
  status_.lz_dot_wholebody = s.lz_dot_wholebody;
  status_.lz_dot_preview = s.lz_dot_preview;
  // a new plan is published when its window start or cost changes (the controller refills
  // one PreviewPlan in place at every replan)
  if (plan != nullptr && plan->valid && !plan->times.empty()) {
    const double key = plan->times.front() * 1e6 + plan->cost;
    if (key != plan_key_) {
      plan_key_ = key;
      auto v = std::make_shared<PlanView>();
      v->sim_time = s.time;
      v->step = 0;
      v->feasible = true;
      v->status = "ok";
      v->solve_ms = plan->solve_ms;
      const int K = plan->num_samples;
      for (int k = 0; k <= K && k < static_cast<int>(plan->com.size()); ++k) {
        PlanSample p;
        p.time = plan->times[k];
        p.com = plan->com[k];
        p.com_velocity = plan->com_velocity[k];
        p.angular_momentum = plan->angular_momentum[k];
        const auto& st = plan->stance_times;
        p.stance =
            static_cast<int>(std::upper_bound(st.begin(), st.end(), p.time) - st.begin()) - 1;
        v->samples.push_back(p);
      }
      status_.plan = std::move(v);
    }
  }
}

void WholebodyBrain::refresh_view(bool force) {
  const wholebody::Snapshot& s = controller_.snapshot();
  if (!force && s.stance_index == view_current_ && s.target_stance == view_target_) return;
  view_current_ = s.stance_index;
  view_target_ = s.target_stance;
  auto v = std::make_shared<StanceSequenceView>();
  v->revision = revision_;  // bumps only at accepted edits (reset: 0), not at progress
  v->stances = stances_;
  v->status.resize(stances_.size());
  for (int i = 0; i < static_cast<int>(stances_.size()); ++i) {
    v->status[i] = i < s.stance_index     ? StanceStatus::Done
                   : i <= s.target_stance ? StanceStatus::Active
                                          : StanceStatus::Future;
  }
  v->active = std::max(s.stance_index, s.target_stance);
  v->done = static_cast<std::uint32_t>(std::max(0, s.stance_index));
  view_ = std::move(v);
}

Reply WholebodyBrain::apply(const Command& c, std::uint64_t step, const PlantState& measured) {
  const wholebody::Snapshot& s = controller_.snapshot();
  if (is_stance_edit(c.kind)) {
    EditContext ctx;
    ctx.scene = scene_.get();
    ctx.robot_surfaces = &surfaces_;
    ctx.stances = &stances_;
    ctx.first_editable = std::max(s.stance_index, s.target_stance) + 1;
    EditResult r = edit_stances(c, ctx);
    if (r.rejection) return *r.rejection;
    // every stance from the first one the edit changes (a moved contact moves in all the
    // stances that hold it) goes to the controller, which plans the result with its preview
    const int first = r.first_changed >= 0 ? r.first_changed : r.index;
    const std::vector<scene::Stance> tail(
        r.stances.begin() + std::min<std::ptrdiff_t>(first, r.stances.size()), r.stances.end());
    fill_measured(measured);  // the state after the last step (update refills it anyway)
    const wholebody::CommandReply w = controller_.replace_future_stances(first, tail, measured_);
    if (!w.accepted) {
      return reject(c, ReplyCode::Infeasible,
                    c.kind == CommandKind::MoveContact ? "pose" : "stance",
                    "the controller refused the edit: " + w.reason);
    }
    stances_ = std::move(r.stances);
    ++revision_;
    refresh_view(true);
    return accept(c, step);
  }
  if (c.kind == CommandKind::Pickup) {
    if (auto bad = check_reach(c, *scene_, measured)) return *bad;
    const wholebody::CommandReply w = controller_.pickup(c.object);
    if (!w.accepted) {
      const bool reach = w.reason.find("reach") != std::string::npos;
      return reject(c, reach ? ReplyCode::OutOfReach : ReplyCode::WrongState, "object",
                    "pickup of '" + c.object + "' refused: " + w.reason);
    }
    refresh_stances();  // the pickup added its reach/grasp/lift stances
    return accept(c, step);
  }
  if (c.kind == CommandKind::Release) {
    std::string object = c.object.empty() ? status_.held_object : c.object;
    if (object.empty()) return reject(c, ReplyCode::WrongState, "object", "no object is held");
    if (scene_->find_object(object) == nullptr) {
      return reject(c, ReplyCode::UnknownObject, "object",
                    "object '" + object + "' is not in scene '" + scene_->name + "'");
    }
    const wholebody::CommandReply w = controller_.release(object);
    if (!w.accepted) {
      return reject(c, ReplyCode::WrongState, "object", "release refused: " + w.reason);
    }
    refresh_stances();  // the release added its put-down stances
    return accept(c, step);
  }
  return reject(c, ReplyCode::InvalidArgument, "kind",
                std::string("the brain does not handle '") + to_string(c.kind) + "'");
}

void WholebodyBrain::refresh_stances() {
  // what DDS, the viewer and later stance edits see is the controller's sequence
  stances_ = controller_.stances();
  ++revision_;
  refresh_view(true);
}

BrainTimings WholebodyBrain::timings() const {
  const wholebody::Timings t = controller_.timings();
  return BrainTimings{t.wbc_ms_median,    t.wbc_ms_p99, t.preview_ms_median, t.wbc_ms_total,
                      t.preview_ms_total, t.wbc_cycles, t.preview_replans};
}

}  // namespace corniche::core
