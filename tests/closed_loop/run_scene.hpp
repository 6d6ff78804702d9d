// Runs the closed loop (Bullet world at 1 kHz + the wholebody Controller) for the tests, and
// collects the acceptance figures: completion, fall, CoM RMS against the preview plan, share
// of contact samples outside their friction cone / CoP polygon.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "control/model/robot_description.hpp"
#include "control/scene/scene.hpp"
#include "control/stance/sequence.hpp"
#include "control/wholebody/controller.hpp"
#include "control/wholebody/generators.hpp"
#include "server/sim/world.hpp"

namespace corniche::closed_loop {

struct RunResult {
  bool completed = false, failed = false, fell = false;
  std::string failure;
  double sim_time = 0.0;
  double com_rms = 0.0, com_max = 0.0;
  long contact_samples = 0, friction_violations = 0;
  double friction_ratio() const {
    return contact_samples > 0 ? double(friction_violations) / double(contact_samples) : 0.0;
  }
  int final_stance = 0;
  double min_base_height = 1e9;
  double com_sq = 0.0;  ///< Σ CoM error² over the samples with a plan (com_rms = √(com_sq / n))
  long com_samples = 0;  ///< samples with a plan
};

/// Adds one physics step to the acceptance figures: the measured CoM against the plan, and the
/// friction-cone / CoP check of every loaded surface (≥ 20 N) from the simulator's wrenches.
inline void account_step(const sim::World& world, const model::RobotDescription& robot,
                         const wholebody::Snapshot& s, RunResult& r) {
  if (s.plan != nullptr) {
    const double e = (s.com_measured - s.com_plan).norm();
    r.com_sq += e * e;
    r.com_max = std::max(r.com_max, e);
    ++r.com_samples;
  }
  const auto& cs = world.contacts();
  for (std::size_t i = 0; i < cs.size(); ++i) {
    if (!cs[i].in_contact || cs[i].wrench(2) < 20.0) continue;
    const auto& surf = robot.contacts[i];
    Eigen::Matrix2Xd v(2, surf.vertices.size());
    for (std::size_t k = 0; k < surf.vertices.size(); ++k) v.col(k) = surf.vertices[k].head<2>();
    ++r.contact_samples;
    if (!wholebody::wrench_in_contact_cone(cs[i].wrench, v, surf.friction, 1e-3))
      ++r.friction_violations;
  }
}

/// The CoM RMS of the steps accounted so far.
inline double com_rms(const RunResult& r) {
  return r.com_samples > 0 ? std::sqrt(r.com_sq / static_cast<double>(r.com_samples)) : 0.0;
}

inline void measure(const sim::World& w, const model::RobotDescription& robot,
                    wholebody::MeasuredState& m) {
  m.q = w.q();
  m.v = w.v();
  const auto& cs = w.contacts();
  for (std::size_t i = 0; i < cs.size() && i < m.surface_wrench.size(); ++i) {
    m.surface_wrench[i] = cs[i].wrench;
    m.surface_in_contact[i] = cs[i].in_contact;
  }
  const auto& os = w.objects();
  for (std::size_t i = 0; i < os.size() && i < m.object_pose.size(); ++i) {
    const Eigen::Quaterniond q(os[i].pose.linear());
    m.object_pose[i] << os[i].pose.translation(), q.coeffs();
    m.object_twist[i] << os[i].linear_velocity, os[i].angular_velocity;
  }
  (void)robot;
}

/// Runs until the controller completes or fails, or `max_time` s of simulated time.
inline RunResult run(const model::RobotDescription& robot, const scene::Scene& scene,
                     const wholebody::ControllerConfig& config, double max_time) {
  sim::World world(robot, scene);
  wholebody::Controller c(robot.model, robot, scene, config);
  auto m = wholebody::MeasuredState::zeros(robot.model, robot, scene);
  measure(world, robot, m);
  c.reset(m);
  RunResult r;
  if (std::getenv("CL_DEBUG") != nullptr && c.snapshot().sequence != nullptr)
    for (std::size_t i = 0; i < c.snapshot().sequence->stances.size(); ++i) {
      const auto& st = c.snapshot().sequence->stances[i];
      std::printf("stance %zu t %.3f com %.4f %.4f %.4f contacts %zu\n", i,
                  c.snapshot().sequence->times[i], st.com.x(), st.com.y(), st.com.z(),
                  st.contacts.size());
    }
  const double z0 = world.q()(2);
  while (world.time() < max_time) {
    measure(world, robot, m);
    const auto& cmd = c.update(m, world.time());
    world.set_position_targets(cmd.q_target, cmd.v_target);
    world.set_feedforward(cmd.tau);
    world.step();
    const auto& s = c.snapshot();
    if (std::getenv("CL_DEBUG") != nullptr && (world.steps() < 5 || world.steps() % 100 == 0))
      std::printf(
          "t %.3f %s/%s stance %d->%d com %.3f %.3f %.3f plan %.3f %.3f %.3f base z %.3f %s\n",
          world.time(), wholebody::to_string(s.status), wholebody::to_string(s.phase),
          s.stance_index, s.target_stance, s.com_measured.x(), s.com_measured.y(),
          s.com_measured.z(), s.com_plan.x(), s.com_plan.y(), s.com_plan.z(), world.q()(2),
          s.failure.c_str());
    r.min_base_height = std::min(r.min_base_height, world.q()(2));
    if (world.q()(2) < z0 - 0.35) r.fell = true;
    account_step(world, robot, s, r);
    if (s.status == wholebody::Status::Completed) {
      r.completed = true;
      break;
    }
    if (s.status == wholebody::Status::Failed || r.fell) {
      r.failed = true;
      r.failure = s.failure;
      break;
    }
  }
  r.sim_time = world.time();
  r.com_rms = com_rms(r);
  r.final_stance = c.snapshot().stance_index;
  return r;
}

}  // namespace corniche::closed_loop
