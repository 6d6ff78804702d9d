// Runs the closed loop (Bullet world at 1 kHz + the wholebody Controller) for the tests, and
// collects the acceptance figures: completion, fall, CoM RMS against the preview plan, share
// of contact samples outside their friction cone / CoP polygon.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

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
  /// Lowest base height over the lowest support of the stance in force, m.
  double min_base_over_supports = 1e9;
  std::string fall_reason;  ///< why `fell` was set ("" if not)
};

/// The fall: the base below this height over the lowest (non-object) support of the
/// stance in force, m (Mistral stands at ~0.74, crouches to ~0.70 on the corniche ridge).
inline constexpr double kFallBaseHeight = 0.4;
/// A robot surface pressed harder than this (N, normal) by the terrain or an object counts as
/// touching (lighter touches are the approach of a contact being made).
inline constexpr double kTouchForce = 20.0;

/// The "no fall" after one physics step, from the simulator: the base stays
/// kFallBaseHeight above the supports, and only planned surfaces touch the environment (a
/// surface loaded while neither the stance in force nor the one being transited to has it, e.g.
/// a released palm left pressing on the corniche plank). Sets r.fell and r.fall_reason.
inline void check_fall(const sim::World& world, const model::RobotDescription& robot,
                       const wholebody::Snapshot& s, RunResult& r) {
  if (s.sequence == nullptr || s.sequence->stances.empty()) return;
  const auto& stances = s.sequence->stances;
  const int n = static_cast<int>(stances.size());
  const auto& now = stances[static_cast<std::size_t>(std::clamp(s.stance_index, 0, n - 1))];
  const auto& next = stances[static_cast<std::size_t>(std::clamp(s.target_stance, 0, n - 1))];
  double zs = std::numeric_limits<double>::infinity();
  for (const auto& c : now.contacts)
    if (!c.on_object) zs = std::min(zs, c.position().z());
  if (std::isfinite(zs)) {
    const double h = world.q()(2) - zs;
    r.min_base_over_supports = std::min(r.min_base_over_supports, h);
    if (h < kFallBaseHeight && !r.fell) {
      r.fell = true;
      r.fall_reason = "base " + std::to_string(h) + " m over the lowest support at t " +
                      std::to_string(world.time()) + " s";
    }
  }
  const auto& cs = world.contacts();
  for (std::size_t i = 0; i < cs.size() && i < robot.contacts.size(); ++i) {
    if (!cs[i].in_contact || cs[i].wrench(2) < kTouchForce) continue;
    const std::string& name = robot.contacts[i].name;
    bool planned = false;
    for (const auto* st : {&now, &next})
      for (const auto& c : st->contacts) planned = planned || c.robot_surface == name;
    if (!planned && !r.fell) {
      r.fell = true;
      r.fall_reason = "unplanned contact: " + name + " pressed by " + cs[i].touching + " with " +
                      std::to_string(cs[i].wrench(2)) + " N at t " + std::to_string(world.time()) +
                      " s (stances " + std::to_string(s.stance_index) + "->" +
                      std::to_string(s.target_stance) + ")";
    }
  }
}

/// The other half of the "only planned links touch the environment": a robot link that
/// carries no contact surface (a thigh, a forearm, a shin) has no planned contact, so the
/// terrain or an object pressing it with at least kTouchForce (N, normal, summed over the
/// pair's points: sim::World::link_touches) is a fall, brief impacts included (a knee hitting a
/// pedestal is a collision the plan did not foresee). Links with a surface are check_fall's.
/// Sets r.fell and r.fall_reason.
inline void check_link_touches(const sim::World& world, const model::RobotDescription& robot,
                               RunResult& r) {
  static thread_local std::vector<sim::LinkTouch> touches;  // reused: no allocation per step
  world.link_touches(touches);
  for (const sim::LinkTouch& t : touches) {
    if (t.surface >= 0 || t.normal_force < kTouchForce || r.fell) continue;
    r.fell = true;
    r.fall_reason = "unplanned contact: link " +
                    robot.model.bodies[static_cast<std::size_t>(t.body)].name + " pressed by " +
                    t.touching + " with " + std::to_string(t.normal_force) + " N at t " +
                    std::to_string(world.time()) + " s";
  }
}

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

