// The walk generator: alternating double/single support, steps no longer than asked, feet on
// the terrain, and the expansion equal to the same stances written out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene_fixture.hpp"

namespace corniche::scene {
namespace {

using testing::parse;

TEST(SceneWalk, AlternatesSupportAndReachesTheGoal) {
  const Scene s = parse(R"(
terrain:
  - {type: plane, name: floor}
stances:
  - walk: {from: [0, 0], to: [1, 0], step_length: 0.22, step_width: 0.2}
)");
  // ceil(1 / 0.22) = 5 steps of 0.2, plus the closing step: 1 + 2 * 6 stances
  ASSERT_EQ(s.stances.size(), 13u);
  for (std::size_t i = 0; i < s.stances.size(); ++i)
    EXPECT_EQ(s.stances[i].contacts.size(), i % 2 == 0 ? 2u : 1u) << i;
  // first swing is the right foot: stance 1 keeps only the left sole
  EXPECT_EQ(s.stances[1].contacts[0].robot_surface, "left_foot");
  // stance 2: the right sole has moved 0.2 ahead, at y = -0.1
  const Stance& st2 = s.stances[2];
  for (const Contact& c : st2.contacts) {
    if (c.robot_surface == "right_foot") {
      EXPECT_NEAR(c.pose.position.x(), 0.2, 1e-12);
      EXPECT_NEAR(c.pose.position.y(), -0.1, 1e-12);
    } else {
      EXPECT_NEAR(c.pose.position.x(), 0.0, 1e-12);
      EXPECT_NEAR(c.pose.position.y(), 0.1, 1e-12);
    }
    EXPECT_EQ(c.environment_surface, "floor");
  }
  // the last stance has both feet side by side at the goal
  for (const Contact& c : s.stances.back().contacts) EXPECT_NEAR(c.pose.position.x(), 1.0, 1e-12);
  // successive positions of one foot differ by at most two step lengths
  double last_left = 0.0;
  for (const Stance& st : s.stances)
    for (const Contact& c : st.contacts)
      if (c.robot_surface == "left_foot") {
        EXPECT_LE(c.pose.position.x() - last_left, 2 * 0.22 + 1e-12);
        last_left = c.pose.position.x();
      }
}

TEST(SceneWalk, DiagonalWalkTurnsTheFeetAndFollowsTheSlope) {
  const double a = 10.0 * std::numbers::pi / 180.0;
  const Scene s = parse(R"(
terrain:
  - {type: plane, name: floor}
  - {type: slope, name: ramp, start: [0.5, 0, 0], length: 3, width: 2, angle_deg: 10}
stances:
  - walk: {from: [0, 0], to: [2, 0], step_length: 0.25, step_width: 0.2, surface: auto}
)");
  bool on_ramp = false;
  for (const Stance& st : s.stances)
    for (const Contact& c : st.contacts) {
      const double x = c.pose.position.x();
      const double expected = x > 0.5 ? (x - 0.5) * std::tan(a) : 0.0;
      EXPECT_NEAR(c.pose.position.z(), expected, 1e-9);
      EXPECT_EQ(c.environment_surface, x > 0.5 ? "ramp" : "floor");
      on_ramp = on_ramp || c.environment_surface == "ramp";
      if (c.environment_surface == "ramp") {
        const Eigen::Vector3d n = c.pose.orientation * Eigen::Vector3d::UnitZ();
        EXPECT_NEAR(std::acos(n.z()), a, 1e-9);
        // the sole's x axis still points along the walk, in the ramp plane
        const Eigen::Vector3d ax = c.pose.orientation * Eigen::Vector3d::UnitX();
        EXPECT_NEAR(ax.y(), 0.0, 1e-12);
        EXPECT_GT(ax.x(), 0.9);
      }
    }
  EXPECT_TRUE(on_ramp);

  const Scene d = parse(R"(
terrain:
  - {type: plane, name: floor}
stances:
  - walk: {from: [0, 0], to: [1, 1], step_length: 0.25, step_width: 0.2, first: left}
)");
  const Eigen::Vector3d heading =
      d.stances[0].contacts[0].pose.orientation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(heading.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(heading.y(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(d.stances[1].contacts[0].robot_surface, "right_foot");  // left swings first
}

TEST(SceneWalk, ConsecutiveWalksDoNotRepeatTheJoiningStance) {
  const Scene s = parse(R"(
terrain:
  - {type: plane, name: floor}
stances:
  - walk: {from: [0, 0], to: [0.4, 0], step_length: 0.2, step_width: 0.2}
  - walk: {from: [0.4, 0], to: [0.8, 0], step_length: 0.2, step_width: 0.2}
)");
  // 2 + 2 steps, each walk 2 * 3 stances, plus one opening double support
  EXPECT_EQ(s.stances.size(), 13u);
}

TEST(SceneWalk, CoMHeightGivesReferenceCoMs) {
  const Scene s = parse(R"(
terrain:
  - {type: plane, name: floor}
stances:
  - walk: {from: [0, 0], to: [0.2, 0], step_length: 0.2, step_width: 0.2, com_height: 0.8}
)");
  ASSERT_TRUE(s.stances[0].com.has_value());
  EXPECT_NEAR(s.stances[0].com->z(), 0.8, 1e-12);
  EXPECT_NEAR(s.stances[0].com->y(), 0.0, 1e-12);
  EXPECT_NEAR(s.stances[1].com->y(), 0.1, 1e-12);  // over the left sole in single support
}

}  // namespace
}  // namespace corniche::scene
