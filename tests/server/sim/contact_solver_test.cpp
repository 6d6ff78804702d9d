// The step's shortcuts against stock Bullet: the shared-basis contact rows
// (contact_solver.hpp) against btMultiBodyConstraintSolver give the same trajectory and the
// same measured contact wrenches up to rounding, with the robot on the floor, a foot lifting
// and landing, and a dynamic box resting on a foot (multibody against a moving rigid body);
// skipping far plane pairs (near_phase.hpp) and the links' prediction (world.cpp) changes no
// bit; the one-solve joint-limit rows
// (joint_limits.hpp) hold a joint pushed through its bound as Bullet's limit constraints do.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

TEST(SimContactSolver, SameTrajectoryAsBulletsSolverWhileAFootTaps) {
  WorldOptions shared, stock;
  stock.shared_contact_basis = false;
  stock.skip_far_plane_pairs = false;
  stock.limit_rows = false;
  World a(testing::mistral(), testing::flat_floor(), shared);
  World b(testing::mistral(), testing::flat_floor(), stock);
  const testing::RunGap g = testing::run_both(a, b, 1200, true);  // three lift-offs and landings
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.v, 1e-7);
  EXPECT_LT(g.force, 1e-5);  // N or N m, of ~290 N per sole
  // the feet did leave and touch the floor
  EXPECT_TRUE(a.contacts()[0].in_contact || a.contacts()[1].in_contact);
}

TEST(SimContactSolver, SameTrajectoryWithABoxOnAFoot) {
  // a 2 kg box dropped on the left toe comes to rest there: contacts between a robot link and
  // a moving body (standing still: with the leg tapping, the box's stick-slip on the moving
  // foot amplifies rounding differences to 1e-7 m in 0.8 s, in either solver)
  const scene::Scene s = testing::scene_from(R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
objects:
  - {name: box, size: [0.06, 0.06, 0.06], mass: 2, position: [0.09, 0.11, 0.09], friction: 0.6}
)");
  WorldOptions shared, stock;
  stock.shared_contact_basis = false;
  stock.skip_far_plane_pairs = false;
  stock.limit_rows = false;
  World a(testing::mistral(), s, shared);
  World b(testing::mistral(), s, stock);
  const testing::RunGap g = testing::run_both(a, b, 800, false);
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.v, 1e-7);
  EXPECT_LT(g.force, 1e-5);
  EXPECT_LT(g.object, 1e-9);
  EXPECT_NEAR(a.objects()[0].pose.translation().z(), 0.08, 1e-3);  // on the foot (top 0.05)
}

TEST(SimContactSolver, LimitRowsHoldAJointAsBulletsLimitConstraints) {
  // the standing robot's PD targets push a shoulder past its upper bound and an elbow past
  // its lower one
  WorldOptions rows, stock;
  stock.limit_rows = false;
  rows.warm_start = stock.warm_start = 0.0;  // Bullet's per-joint constraints lose theirs
  World a(testing::mistral(), testing::flat_floor(), rows);
  World b(testing::mistral(), testing::flat_floor(), stock);
  const model::Model& m = testing::mistral().model;
  const int yaw = m.jointId("l_shoulder_yaw"), elbow = m.jointId("r_elbow");
  Eigen::VectorXd q_ref = a.initial_q().tail(m.nj), v_ref = Eigen::VectorXd::Zero(m.nj);
  q_ref[yaw] = m.q_upper[yaw] + 0.3;
  q_ref[elbow] = m.q_lower[elbow] - 0.3;
  a.set_position_targets(q_ref, v_ref);
  b.set_position_targets(q_ref, v_ref);
  double gap = 0.0, worst = 0.0;
  for (int k = 0; k < 1500; ++k) {
    a.step();
    b.step();
    gap = std::max(gap, (a.q() - b.q()).cwiseAbs().maxCoeff());
    worst = std::max(worst, a.q()[7 + yaw] - m.q_upper[yaw]);
  }
  EXPECT_LT(gap, 1e-6);  // rad: the same rows, solved in another order
  EXPECT_NEAR(a.q()[7 + yaw], m.q_upper[yaw], 0.02);
  EXPECT_LT(worst, 0.02);
  EXPECT_NEAR(a.q()[7 + elbow], m.q_lower[elbow], 0.02);
  EXPECT_GT(a.last_step_stats().constraint_rows, 0);
}

TEST(SimContactSolver, WarmStartConvergesToTheColdStartSolution) {
  // the solve runs to the same residual from last step's impulses or from zero
  // (seen: 6.6e-6 rad, and 1.3 N at a landing: four coplanar points share a sole's load in
  // many ways that give the same motion, and the iterations stop in different ones)
  WorldOptions warm, cold;
  warm.warm_start = 1.0;
  World a(testing::mistral(), testing::flat_floor(), warm);
  World b(testing::mistral(), testing::flat_floor(), cold);
  const testing::RunGap g = testing::run_both(a, b, 1200, true);
  EXPECT_LT(g.q, 1e-4);     // rad or m, over three lift-offs and landings
  EXPECT_LT(g.force, 5.0);  // N, of ~290 N per sole
}

// Steps the scene of the exact shortcuts with the options `shortcut` and `reference` and
// expects bit-identical runs: a foot leaving and landing on the plane, a box falling onto it
// from 0.3 m and one coming to rest on the left toe.
void expect_no_bit_changed(const WorldOptions& shortcut, const WorldOptions& reference) {
  const scene::Scene s = testing::scene_from(R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
objects:
  - {name: box, size: [0.1, 0.1, 0.1], mass: 2, position: [0.5, 0.3, 0.35], rpy: [0.3, 0.2, 0.1]}
  - {name: toe_box, size: [0.06, 0.06, 0.06], mass: 2, position: [0.09, 0.11, 0.09]}
)");
  World a(testing::mistral(), s, shortcut);
  World b(testing::mistral(), s, reference);
  const testing::RunGap g = testing::run_both(a, b, 1200, true);
  EXPECT_EQ(g.q, 0.0);
  EXPECT_EQ(g.v, 0.0);
  EXPECT_EQ(g.force, 0.0);
  EXPECT_EQ(g.object, 0.0);
  EXPECT_NEAR(a.objects()[0].pose.translation().z(), 0.05, 1e-3);  // landed and rests
}

TEST(SimContactSolver, SkippingFarPlanePairsChangesNoBit) {
  WorldOptions all;
  all.skip_far_plane_pairs = false;
  expect_no_bit_changed(WorldOptions{}, all);
}

TEST(SimContactSolver, SkippingTheLinksPredictionChangesNoBit) {
  // the links' interpolation transforms are read by no collision step of these scenes
  WorldOptions all;
  all.skip_link_prediction = false;
  expect_no_bit_changed(WorldOptions{}, all);
}

}  // namespace
}  // namespace corniche::sim