/// Our robot, Mistral (assets/robots/mistral.yaml), loaded once.
inline const model::RobotDescription& mistral() {
  static const model::RobotDescription r =
      model::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  return r;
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

/// One closed-loop physics step from the state in `m`: the controller's update, its commands to
/// the simulator (position, velocity and feed-forward in PositionPd mode; the QP's torques alone
/// in Torque mode), then the simulator's step. Returns the command sent.
inline const wholebody::JointCommand& control_step(sim::World& world, wholebody::Controller& c,
                                                   const wholebody::MeasuredState& m) {
  const auto& cmd = c.update(m, world.time());
  if (world.mode() == sim::JointMode::Torque) {
    world.set_torques(cmd.tau);
  } else {
    world.set_position_targets(cmd.q_target, cmd.v_target);
    world.set_feedforward(cmd.tau);
  }
  world.step();
  return cmd;
}

/// Runs until the controller completes or fails, or `max_time` s of simulated time, with the
/// simulator's joints in `mode`. CL_DEBUG=1 prints the stances and the state every 0.1 s;
/// CL_DEBUG2=1 adds every 0.05 s the loaded surfaces' wrenches and CoPs and the joints above
/// 0.6 τ_max (any robot: what found JVRC-1's carried knees at their limit), CL_JOINTS=1 every
/// joint position.
inline RunResult run(const model::RobotDescription& robot, const scene::Scene& scene,
                     const wholebody::ControllerConfig& config, double max_time,
                     sim::JointMode mode = sim::JointMode::PositionPd) {
  sim::World world(robot, scene);
  world.set_mode(mode);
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
  while (world.time() < max_time) {
    measure(world, robot, m);
    control_step(world, c, m);
    const auto& s = c.snapshot();
    if (std::getenv("CL_DEBUG") != nullptr && (world.steps() < 5 || world.steps() % 100 == 0))
      std::printf(
          "t %.3f %s/%s stance %d->%d com %.3f %.3f %.3f plan %.3f %.3f %.3f base z %.3f %s\n",
          world.time(), wholebody::to_string(s.status), wholebody::to_string(s.phase),
          s.stance_index, s.target_stance, s.com_measured.x(), s.com_measured.y(),
          s.com_measured.z(), s.com_plan.x(), s.com_plan.y(), s.com_plan.z(), world.q()(2),
          s.failure.c_str());
    static const bool debug2 = std::getenv("CL_DEBUG2") != nullptr;
    if (debug2 && world.steps() % 50 == 0) {
      for (const auto& sc : world.contacts())
        if (sc.in_contact)
          std::printf("   %s f %.0f %.0f %.0f cop %.3f %.3f pts %d on %s\n", sc.name.c_str(),
                      sc.wrench(0), sc.wrench(1), sc.wrench(2), sc.cop.x(), sc.cop.y(), sc.points,
                      sc.touching.c_str());
      std::printf("   tau");
      for (int j = 0; j < robot.model.nj; ++j)
        if (std::abs(world.applied_torques()(j)) > 0.6 * robot.model.tau_max(j))
          std::printf(" %s %.0f/%.0f q %.2f", robot.model.bodies[j + 1].joint_name.c_str(),
                      world.applied_torques()(j), robot.model.tau_max(j),
                      world.q()(robot.model.bodies[j + 1].idx_q));
      std::printf("\n");
      static const bool joints = std::getenv("CL_JOINTS") != nullptr;
      if (joints) {
        std::printf("   q");
        for (std::size_t k = 1; k < robot.model.bodies.size(); ++k)
          std::printf(" %s %.2f", robot.model.bodies[k].joint_name.c_str(),
                      world.q()(robot.model.bodies[k].idx_q));
        std::printf("\n");
      }
    }
    r.min_base_height = std::min(r.min_base_height, world.q()(2));
    check_fall(world, robot, s, r);
    check_link_touches(world, robot, r);
    account_step(world, robot, s, r);
    if (s.status == wholebody::Status::Completed) {
      r.completed = true;
      break;
    }
    if (s.status == wholebody::Status::Failed || r.fell) {
      r.failed = true;
      r.failure = r.fell ? r.fall_reason : s.failure;
      break;
    }
  }
  r.sim_time = world.time();
  r.com_rms = com_rms(r);
  r.final_stance = c.snapshot().stance_index;
  return r;
}

}  // namespace corniche::closed_loop
