// Scene objects: a dropped box comes to rest on the floor, on a step and on a slope, where
// friction holds it (mu > tan(angle)); with too little friction it slides down the slope.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

// The robot stands far away; three boxes fall from 5 cm onto floor, step and slope.
std::string drop_scene(double box_friction) {
  const std::string mu = std::to_string(box_friction);
  return R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
  - {type: step, name: step, position: [3, 0], size: [0.6, 0.6], height: 0.1, friction: 0.8}
  - {type: slope, name: slope, start: [4, -0.5, 0], length: 1.0, width: 1.0, angle_deg: 12, friction: 0.8}
objects:
  - {name: on_floor, size: [0.3, 0.3, 0.25], mass: 2, friction: 0.8, position: [2, 1, 0.175]}
  - {name: on_step, size: [0.3, 0.3, 0.25], mass: 2, friction: 0.8, position: [3, 0, 0.275]}
  - {name: on_slope, size: [0.2, 0.2, 0.1], mass: 2, friction: )" +
         mu + R"(, position: [4.5, -0.5, 0.25], rpy_deg: [0, -12, 0]}
)";
}

TEST(SimObjects, DroppedBoxesComeToRestOnFloorStepAndSlope) {
  World w(testing::mistral(), testing::scene_from(drop_scene(0.8)));
  for (int k = 0; k < 3000; ++k) w.step();
  const auto& o = w.objects();
  ASSERT_EQ(o.size(), 3u);
  for (const ObjectState& s : o) {
    EXPECT_LT(s.linear_velocity.norm(), 1e-3) << s.name;
    EXPECT_LT(s.angular_velocity.norm(), 1e-2) << s.name;
  }
  // resting heights: half the box height above the surface (contact margins ~ mm)
  EXPECT_NEAR(o[0].pose.translation().z(), 0.125, 3e-3);
  EXPECT_NEAR(o[1].pose.translation().z(), 0.1 + 0.125, 3e-3);
  // on the slope: its centre 0.05 above the inclined surface, its bottom aligned with it
  const double a = 12.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d p = o[2].pose.translation();
  const Eigen::Vector3d n(-std::sin(a), 0.0, std::cos(a));
  EXPECT_NEAR(n.dot(p - Eigen::Vector3d(4.0, -0.5, 0.0)), 0.05, 3e-3);
  EXPECT_NEAR((o[2].pose.linear() * Eigen::Vector3d::UnitZ()).dot(n), 1.0, 1e-4);
  // friction held it: it has not slid down from where it landed
  const double along = (p.x() - 4.0) / std::cos(a);
  EXPECT_NEAR(along, 0.5 + 0.0, 0.03);
  const double before = along;
  for (int k = 0; k < 2000; ++k) w.step();
  EXPECT_NEAR((w.objects()[2].pose.translation().x() - 4.0) / std::cos(a), before, 1e-3);
}

TEST(SimObjects, LowFrictionBoxSlidesDownTheSlope) {
  // mu = 0.1 < tan(12 deg) = 0.21: it must slide, with acceleration g (sin a - mu cos a)
  World w(testing::mistral(), testing::scene_from(drop_scene(0.1)));
  for (int k = 0; k < 300; ++k) w.step();
  const double x0 = w.objects()[2].pose.translation().x();
  const Eigen::Vector3d v0 = w.objects()[2].linear_velocity;
  for (int k = 0; k < 200; ++k) w.step();
  const double a = 12.0 * std::numbers::pi / 180.0;
  const double expected = 9.81 * (std::sin(a) - 0.1 * std::cos(a));
  const Eigen::Vector3d v1 = w.objects()[2].linear_velocity;
  const Eigen::Vector3d down(-std::cos(a), 0.0, -std::sin(a));
  EXPECT_LT(w.objects()[2].pose.translation().x(), x0);
  EXPECT_NEAR((v1 - v0).dot(down) / 0.2, expected, 0.1 * expected);
}

}  // namespace
}  // namespace corniche::sim
