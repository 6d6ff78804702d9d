// The collision dampers in closed loop, measured in the Bullet simulation (self-collision on):
// Mistral stands on both feet and its posture task is given a left-arm posture that puts the
// hand 4 cm deep into the chest. Without the dampers the hand reaches the chest (Bullet stops it
// on contact); with them it stops outside the safety distance while the robot keeps standing.
// The distance is measured on the simulator's body poses by a feature-by-feature box-box
// distance written here (not the controller's GJK).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control/model/center_of_mass.hpp"
#include "control/scene/parse.hpp"
#include "control/wholebody/wholebody_controller.hpp"
#include "server/sim/world.hpp"
#include "tests/control/wholebody/box_distance_reference.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

// The collision box of `link` in the world, from the simulator's body poses.
struct WorldBox {
  int body = -1;
  Isometry3d X_body = Isometry3d::Identity();
  Vector3d half = Vector3d::Zero();
};
WorldBox collision_box(const cm::Model& m, const std::string& link) {
  for (const auto& b : m.bodies)
    for (const auto& g : b.collisions)
      if (g.link == link && g.type == cm::Geometry::Type::Box) {
        WorldBox w;
        w.body = g.body;
        w.X_body.linear() = g.X_body_geometry.R;
        w.X_body.translation() = g.X_body_geometry.p;
        w.half = 0.5 * g.size;
        return w;
      }
  return {};
}

struct Outcome {
  double min_distance = 1.0;  // hand-chest over the run, m (simulator poses)
  double final_distance = 1.0;
  double min_base_z = 10.0;
  int qp_failures = 0;
  long damper_active_steps = 0;  // steps with the hand-chest row in the QP
};

Outcome run(bool dampers, double seconds) {
  const cm::RobotDescription robot =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  const cm::Model& m = robot.model;
  const auto scene = corniche::scene::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/flat.yaml");
  corniche::sim::WorldOptions wo;
  wo.self_collision = true;
  corniche::sim::World world(robot, scene, wo);
  cw::ControllerConfig config;
  cw::WholeBodyController wbc(m, robot, config);
  wbc.set_collision_environment(scene, scene.stances);
  wbc.collision().set_enabled(dampers);

  cw::WholeBodyReference ref;
  cm::Data d(m);
  ref.com = cm::centerOfMass(m, d, world.q());
  ref.posture = world.q();
  // Shoulder yawed inwards, pitched forward, elbow bent: the hand 4 cm inside the chest box.
  ref.posture(7 + m.jointId("l_shoulder_pitch")) = -0.8;
  ref.posture(7 + m.jointId("l_shoulder_yaw")) = -1.5;
  ref.posture(7 + m.jointId("l_elbow")) = -2.2;
  ref.momentum_task = false;
  ref.n_contacts = 2;
  for (int i = 0; i < 2; ++i) {
    ref.contacts[static_cast<std::size_t>(i)].surface = i;
    ref.contacts[static_cast<std::size_t>(i)].friction = 0.8;
  }
  const WorldBox hand = collision_box(m, "l_hand"), chest = collision_box(m, "chest");
  EXPECT_GE(hand.body, 0);
  EXPECT_GE(chest.body, 0);

  const double dt = config.physics_dt;
  Eigen::VectorXd q_int = world.q().tail(m.nj), v_int = Eigen::VectorXd::Zero(m.nj);
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(m.nj), q(m.nq), v(m.nv);
  Outcome o;
  const int steps = static_cast<int>(seconds / dt);
  for (int k = 0; k < steps; ++k) {
    q = world.q();
    v = world.v();
    q.tail(m.nj) = q_int;  // measured base, internally integrated joints (as the Controller)
    v.tail(m.nj) = v_int;
    if (wbc.step(q, v, ref, dt).status == corniche::qp::Status::Optimal)
      qdd = wbc.qdd().tail(m.nj);
    else
      ++o.qp_failures, qdd.setZero();
    for (int r = 0; r < wbc.collision().rows(); ++r)
      if (wbc.collision().pair_name(wbc.collision().row_pair(r)) == "l_hand-chest")
        ++o.damper_active_steps;
    v_int += dt * qdd;
    q_int += dt * v_int;
    q_int = q_int.cwiseMax(m.q_lower).cwiseMin(m.q_upper);
    world.set_position_targets(q_int, v_int);
    world.set_feedforward(wbc.tau());
    world.step();
    const auto& poses = world.body_poses();
    const double dist = corniche::test::box_box_by_features(
        poses[static_cast<std::size_t>(hand.body)] * hand.X_body, hand.half,
        poses[static_cast<std::size_t>(chest.body)] * chest.X_body, chest.half);
    o.min_distance = std::min(o.min_distance, dist);
    o.final_distance = dist;
    o.min_base_z = std::min(o.min_base_z, world.q()(2));
  }
  std::printf(
      "dampers %s: hand-chest min %.4f final %.4f m, base z min %.3f, QP failures %d, "
      "hand-chest row in %ld of %d steps\n",
      dampers ? "on" : "off", o.min_distance, o.final_distance, o.min_base_z, o.qp_failures,
      o.damper_active_steps, steps);
  return o;
}

}  // namespace

TEST(CollisionClosedLoop, DampersKeepTheHandOffTheChestInBullet) {
  const cw::DamperSettings s;
  const Outcome off = run(false, 2.0);
  // Without dampers the commanded posture drives the hand onto the chest.
  EXPECT_LT(off.min_distance, 0.002);
  const Outcome on = run(true, 2.0);
  // With them the hand stops short: inside the interval (the dampers acted), outside most of
  // the safety distance, and the robot stands throughout with every QP solved.
  EXPECT_LT(on.min_distance, s.collision_interval);
  EXPECT_GT(on.min_distance, 0.5 * s.collision_safety);
  EXPECT_NEAR(on.final_distance, s.collision_safety, 0.003);
  EXPECT_GT(on.damper_active_steps, 100);
  EXPECT_EQ(on.qp_failures, 0);
  EXPECT_GT(on.min_base_z, 0.6);
}
