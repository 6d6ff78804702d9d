#include "tests/server/http/synthetic_sim.hpp"

#include <chrono>
#include <cmath>

namespace corniche::http::testing {

std::shared_ptr<const scene::Scene> synthetic_scene() {
  auto s = std::make_shared<scene::Scene>();
  s->name = "carry";
  scene::Terrain ground;
  ground.name = "ground";
  ground.kind = scene::TerrainKind::Plane;
  s->terrain.push_back(ground);
  scene::Terrain table;
  table.name = "table";
  table.kind = scene::TerrainKind::Box;
  table.size = {0.6, 1.0, 0.7};
  table.pose.position = {0.5, -0.9, 0.35};
  s->terrain.push_back(table);
  scene::Object box;
  box.name = "box";
  box.size = {0.25, 0.25, 0.25};
  box.pose.position = {0.5, -0.8, 0.825};
  s->objects.push_back(box);
  return s;
}

std::shared_ptr<const core::StanceSequenceView> synthetic_stances(std::uint32_t revision) {
  auto v = std::make_shared<core::StanceSequenceView>();
  v->revision = revision;
  for (int i = 0; i < 3; ++i) {
    scene::Stance st;
    st.label = "stance " + std::to_string(i);
    for (int side : {-1, 1}) {
      if (i == 1 && side == 1) continue;  // a single support in the middle
      scene::Contact c;
      c.robot_surface = side < 0 ? "right_foot" : "left_foot";
      c.environment_surface = "ground";
      c.pose.position = {0.15 * i, 0.1 * side, 0.0};
      st.contacts.push_back(c);
    }
    v->stances.push_back(st);
    v->status.push_back(i == 0 ? core::StanceStatus::Active : core::StanceStatus::Future);
  }
  v->active = 0;
  return v;
}

std::shared_ptr<core::Snapshot> synthetic_snapshot(
    std::uint64_t step, double dt, std::shared_ptr<const core::StanceSequenceView> stances,
    std::shared_ptr<const scene::Scene> scene) {
  auto s = std::make_shared<core::Snapshot>();
  s->step = step;
  s->dt = dt;
  s->sim_time = step * dt;
  s->scene = std::move(scene);
  auto layout = std::make_shared<core::RobotLayout>();
  layout->link_names = {"base_link"};
  layout->object_names = {"box"};
  s->layout = layout;
  const double t = s->sim_time, w = 2.0;
  s->base.position = {0.0, 0.05 * std::sin(w * t), 0.85};
  s->link_poses = {s->base};
  s->object_poses = {s->scene->objects.at(0).pose};
  s->com = {0.0, 0.05 * std::sin(w * t), 0.8};
  s->com_velocity = {0.0, 0.05 * w * std::cos(w * t), 0.0};
  s->momentum[5] = 0.5 * std::sin(w * t);  // L_z about the CoM
  const double weight = 60.0 * 9.81, share = 0.5 + 0.4 * std::sin(w * t);
  for (int side : {1, -1}) {
    core::ContactWrench w;
    w.robot_surface = side > 0 ? "left_foot" : "right_foot";
    w.environment_surface = "ground";
    w.force = Eigen::Vector3d(0, 0, (side > 0 ? share : 1 - share) * weight);
    w.pose.position = {0.0, 0.1 * side, 0.0};
    s->contacts.push_back(w);
  }
  s->phase = "hold";
  s->active_stance = 0;
  s->stances = std::move(stances);
  // A plan sampled every 0.1 s over the next 2 s, recomputed every 0.5 s.
  auto plan = std::make_shared<core::PlanView>();
  const double t0 = std::floor(t / 0.5) * 0.5;
  plan->step = static_cast<std::uint64_t>(t0 / dt);
  plan->sim_time = t0;
  plan->status = "optimal";
  for (int k = 0; k <= 20; ++k) {
    core::PlanSample p;
    p.time = t0 + 0.1 * k;
    p.com = {0.0, 0.05 * std::sin(w * p.time) * 0.95, 0.8};
    p.angular_momentum.z() = 0.45 * std::sin(w * p.time);
    plan->samples.push_back(p);
  }
  s->plan = plan;
  return s;
}

SyntheticSim::SyntheticSim(core::SnapshotBuffer& buffer, core::CommandQueue& queue,
                           core::EventLog* events, int steps_per_tick)
    : buffer_(buffer),
      queue_(queue),
      events_(events),
      steps_per_tick_(steps_per_tick),
      scene_(synthetic_scene()),
      stances_(synthetic_stances(0)) {
  buffer_.publish(synthetic_snapshot(0, 0.001, stances_, scene_));
  thread_ = std::thread([this] { run(); });
}

SyntheticSim::~SyntheticSim() {
  stop_ = true;
  queue_.wake();
  thread_.join();
}

core::Reply SyntheticSim::apply(const core::Command& c) {
  using K = core::CommandKind;
  using R = core::ReplyCode;
  switch (c.kind) {
    case K::Pause:
      paused_ = true;
      break;
    case K::Resume:
      paused_ = false;
      break;
    case K::Step:
      paused_ = true;
      pending_steps_ += c.steps;
      break;
    case K::Reset:
      step_ = 0;
      held_.clear();
      break;
    case K::Pickup:
      if (c.object != "box") return core::reject(c, R::UnknownObject, "object", "no such object");
      if (!held_.empty()) return core::reject(c, R::WrongState, "object", "already holding");
      held_ = c.object;
      break;
    case K::Release:
      if (held_.empty()) return core::reject(c, R::WrongState, "object", "holding nothing");
      held_.clear();
      break;
    case K::SetTiming:
    case K::DeleteStance:
    case K::UpdateStance:
    case K::MoveContact:
    case K::InsertStance: {
      const int n = static_cast<int>(stances_->stances.size());
      if (c.stance_index < 0 || c.stance_index >= n + (c.kind == K::InsertStance))
        return core::reject(c, R::UnknownStance, "stance_index", "no such stance");
      if (c.stance_index == 0 && c.kind != K::InsertStance)
        return core::reject(c, R::StanceLocked, "stance_index", "stance 0 is in progress");
      stances_ = synthetic_stances(stances_->revision + 1);
      break;
    }
    default:
      break;
  }
  return core::accept(c, step_);
}

void SyntheticSim::run() {
  std::vector<core::PendingCommand> pending;
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    pending.clear();
    queue_.drain(pending);
    for (auto& p : pending) p.reply(apply(p.command));
    int n = paused_ ? 0 : steps_per_tick_;
    if (paused_ && pending_steps_ > 0) {
      n = static_cast<int>(std::min<std::uint32_t>(pending_steps_, steps_per_tick_));
      pending_steps_ -= n;
    }
    if (n > 0 || !pending.empty()) {
      step_ += n;
      total_steps_ += n;
      auto s = synthetic_snapshot(step_, 0.001, stances_, scene_);
      s->paused = paused_;
      s->held_object = held_;
      s->realtime_factor = 1.0;
      buffer_.publish(std::move(s));
    }
    next += std::chrono::milliseconds(1);
    queue_.wait_until(next);
    std::this_thread::sleep_until(next);
  }
  queue_.close();
}

}  // namespace corniche::http::testing
