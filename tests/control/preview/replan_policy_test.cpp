// The replan policy in the closed loop (Controller's replan, config.replan): Mistral stands in
// Bullet for 0.3 s, then one measurement at a replan is 5 cm and 0.3 m/s off sideways (a push,
// or a bad estimate). The new plan must start within config.replan of that measured state (not
// at the stale plan), the reported offset must be the displacement, and with the default bounds
// (0) the plan must start at the measured state itself. The measured CoM is computed here from
// the model (model::centerOfMass), independently of the controller.
#include <gtest/gtest.h>

#include "control/model/center_of_mass.hpp"
#include "control/preview/plan.hpp"
#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

namespace {

struct Replanned {
  Eigen::Vector3d measured_com, plan_com, offset;
  Eigen::Vector3d measured_velocity, plan_velocity;
};

// Stands 0.3 s, then gives the controller one displaced measurement at the 0.3 s replan.
Replanned push_at_replan(const cw::ControllerConfig& config) {
  const auto& robot = cl::mistral();
  const auto scene = corniche::scene::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/flat.yaml");
  corniche::sim::World world(robot, scene);
  cw::Controller c(robot.model, robot, scene, config);
  auto m = cw::MeasuredState::zeros(robot.model, robot, scene);
  cl::measure(world, robot, m);
  c.reset(m);
  const int replan_step = 3 * config.preview_period_steps;  // t = 0.3 s
  for (int k = 0; k < replan_step; ++k) {
    cl::measure(world, robot, m);
    cl::control_step(world, c, m);
  }
  cl::measure(world, robot, m);
  m.q(1) += 0.05;  // the floating base, hence every body and the CoM, 5 cm to the left
  m.v(1) += 0.3;   // base linear velocity (standing upright: the local y is the world's)
  const double t = world.time();
  c.update(m, t);
  EXPECT_EQ(c.snapshot().status, cw::Status::Running) << c.snapshot().failure;
  cm::Data d(robot.model);
  Replanned r;
  r.measured_com = cm::centerOfMass(robot.model, d, m.q, m.v);
  r.measured_velocity = d.com_vel;
  const corniche::preview::PlanPoint p = c.snapshot().plan->sample(t);
  r.plan_com = p.com;
  r.plan_velocity = p.com_velocity;
  r.offset = c.snapshot().replan_com_offset;
  return r;
}

}  // namespace

TEST(ReplanPolicy, APushedRobotIsReplannedWithinTheBoundsOfWhereItIs) {
  cw::ControllerConfig config;
  config.replan.com_horizontal = 0.002;
  config.replan.com_axis = 0.05;
  config.replan.velocity_horizontal = 0.02;
  config.replan.velocity_axis = 0.25;
  config.replan.angular_momentum = 2.0;
  const Replanned r = push_at_replan(config);
  // the offset the controller reports: the 5 cm push (the stance's own lag is < 2 mm)
  EXPECT_NEAR(r.offset.y(), 0.05, 0.002) << r.offset.transpose();
  EXPECT_LT(std::abs(r.offset.x()), 0.002);
  const Eigen::Vector3d e = r.plan_com - r.measured_com;
  EXPECT_LE(e.head<2>().norm(), 0.002 + 1e-9) << e.transpose();
  EXPECT_LE(std::abs(e.z()), 0.05 + 1e-9) << e.transpose();
  const Eigen::Vector3d ev = r.plan_velocity - r.measured_velocity;
  EXPECT_LE(ev.head<2>().norm(), 0.02 + 1e-9) << ev.transpose();
  // and the plan starts on the push's side: the bound, not the stale plan, sets the start
  EXPECT_GT(r.plan_com.y() - (r.measured_com.y() - 0.05), 0.045);
}

TEST(ReplanPolicy, DefaultBoundsReplanFromTheMeasuredState) {
  const Replanned r = push_at_replan(cw::ControllerConfig{});
  EXPECT_NEAR(r.offset.y(), 0.05, 0.002) << r.offset.transpose();
  EXPECT_LT((r.plan_com - r.measured_com).norm(), 1e-9)
      << (r.plan_com - r.measured_com).transpose();
  EXPECT_LT((r.plan_velocity - r.measured_velocity).norm(), 1e-9)
      << (r.plan_velocity - r.measured_velocity).transpose();
}
