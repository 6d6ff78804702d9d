// Closed loop in Bullet: the long flat walk (10 m in 0.25 m steps, the paper's long walk) with
// the default configuration. Until the posture weight was lowered it drifted sideways and fell
// at 3.6 s (the whole-body QP then reported infeasible joint dampers).
#include <gtest/gtest.h>

#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cm = corniche::model;
namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

TEST(ClosedLoop, FlatLongWalk) {
  const auto robot = cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  const auto s = cs::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/flat_long.yaml");
  const auto r = cl::run(robot, s, cw::ControllerConfig{}, 80.0);
  std::printf("completed %d t %.2f s com rms %.4f max %.4f friction %ld/%ld %s\n", r.completed,
              r.sim_time, r.com_rms, r.com_max, r.friction_violations, r.contact_samples,
              r.failure.c_str());
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.com_rms, 0.02);
  EXPECT_LE(r.friction_ratio(), 0.01);
}
