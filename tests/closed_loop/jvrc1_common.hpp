// Shared by the JVRC-1 closed-loop tests. Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1,
// described by tests/control/model/data/jvrc1.yaml): the flat walk, the corniche and the carry,
// with scene variants fitted to its size (tests/closed_loop/data/jvrc1_*.yaml). Skipped with a
// message when the shared folder is absent. JVRC1_DEBUG=1 prints the state every 0.1 s.
//
// What JVRC-1 needed (each measured with JVRC1_DEBUG): the exact convex hull of its foot meshes
// in the simulator (the reduced hull touched the floor on one heel corner, CoP pinned there:
// fell at 3.3 s), the chest roll locked (swung to its limits at every step: fell at 7 s), 0.5 s
// transitions (eq. (17)'s 0.88 s single supports on 8 cm-wide soles: fell at 7 s) and the sole
// polygons fitted to the mesh soles (tests/control/model/data/jvrc1.yaml).
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "control/scene/parse.hpp"
#include "control/wholebody/config_file.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace corniche::closed_loop::jvrc1_test {

namespace cm = corniche::model;
namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

inline const char* kJvrcDir = CORNICHE_SHARED_DIR "/robots/jvrc1";

#define SKIP_WITHOUT_JVRC()               \
  if (!std::filesystem::exists(kJvrcDir)) \
  GTEST_SKIP() << "JVRC-1 not found at " << kJvrcDir << " (../shared absent)"

inline const cm::RobotDescription& jvrc1() {
  static const cm::RobotDescription r =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/tests/control/model/data/jvrc1.yaml");
  return r;
}

/// The settings the server uses for JVRC-1: defaults < the robot's `controller:` section <
/// the file JVRC1_CONTROLLER names (what the server's --controller does).
inline cw::ControllerConfig jvrc1_config() {
  cw::ControllerConfig c =
      cw::load_controller_section(CORNICHE_SOURCE_DIR "/tests/control/model/data/jvrc1.yaml",
                                  "controller", cw::ControllerConfig{})
          .value_or(cw::ControllerConfig{});
  if (const char* f = std::getenv("JVRC1_CONTROLLER")) c = cw::load_controller_config(f, c);
  return c;
}

/// The scene of tests/closed_loop/data/ (JVRC1_SCENE=file.yaml there runs another one instead).
inline cs::Scene jvrc1_scene(const char* name) {
  if (const char* e = std::getenv("JVRC1_SCENE")) name = e;
  return cs::load_scene(std::string(CORNICHE_SOURCE_DIR "/tests/closed_loop/data/") + name);
}

/// JVRC1_DEBUG: the loop of cl::run printing every 0.1 s the joints near their torque limit,
/// the surfaces' wrenches (what made the diagnosis of the flat walk), both wrists' positions and
/// every link the terrain presses on (World::link_touches; what showed the corniche's right hand
/// reaching across under the plank); JVRC1_JOINTS=1 adds every joint position.
inline void trace(const cs::Scene& scene, double max_time,
                  const cw::ControllerConfig& config = {}) {
  const auto& robot = jvrc1();
  corniche::sim::World world(robot, scene);
  cw::Controller c(robot.model, robot, scene, config);
  auto m = cw::MeasuredState::zeros(robot.model, robot, scene);
  cl::measure(world, robot, m);
  c.reset(m);
  // The planned swings (eq. 16): waypoint and target of every make transition.
  if (const auto* seq = c.snapshot().sequence)
    for (std::size_t k = 0; k < seq->transitions.size(); ++k)
      if (const auto& sw = seq->transitions[k].swing)
        std::printf("swing %zu->%zu [%.2f, %.2f] s waypoint %.3f %.3f %.3f target %.3f %.3f %.3f\n",
                    k, k + 1, sw->start_time(), sw->end_time(), sw->waypoint().x(),
                    sw->waypoint().y(), sw->waypoint().z(), sw->target().x(), sw->target().y(),
                    sw->target().z());
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(robot.model.nj);
  std::vector<corniche::sim::LinkTouch> touches;
  while (world.time() < max_time) {
    cl::measure(world, robot, m);
    cl::control_step(world, c, m);
    const auto& s = c.snapshot();
    peak = peak.cwiseMax(world.applied_torques().cwiseAbs());
    if (world.steps() % 100 == 0 || s.status != cw::Status::Running) {
      std::printf("t %.2f %s st %d->%d com %.3f %.3f %.3f plan %.3f %.3f %.3f base %.3f\n",
                  world.time(), cw::to_string(s.phase), s.stance_index, s.target_stance,
                  s.com_measured.x(), s.com_measured.y(), s.com_measured.z(), s.com_plan.x(),
                  s.com_plan.y(), s.com_plan.z(), world.q()(2));
      for (const auto& sc : world.contacts())
        if (sc.in_contact)
          std::printf("   %s fz %.0f cop %.3f %.3f pts %d on %s\n", sc.name.c_str(), sc.wrench(2),
                      sc.cop.x(), sc.cop.y(), sc.points, sc.touching.c_str());
      for (const char* b : {"L_WRIST_Y_S", "R_WRIST_Y_S"})
        for (std::size_t k = 0; k < robot.model.bodies.size(); ++k)
          if (robot.model.bodies[k].name == b) {
            const auto& p = world.body_poses()[k].translation();
            std::printf("   %s at %.3f %.3f %.3f\n", b, p.x(), p.y(), p.z());
          }
      if (std::getenv("JVRC1_JOINTS") != nullptr) {
        std::printf("   q");
        for (std::size_t k = 1; k < robot.model.bodies.size(); ++k)
          std::printf(" %s %.2f", robot.model.bodies[k].joint_name.c_str(),
                      world.q()(robot.model.bodies[k].idx_q));
        std::printf("\n");
      }
      world.link_touches(touches);
      for (const auto& lt : touches)
        if (lt.normal_force > 5.0) {
          const auto& p = world.body_poses()[static_cast<std::size_t>(lt.body)].translation();
          std::printf("   touch %s (surface %d) by %s %.0f N at body %.3f %.3f %.3f\n",
                      robot.model.bodies[static_cast<std::size_t>(lt.body)].name.c_str(),
                      lt.surface, lt.touching.c_str(), lt.normal_force, p.x(), p.y(), p.z());
        }
      for (int j = 0; j < robot.model.nj; ++j)
        if (peak[j] > 0.9 * robot.model.tau_max[j])
          std::printf("   peak %s %.0f / %.0f\n", robot.model.bodies[j + 1].name.c_str(), peak[j],
                      robot.model.tau_max[j]);
      peak.setZero();
      if (s.status != cw::Status::Running) {
        std::printf("%s %s\n", cw::to_string(s.status), s.failure.c_str());
        break;
      }
    }
  }
}

/// Runs a scene to its end, printing the figures.
inline cl::RunResult run_scene(const cs::Scene& s, double max_time,
                               const cw::ControllerConfig& config = jvrc1_config()) {
  if (std::getenv("JVRC1_DEBUG") != nullptr) trace(s, max_time, config);
  const auto r = cl::run(jvrc1(), s, config, max_time);
  std::printf("%s: completed %d t %.2f s com rms %.4f max %.4f friction %ld/%ld min base %.3f %s\n",
              s.name.c_str(), r.completed, r.sim_time, r.com_rms, r.com_max, r.friction_violations,
              r.contact_samples, r.min_base_height, r.failure.c_str());
  return r;
}

inline void expect_accepted(const cl::RunResult& r) {
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.com_rms, 0.02);
  EXPECT_LE(r.friction_ratio(), 0.01);
}

}  // namespace corniche::closed_loop::jvrc1_test
