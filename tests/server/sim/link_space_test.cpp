// The link-space iterations (contact_solver.hpp, contact_iterations.cpp) against Bullet's own
// loop over the robot's du (WorldOptions::link_space_iterations = false): the same rows, order
// and projections, so after the same iterations the impulses agree up to rounding, on one step
// from the same state (1e-9 relative) and along whole runs (a foot tapping, a box on a foot,
// joints pushed through their limits). The runs use every iteration (residual 0): with Bullet's
// early stop, a residual that sits at the threshold can end one solve a few iterations before
// the other (seen: 16 against 30 at 0.17 s with a box on a foot), and the runs then part by
// ~1e-5 m/s, as any rounding change of the step would make them.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

WorldOptions options(bool link_space, double residual = 1e-10) {
  WorldOptions o;
  o.link_space_iterations = link_space;
  o.solver_residual = residual;
  return o;
}

double max_wrench_gap(const World& a, const World& b, double& scale) {
  double gap = 0.0;
  scale = 0.0;
  for (std::size_t c = 0; c < a.contacts().size(); ++c) {
    gap = std::max(gap, (a.contacts()[c].wrench - b.contacts()[c].wrench).cwiseAbs().maxCoeff());
    scale = std::max(scale, b.contacts()[c].wrench.cwiseAbs().maxCoeff());
  }
  return gap;
}

TEST(SimLinkSpace, OneStepGivesBulletsImpulses) {
  // standing on both soles (8 points): every iteration runs (residual 0), from the same state
  World a(testing::mistral(), testing::flat_floor(), options(true, 0.0));
  World b(testing::mistral(), testing::flat_floor(), options(false, 0.0));
  for (int k = 0; k < 3; ++k) {
    a.step();
    b.step();
    double scale = 0.0;
    const double gap = max_wrench_gap(a, b, scale);
    EXPECT_GT(scale, 10.0);
    EXPECT_LT(gap, 1e-9 * scale) << "step " << k;
    EXPECT_LT((a.v() - b.v()).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
    EXPECT_GT(a.last_step_stats().link_space, 0);
    EXPECT_EQ(b.last_step_stats().link_space, 0);
    EXPECT_EQ(a.last_step_stats().solver_iterations, b.last_step_stats().solver_iterations);
  }
}

TEST(SimLinkSpace, SameTrajectoryAsBulletsLoopWhileAFootTaps) {
  World a(testing::mistral(), testing::flat_floor(), options(true, 0.0));
  World b(testing::mistral(), testing::flat_floor(), options(false, 0.0));
  const testing::RunGap g = testing::run_both(a, b, 1200, true);  // three lift-offs and landings
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.v, 1e-7);
  EXPECT_LT(g.force, 1e-5);  // N or N m, of ~290 N per sole
  EXPECT_GT(a.last_step_stats().link_space, 0);
}

TEST(SimLinkSpace, SameTrajectoryWithABoxOnAFoot) {
  // rows between a robot link and a moving rigid body (the box's solver body on the other side)
  World a(testing::mistral(), testing::box_on_left_foot(), options(true, 0.0));
  World b(testing::mistral(), testing::box_on_left_foot(), options(false, 0.0));
  // 0.3 s: landing and rest (seen later, at 0.354 s: a jump of the gap from 2e-12 to 2e-6 m/s
  // in one step, both solves at the 30 iterations with 12 points, a discrete event of the
  // contact or the friction cone that the rounding tipped one way in one run)
  const testing::RunGap g = testing::run_both(a, b, 300, false);
  EXPECT_LT(g.q, 1e-9);
  EXPECT_LT(g.v, 1e-7);
  EXPECT_LT(g.force, 1e-5);
  EXPECT_LT(g.object, 1e-9);
  EXPECT_NEAR(a.objects()[0].pose.translation().z(), 0.08, 1e-3);  // on the foot (top 0.05)
}

TEST(SimLinkSpace, JointsPastTheirLimitsGetBulletsImpulses) {
  // joint-limit rows (one-entry blocks of C) together with the soles' rows, warm started: a
  // shoulder and an elbow start 0.05 rad past their bounds and are pushed back by 0.2 of the
  // violation per step, while the PD targets press them outwards. Compared while the
  // violation is clear of zero (later it converges to the bound itself, where whether a row
  // exists at all depends on the last bit of q, in either loop).
  const model::Model& m = testing::mistral().model;
  const int yaw = m.jointId("l_shoulder_yaw"), elbow = m.jointId("r_elbow");
  const std::string yaml =
      "robot:\n  joints: {l_shoulder_yaw: " + std::to_string(m.q_upper[yaw] + 0.05) +
      ", r_elbow: " + std::to_string(m.q_lower[elbow] - 0.05) +
      "}\nterrain:\n  - {type: plane, name: floor, friction: 0.8}\n";
  WorldOptions on = options(true, 0.0), off = options(false, 0.0);
  on.warm_start = off.warm_start = 1.0;
  World a(testing::mistral(), testing::scene_from(yaml), on);
  World b(testing::mistral(), testing::scene_from(yaml), off);
  Eigen::VectorXd q_ref = a.initial_q().tail(m.nj), v_ref = Eigen::VectorXd::Zero(m.nj);
  q_ref[yaw] += 0.3;
  q_ref[elbow] -= 0.3;
  a.set_position_targets(q_ref, v_ref);
  b.set_position_targets(q_ref, v_ref);
  for (int k = 0; k < 8; ++k) {
    a.step();
    b.step();
    double scale = 0.0;
    const double gap = max_wrench_gap(a, b, scale);
    EXPECT_LT(gap, 1e-9 * scale) << "step " << k;
    EXPECT_LT((a.v() - b.v()).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
    EXPECT_GE(a.last_step_stats().constraint_rows, 2) << "step " << k;
    EXPECT_EQ(a.last_step_stats().constraint_rows, b.last_step_stats().constraint_rows);
    EXPECT_GE(a.last_step_stats().link_space, 14);  // two soles and the limit joints
  }
  EXPECT_GT(a.q()[7 + yaw], m.q_upper[yaw] + 0.005);  // still past: the rows were active
  EXPECT_LT(a.q()[7 + yaw], m.q_upper[yaw] + 0.05);   // and pushed back
}

TEST(SimLinkSpace, RowsItDoesNotKnowRunBulletsLoop) {
  // Bullet's own joint-limit constraints: steps with such rows fall back to Bullet's loop
  WorldOptions on = options(true, 0.0), off = options(false, 0.0);
  on.limit_rows = off.limit_rows = false;
  World a(testing::mistral(), testing::flat_floor(), on);
  World b(testing::mistral(), testing::flat_floor(), off);
  const model::Model& m = testing::mistral().model;
  Eigen::VectorXd q_ref = a.initial_q().tail(m.nj);
  q_ref[m.jointId("r_elbow")] = m.q_lower[m.jointId("r_elbow")] - 0.3;
  const testing::RunGap g = testing::run_both(a, b, 600, false, &q_ref);
  EXPECT_GT(a.last_step_stats().constraint_rows, 0);
  EXPECT_EQ(a.last_step_stats().link_space, 0);
  EXPECT_LT(g.q, 1e-9);  // the steps before the elbow reached its bound ran in link space
  EXPECT_LT(g.v, 1e-7);
}

}  // namespace
}  // namespace corniche::sim
