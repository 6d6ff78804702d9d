#include "server/core/hold_brain.hpp"

#include <cstdio>

#include "server/core/stance_edit.hpp"

namespace corniche::core {

HoldBrain::HoldBrain(std::shared_ptr<const scene::Scene> scene,
                     std::vector<std::string> robot_surfaces)
    : scene_(std::move(scene)), robot_surfaces_(std::move(robot_surfaces)) {
  publish_sequence(scene_->stances);
}

void HoldBrain::publish_sequence(std::vector<scene::Stance> stances) {
  auto v = std::make_shared<StanceSequenceView>();
  v->revision = revision_++;
  v->stances = std::move(stances);
  v->status.assign(v->stances.size(), StanceStatus::Future);
  if (!v->status.empty()) v->status[0] = StanceStatus::Active;  // the initial stance is held
  v->active = v->stances.empty() ? -1 : 0;
  v->done = 0;
  view_ = std::move(v);
}

void HoldBrain::reset(const PlantState& measured) {
  hold_.q = measured.q;
  hold_.v = Eigen::VectorXd::Zero(measured.q.size());
  hold_.tau = Eigen::VectorXd::Zero(measured.q.size());
  status_ = BrainStatus{};
  status_.phase = "hold";
  revision_ = 0;
  publish_sequence(scene_->stances);
}

void HoldBrain::update(const PlantState&, double, JointTargets& out) {
  out.q = hold_.q;  // same size every step: Eigen reuses the storage
  out.v = hold_.v;
  out.tau = hold_.tau;
}

std::optional<Reply> check_reach(const Command& c, const scene::Scene& s,
                                 const PlantState& measured, double reach) {
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    if (s.objects[i].name != c.object) continue;
    const Eigen::Vector3d p = i < measured.object_poses.size() ? measured.object_poses[i].position
                                                               : s.objects[i].pose.position;
    const double d = (p - measured.base.position).head<2>().norm();
    if (d > reach) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "object '%s' is %.2f m from the robot (reach %.2f m)",
                    c.object.c_str(), d, reach);
      return reject(c, ReplyCode::OutOfReach, "object", buf);
    }
    return std::nullopt;
  }
  return reject(c, ReplyCode::UnknownObject, "object",
                "object '" + c.object + "' is not in scene '" + s.name + "'");
}

Reply HoldBrain::apply(const Command& c, std::uint64_t step, const PlantState& measured) {
  if (is_stance_edit(c.kind)) {
    EditContext ctx;
    ctx.scene = scene_.get();
    ctx.robot_surfaces = &robot_surfaces_;
    ctx.stances = &view_->stances;
    ctx.first_editable = 1;  // stance 0 is held
    EditResult r = edit_stances(c, ctx);
    if (r.rejection) return *r.rejection;
    publish_sequence(std::move(r.stances));
    return accept(c, step);
  }
  if (c.kind == CommandKind::Pickup) {
    const scene::Object* o = scene_->find_object(c.object);
    if (o == nullptr) {
      return reject(c, ReplyCode::UnknownObject, "object",
                    "object '" + c.object + "' is not in scene '" + scene_->name + "'");
    }
    if (!o->pickable) {
      return reject(c, ReplyCode::InvalidArgument, "object",
                    "object '" + c.object + "' is not pickable");
    }
    if (auto far = check_reach(c, *scene_, measured)) return *far;
    return reject(c, ReplyCode::WrongState, "object",
                  "no closed-loop controller is running: cannot pick up '" + c.object + "'");
  }
  if (c.kind == CommandKind::Release) {
    return reject(c, ReplyCode::WrongState, "object", "no object is held");
  }
  return reject(c, ReplyCode::InvalidArgument, "kind",
                std::string("the brain does not handle '") + to_string(c.kind) + "'");
}

}  // namespace corniche::core
