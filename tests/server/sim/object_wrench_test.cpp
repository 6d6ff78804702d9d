// Wrenches on the scene objects and the object part of the robot's surface wrenches, against
// statics: a box at rest is carried by whatever touches it with exactly m g (no moment about
// its centre), and a box resting on a foot shows up on that foot's surface, pushing down with
// m g, and on the box as a robot wrench.
#include <gtest/gtest.h>

#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

constexpr double kMass = 2.0;

double weight(const World& w) {
  return kMass * -w.scene().gravity.z();
}

TEST(SimObjectWrench, BoxesAtRestAreCarriedByTheTerrainWithTheirWeight) {
  World w(testing::mistral(), testing::scene_from(R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
  - {type: slope, name: slope, start: [4, -0.5, 0], length: 1.0, width: 1.0, angle_deg: 12, friction: 0.8}
objects:
  - {name: on_floor, size: [0.3, 0.3, 0.25], mass: 2, friction: 0.8, position: [2, 1, 0.175]}
  - {name: on_slope, size: [0.2, 0.2, 0.1], mass: 2, friction: 0.8, position: [4.5, -0.5, 0.25], rpy_deg: [0, -12, 0]}
)"));
  for (int k = 0; k < 2000; ++k) w.step();
  for (const ObjectState& o : w.objects()) {
    SCOPED_TRACE(o.name);
    EXPECT_LT(o.linear_velocity.norm(), 1e-3);  // at rest
    EXPECT_LT((o.environment_wrench.head<3>() - Eigen::Vector3d(0, 0, weight(w))).norm(),
              0.01 * weight(w));
    EXPECT_LT(o.environment_wrench.tail<3>().norm(), 0.01);  // N m: weight acts at the centre
    EXPECT_EQ(o.robot_wrench.norm(), 0.0);
  }
  for (const SurfaceContact& c : w.contacts()) {
    EXPECT_EQ(c.object, -1);
    EXPECT_EQ(c.object_wrench.norm(), 0.0);
  }
}

TEST(SimObjectWrench, ABoxOnAFootPushesThatFootDownWithItsWeight) {
  World w(testing::mistral(), testing::box_on_left_foot());
  for (int k = 0; k < 1000; ++k) w.step();
  const ObjectState& box = w.objects()[0];
  ASSERT_NEAR(box.pose.translation().z(), 0.08, 1e-3);  // on the foot's top (0.05)
  EXPECT_LT((box.robot_wrench.head<3>() - Eigen::Vector3d(0, 0, weight(w))).norm(),
            0.01 * weight(w));
  EXPECT_LT(box.robot_wrench.tail<3>().norm(), 0.01);
  EXPECT_LT(box.environment_wrench.norm(), 1e-9);

  const SurfaceContact& foot = w.contacts()[0];  // left_foot
  ASSERT_EQ(foot.name, "left_foot");
  EXPECT_EQ(foot.object, 0);
  EXPECT_EQ(foot.touching, "floor");  // the floor still carries most of it
  // the box's push on the sole frame, in world axes: its weight, downwards
  model::Data d(w.robot().model);
  model::forwardKinematics(w.robot().model, d, w.q());
  model::updateFramePlacements(w.robot().model, d);
  const Eigen::Matrix3d R_sole = d.X_world_frame[foot.frame].R;
  EXPECT_LT((R_sole * foot.object_wrench.head<3>() - Eigen::Vector3d(0, 0, -weight(w))).norm(),
            0.01 * weight(w));
  // the right sole carries no object
  EXPECT_EQ(w.contacts()[1].object_wrench.norm(), 0.0);
}

}  // namespace
}  // namespace corniche::sim
