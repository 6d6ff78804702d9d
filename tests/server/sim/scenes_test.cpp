// Each shipped scene starts consistently: the robot's initial soles are where the first
// stance puts them, and it stands there under PD for a second without falling.
#include <gtest/gtest.h>

#include "control/model/kinematics.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

class SceneStart : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneStart, FirstStanceMatchesTheInitialRobotAndItStands) {
  const scene::Scene s =
      scene::load_scene(testing::source("assets/scenes/" + GetParam() + ".yaml"));
  const model::RobotDescription& r = testing::mistral();
  ASSERT_EQ(std::filesystem::canonical(s.robot.description_file),
            std::filesystem::canonical(r.yaml_path));
  const Eigen::VectorXd q0 = initial_configuration(r, s);
  model::Data data(r.model);
  model::forwardKinematics(r.model, data, q0);
  ASSERT_FALSE(s.stances.empty());
  int feet = 0;
  for (const scene::Contact& c : s.stances.front().contacts) {
    const model::ContactSurface* surf = r.contact(c.robot_surface);
    ASSERT_NE(surf, nullptr) << c.robot_surface;
    const model::SE3 X = model::framePlacement(r.model, data, surf->frame_id);
    EXPECT_NEAR((X.p - c.pose.position).norm(), 0.0, 0.01) << c.robot_surface;
    EXPECT_NEAR((X.R - c.pose.orientation.toRotationMatrix()).norm(), 0.0, 0.01);
    ++feet;
  }
  EXPECT_EQ(feet, 2);
  World w(r, s);
  for (int k = 0; k < 1000; ++k) w.step();
  EXPECT_NEAR(w.q()[2], q0[2], 0.01);
  int in_contact = 0;
  for (const SurfaceContact& c : w.contacts()) in_contact += c.in_contact;
  EXPECT_EQ(in_contact, 2);
}

INSTANTIATE_TEST_SUITE_P(Assets, SceneStart,
                         ::testing::Values("flat", "flat_long", "corniche", "carry"));

}  // namespace
}  // namespace corniche::sim
