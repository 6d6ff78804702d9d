// Closed loop in Bullet in torque mode: the simulator applies the whole-body QP's torques
// (eq. (18)'s τ) directly, with no joint PD, and the QP is linearised at the measured state.
// The position-PD mode of the paper is the default everywhere else; this checks that the
// controller's torque output alone balances and walks the robot (flat: 10.6 s, CoM RMS
// 1.5 mm, no friction violation; corniche: 74.1 s, 0.6 mm, 0.01 %).
#include <gtest/gtest.h>

#include <cstdio>

#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

namespace {

/// Torque mode needs the QP at the physics rate on the measured state (no internal joint state
/// integrated for a PD that is not there).
cw::ControllerConfig torque_config() {
  cw::ControllerConfig c;
  c.wbc_period_steps = 1;
  c.internal_joint_state = false;
  return c;
}

}  // namespace

class ClosedLoopTorqueMode : public ::testing::TestWithParam<const char*> {};

TEST_P(ClosedLoopTorqueMode, CompletesTheScene) {
  const auto s =
      cs::load_scene(std::string(CORNICHE_SOURCE_DIR "/assets/scenes/") + GetParam() + ".yaml");
  const auto r =
      cl::run(cl::mistral(), s, torque_config(), 200.0, corniche::sim::JointMode::Torque);
  std::printf("torque mode %s: completed %d t %.2f s com rms %.4f max %.4f friction %ld/%ld %s\n",
              s.name.c_str(), r.completed, r.sim_time, r.com_rms, r.com_max, r.friction_violations,
              r.contact_samples, r.failure.c_str());
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.com_rms, 0.02);
  EXPECT_LE(r.friction_ratio(), 0.01);
}

// Not carry: in torque mode the left fingers press the box (25.6 N at 2.6 s, a link without a
// contact surface: "only planned links touch") while the palm reaches for it.
INSTANTIATE_TEST_SUITE_P(Scenes, ClosedLoopTorqueMode, ::testing::Values("flat", "corniche"));
