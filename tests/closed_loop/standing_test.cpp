// Closed loop in Bullet: standing still, a support transition, one step, then the flat walk.
#include <gtest/gtest.h>

#include "control/scene/parse.hpp"
#include "tests/closed_loop/run_scene.hpp"

namespace cm = corniche::model;
namespace cs = corniche::scene;
namespace cw = corniche::wholebody;
namespace cl = corniche::closed_loop;

namespace {

using cl::mistral;

cs::Scene scene_from(const std::string& stances) {
  const std::string text =
      "name: test\n"
      "terrain:\n  - {type: plane, name: floor, friction: 0.8}\n"
      "robot:\n  description: " CORNICHE_SOURCE_DIR
      "/assets/robots/mistral.yaml\n  base: {position: [0, 0]}\n"
      "stances:\n" +
      stances;
  return cs::parse_scene(text, "test", CORNICHE_SOURCE_DIR "/assets/scenes");
}

const char* kFeet =
    "      - {robot: left_foot, surface: floor, position: [0.02, 0.09, 0], quaternion: [1, 0, 0, "
    "0]}\n"
    "      - {robot: right_foot, surface: floor, position: [0.02, -0.09, 0], quaternion: [1, 0, 0, "
    "0]}\n";

void expect_accepted(const cl::RunResult& r) {
  EXPECT_TRUE(r.completed) << r.failure;
  EXPECT_FALSE(r.fell);
  EXPECT_LE(r.com_rms, 0.02);
  EXPECT_LE(r.friction_ratio(), 0.01);
  std::printf("completed %d t %.2f s com rms %.4f max %.4f friction %ld/%ld\n", r.completed,
              r.sim_time, r.com_rms, r.com_max, r.friction_violations, r.contact_samples);
}

}  // namespace

TEST(ClosedLoop, StandsStill) {
  const auto s = scene_from(std::string("  - contacts:\n") + kFeet + "  - contacts:\n" + kFeet +
                            "    duration: 1.0\n");
  const auto r = cl::run(mistral(), s, cw::ControllerConfig{}, 4.0);
  expect_accepted(r);
  EXPECT_LT(r.com_max, 0.01);
}

TEST(ClosedLoop, SupportTransitionMovesTheCoM) {
  const auto s = scene_from(std::string("  - contacts:\n") + kFeet + "  - contacts:\n" + kFeet +
                            "    com: [0.04, 0.05, 0.70]\n    duration: 1.5\n");
  const auto r = cl::run(mistral(), s, cw::ControllerConfig{}, 5.0);
  expect_accepted(r);
}

TEST(ClosedLoop, TakesOneStep) {
  const std::string right_ahead =
      "      - {robot: right_foot, surface: floor, position: [0.17, -0.09, 0], quaternion: [1, 0, "
      "0, 0]}\n";
  const std::string left =
      "      - {robot: left_foot, surface: floor, position: [0.02, 0.09, 0], quaternion: [1, 0, 0, "
      "0]}\n";
  const auto s = scene_from(std::string("  - contacts:\n") + kFeet + "  - contacts:\n" + left +
                            "  - contacts:\n" + left + right_ahead);
  const auto r = cl::run(mistral(), s, cw::ControllerConfig{}, 8.0);
  expect_accepted(r);
  EXPECT_EQ(r.final_stance, 2);
}

TEST(ClosedLoop, FlatWalk) {
  const auto s = cs::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/flat.yaml");
  const auto r = cl::run(mistral(), s, cw::ControllerConfig{}, 60.0);
  expect_accepted(r);
}
