// Shared by the JVRC-1 closed-loop tests. Closed loop in Bullet on JVRC-1 (../shared/robots/jvrc1,
// described by tests/control/model/data/jvrc1.yaml): the flat walk, the corniche and the carry,
// with scene variants fitted to its size (tests/closed_loop/data/jvrc1_*.yaml). Skipped with a
// message when the shared folder is absent. JVRC1_DEBUG=1 prints the state every 0.1 s, JVRC1_COP=1
// the CoP breakdown per surface (cop_breakdown), JVRC1_ROBOT=file.yaml loads a description variant.
//
// What JVRC-1 needed (each measured with JVRC1_DEBUG): the exact convex hull of its foot meshes
// in the simulator (the reduced hull touched the floor on one heel corner, CoP pinned there:
// fell at 3.3 s), the chest roll locked (swung to its limits at every step: fell at 7 s), 0.5 s
// transitions (eq. (17)'s 0.88 s single supports on 8 cm-wide soles: fell at 7 s) and the sole
// polygons fitted to the mesh soles (tests/control/model/data/jvrc1.yaml).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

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

/// tests/control/model/data/jvrc1.yaml, or the variant JVRC1_ROBOT names.
inline const char* jvrc1_path() {
  const char* f = std::getenv("JVRC1_ROBOT");
  return f != nullptr ? f : CORNICHE_SOURCE_DIR "/tests/control/model/data/jvrc1.yaml";
}

/// The robot description of jvrc1_path(), loaded once.
inline const cm::RobotDescription& jvrc1() {
  static const cm::RobotDescription r = cm::loadRobotDescription(jvrc1_path());
  return r;
}

/// The settings the server uses for JVRC-1: defaults < the robot's `controller:` section <
/// the file JVRC1_CONTROLLER names (what the server's --controller does).
inline cw::ControllerConfig jvrc1_config() {
  cw::ControllerConfig c =
      cw::load_controller_section(jvrc1_path(), "controller", cw::ControllerConfig{})
          .value_or(cw::ControllerConfig{});
  if (const char* f = std::getenv("JVRC1_CONTROLLER")) c = cw::load_controller_config(f, c);
  return c;
}

/// The scene of tests/closed_loop/data/ (JVRC1_SCENE=file.yaml there runs another one instead).
inline cs::Scene jvrc1_scene(const char* name) {
  if (const char* e = std::getenv("JVRC1_SCENE")) name = e;
  return cs::load_scene(std::string(CORNICHE_SOURCE_DIR "/tests/closed_loop/data/") + name);
}

/// The closed loop's parts for the diagnoses below: the simulator, the controller reset on its
/// first measurement, and the measured state.
struct Rig {
  Rig(const cm::RobotDescription& robot, const cs::Scene& scene, const cw::ControllerConfig& config)
      : world(robot, scene),
        c(robot.model, robot, scene, config),
        m(cw::MeasuredState::zeros(robot.model, robot, scene)) {
    cl::measure(world, robot, m);
    c.reset(m);
  }
  corniche::sim::World world;
  cw::Controller c;
  cw::MeasuredState m;
};

