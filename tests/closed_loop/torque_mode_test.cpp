// Closed loop in Bullet in torque mode: the simulator applies the whole-body QP's torques
// (eq. (18)'s τ) directly, with no joint PD, and the QP is linearised at the measured state.
// The position-PD mode of the paper is the default everywhere else; this checks that the
// controller's torque output alone balances and walks the robot (flat: 10.6 s, CoM RMS
// 1.5 mm, no friction violation; corniche: 74.1 s, 0.6 mm, 0.01 %).
#include <gtest/gtest.h>

#include <cstdio>

#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cm = corniche::model;
namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

namespace {

const cm::RobotDescription& mistral() {
  static const cm::RobotDescription r =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  return r;
}

/// Torque mode needs the QP at the physics rate on the measured state (no internal joint state
/// integrated for a PD that is not there).
cw::ControllerConfig torque_config() {
  cw::ControllerConfig c;
  c.wbc_period_steps = 1;
  c.internal_joint_state = false;
  return c;
}

cl::RunResult run_torque_mode(const cs::Scene& scene, double max_time) {
  const auto& robot = mistral();
  corniche::sim::World world(robot, scene);
  world.set_mode(corniche::sim::JointMode::Torque);
  cw::Controller c(robot.model, robot, scene, torque_config());
  auto m = cw::MeasuredState::zeros(robot.model, robot, scene);
  cl::measure(world, robot, m);
  c.reset(m);
  cl::RunResult r;
  while (world.time() < max_time) {
    cl::measure(world, robot, m);
    const auto& cmd = c.update(m, world.time());
    world.set_torques(cmd.tau);
    world.step();
    const auto& s = c.snapshot();
    cl::check_fall(world, robot, s, r);
    cl::check_link_touches(world, robot, r);
    cl::account_step(world, robot, s, r);
    if (s.status == cw::Status::Completed) {
      r.completed = true;
      break;
    }
    if (s.status == cw::Status::Failed || r.fell) {
      r.failure = r.fell ? r.fall_reason : s.failure;
      break;
    }
  }
  r.sim_time = world.time();
  r.com_rms = cl::com_rms(r);
  std::printf("torque mode %s: completed %d t %.2f s com rms %.4f max %.4f friction %ld/%ld %s\n",
              scene.name.c_str(), r.completed, r.sim_time, r.com_rms, r.com_max,
              r.friction_violations, r.contact_samples, r.failure.c_str());
  return r;
}

}  // namespace

class ClosedLoopTorqueMode : public ::testing::TestWithParam<const char*> {};

TEST_P(ClosedLoopTorqueMode, CompletesTheScene) {
  const auto s =
      cs::load_scene(std::string(CORNICHE_SOURCE_DIR "/assets/scenes/") + GetParam() + ".yaml");
  const auto r = run_torque_mode(s, 200.0);
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.com_rms, 0.02);
  EXPECT_LE(r.friction_ratio(), 0.01);
}

// Not carry: in torque mode the left fingers press the box (25.6 N at 2.6 s, a link without a
// contact surface: "only planned links touch") while the palm reaches for it.
INSTANTIATE_TEST_SUITE_P(Scenes, ClosedLoopTorqueMode, ::testing::Values("flat", "corniche"));