/// JVRC1_DEBUG: the loop of cl::run printing every 0.1 s the joints near their torque limit,
/// the surfaces' wrenches (what made the diagnosis of the flat walk), both wrists' positions and
/// every link the terrain presses on (World::link_touches; what showed the corniche's right hand
/// reaching across under the plank); JVRC1_JOINTS=1 adds every joint position.
inline void trace(const cs::Scene& scene, double max_time,
                  const cw::ControllerConfig& config = {}) {
  const auto& robot = jvrc1();
  Rig rig(robot, scene, config);
  auto& [world, c, m] = rig;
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

/// Outward distance of `p` from the convex CCW polygon `v` (2 x n), m: > 0 outside (the largest
/// edge excess), <= 0 inside.
inline double outside_distance(const Eigen::Vector2d& p, const Eigen::Matrix2Xd& v) {
  double d = -1e9;
  for (int k = 0; k < v.cols(); ++k) {
    const Eigen::Vector2d e = (v.col((k + 1) % v.cols()) - v.col(k)).normalized();
    const Eigen::Vector2d r = p - v.col(k);
    d = std::max(d, e.y() * r.x() - e.x() * r.y());  // right of the CCW edge: outside
  }
  return d;
}

/// JVRC1_COP: the run of cl::run with, per robot surface, the loaded samples (>= 20 N), those
/// outside the friction pyramid and those whose measured CoP lies outside the described polygon
/// (by > 0, > 1 cm: the acceptance slack), with the distribution of that distance. run_scene
/// then returns no figures (the test fails): a diagnosis, not a run.
inline void cop_breakdown(const cs::Scene& scene, double max_time,
                          const cw::ControllerConfig& config) {
  const auto& robot = jvrc1();
  Rig rig(robot, scene, config);
  auto& [world, c, m] = rig;
  const std::size_t ns = robot.contacts.size();
  std::vector<long> samples(ns, 0), cone(ns, 0), out0(ns, 0), out1cm(ns, 0);
  std::vector<std::vector<double>> dist(ns);
  std::map<std::string, long> out_by_phase;  // the soles' CoP-outside samples per phase
  while (world.time() < max_time) {
    cl::measure(world, robot, m);
    cl::control_step(world, c, m);
    const auto& cts = world.contacts();
    for (std::size_t i = 0; i < ns && i < cts.size(); ++i) {
      const auto& w = cts[i].wrench;
      if (!cts[i].in_contact || w(2) < 20.0) continue;
      const auto& surf = robot.contacts[i];
      Eigen::Matrix2Xd v(2, surf.vertices.size());
      for (std::size_t k = 0; k < surf.vertices.size(); ++k) v.col(k) = surf.vertices[k].head<2>();
      ++samples[i];
      if (std::hypot(w(0), w(1)) > surf.friction * w(2) * 1.001) {
        ++cone[i];
        if (cone[i] <= 10 || cone[i] % 500 == 0) {
          // The surface frame's normal against the world's z (the plank's and floors' normal).
          const auto& fr = robot.model.frames[static_cast<std::size_t>(surf.frame_id)];
          const Eigen::Matrix3d R =
              world.body_poses()[static_cast<std::size_t>(fr.body)].linear() * fr.X_body_frame.R;
          std::printf("cone t %.3f %s fz %.0f ft %.0f %.0f ratio %.2f tilt %.1f deg pts %d\n",
                      world.time(), surf.name.c_str(), w(2), w(0), w(1),
                      std::hypot(w(0), w(1)) / w(2), std::acos(std::min(1.0, R(2, 2))) * 57.2958,
                      cts[i].points);
        }
      }
      const double d = outside_distance(Eigen::Vector2d(-w(4) / w(2), w(3) / w(2)), v);
      dist[i].push_back(d);
      if (d > 0.0) {
        ++out0[i];
        if (surf.name.find("foot") != std::string::npos)
          ++out_by_phase[cw::to_string(c.snapshot().phase)];
      }
      if (d > 0.0101) {
        ++out1cm[i];
        if (out1cm[i] <= 20 || out1cm[i] % 200 == 0)
          std::printf("cop t %.3f %s cop %.4f %.4f out %.4f fz %.0f\n", world.time(),
                      surf.name.c_str(), -w(4) / w(2), w(3) / w(2), d, w(2));
      }
    }
    if (c.snapshot().status == cw::Status::Completed || c.snapshot().status == cw::Status::Failed)
      break;
  }
  std::printf("cop breakdown until t %.2f (%s)\n", world.time(),
              cw::to_string(c.snapshot().status));
  for (const auto& [phase, n] : out_by_phase)
    std::printf("  cop outside in %s: %ld\n", phase.c_str(), n);
  for (std::size_t i = 0; i < ns; ++i) {
    auto& d = dist[i];
    std::sort(d.begin(), d.end());
    auto q = [&](double f) { return d.empty() ? 0.0 : d[std::size_t(f * double(d.size() - 1))]; };
    std::printf(
        "  %s samples %ld cone %ld cop_out>0 %ld cop_out>1cm %ld  dist p50 %.4f p90 %.4f "
        "p99 %.4f max %.4f\n",
        robot.contacts[i].name.c_str(), samples[i], cone[i], out0[i], out1cm[i], q(0.5), q(0.9),
        q(0.99), q(1.0));
  }
}

/// Runs a scene to its end, printing the figures.
inline cl::RunResult run_scene(const cs::Scene& s, double max_time,
                               const cw::ControllerConfig& config = jvrc1_config()) {
  if (std::getenv("JVRC1_DEBUG") != nullptr) trace(s, max_time, config);
  if (std::getenv("JVRC1_COP") != nullptr) {  // a diagnosis only: no acceptance figures
    cop_breakdown(s, max_time, config);
    return cl::RunResult{};
  }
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
