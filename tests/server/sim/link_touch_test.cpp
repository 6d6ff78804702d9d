// World::link_touches against statics: a robot at rest is carried by whatever touches it with
// exactly its weight m g, a box resting on a foot presses it with the box's weight, and a
// forearm laid on a table takes the share of the weight the soles do not carry (cross-checked
// against the soles' surface wrenches, which measure_contacts computes on its own path).
#include <gtest/gtest.h>

#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

double g(const World& w) {
  return -w.scene().gravity.z();
}

double total_force(const std::vector<LinkTouch>& touches) {
  double f = 0.0;
  for (const LinkTouch& t : touches) f += t.normal_force;
  return f;
}

const LinkTouch* find(const std::vector<LinkTouch>& touches, int body, const std::string& what) {
  for (const LinkTouch& t : touches)
    if (t.body == body && t.touching == what) return &t;
  return nullptr;
}

// Steps until the robot is at rest (1.5 s), returning the largest |v| of the last step.
double settle(World& w) {
  for (int k = 0; k < 1500; ++k) w.step();
  return w.v().cwiseAbs().maxCoeff();
}

TEST(SimLinkTouches, StandingSolesTouchTheFloorWithTheRobotsWeight) {
  World w(testing::mistral(), testing::flat_floor());
  std::vector<LinkTouch> touches;
  w.link_touches(touches);
  EXPECT_TRUE(touches.empty());  // nothing solved before the first step
  ASSERT_LT(settle(w), 1e-2);
  w.link_touches(touches);
  const model::Model& m = w.robot().model;
  ASSERT_EQ(touches.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    const SurfaceContact& c = w.contacts()[s];
    const int body = m.frames[c.frame].body;
    const LinkTouch* t = find(touches, body, "floor");
    ASSERT_NE(t, nullptr) << c.name;
    EXPECT_EQ(t->surface, s);
    EXPECT_EQ(t->points, c.points);
    // the floor's normal is the sole's z to within the settling tilt
    EXPECT_NEAR(t->normal_force, c.wrench(2), 1e-3 * c.wrench(2)) << c.name;
  }
  const double mg = w.robot_mass() * g(w);
  EXPECT_NEAR(total_force(touches), mg, 5e-3 * mg);

  // the output vector is reused: same result, no stale entries
  touches.push_back({});
  w.link_touches(touches);
  EXPECT_EQ(touches.size(), 2u);
}

TEST(SimLinkTouches, ABoxOnAFootTouchesThatFootWithItsWeight) {
  World w(testing::mistral(), testing::box_on_left_foot());
  for (int k = 0; k < 1000; ++k) w.step();
  std::vector<LinkTouch> touches;
  w.link_touches(touches);
  const model::Model& m = w.robot().model;
  const int foot = m.bodyId("l_foot");
  const LinkTouch* on_box = find(touches, foot, "box");
  ASSERT_NE(on_box, nullptr);
  EXPECT_EQ(on_box->surface, 0);  // left_foot's surface is on that body: the caller decides
  const double box_weight = 2.0 * g(w);
  EXPECT_NEAR(on_box->normal_force, box_weight, 0.01 * box_weight);
  ASSERT_NE(find(touches, foot, "floor"), nullptr);
  // the floor carries robot and box
  const double floor = find(touches, foot, "floor")->normal_force +
                       find(touches, m.bodyId("r_foot"), "floor")->normal_force;
  const double total = (w.robot_mass() + 2.0) * g(w);
  EXPECT_NEAR(floor, total, 0.01 * total);
}

TEST(SimLinkTouches, AForearmOnATableCarriesWhatTheSolesDoNot) {
  // the left forearm horizontal, pointing forwards (elbow at -90 degrees)
  const std::string robot_section =
      "robot:\n  base: {position: [0, 0]}\n  joints: {l_shoulder_pitch: 0.0, l_elbow: -1.5708}\n";
  const scene::Scene probe = testing::scene_from(
      "terrain:\n  - {type: plane, name: floor, friction: 0.8}\n" + robot_section);
  const model::RobotDescription& r = testing::mistral();
  const model::Model& m = r.model;
  model::Data d(m);
  model::forwardKinematics(m, d, initial_configuration(r, probe));
  const int forearm = m.bodyId("l_forearm");
  const Eigen::Vector3d elbow = d.X_world_body[forearm].p;
  const Eigen::Vector3d along = d.X_world_body[forearm].R * Eigen::Vector3d(0, 0, -1);
  ASSERT_GT(along.x(), 0.99);  // horizontal, forwards
  // a narrow table under the forearm only (its 0.12 m, not the wrist or the hand), its top
  // 4 mm above the forearm's underside (radius 0.04) so that the arm rests on it
  const double top = elbow.z() - 0.04 + 0.004;
  char table[256];
  std::snprintf(table, sizeof table,
                "  - {type: box, name: table, position: [%.4f, %.4f, %.4f], size: [0.08, 0.1, "
                "%.4f], friction: 0.8}\n",
                elbow.x() + 0.06, elbow.y(), 0.5 * top, top);
  World w(r, testing::scene_from("terrain:\n  - {type: plane, name: floor, friction: 0.8}\n" +
                                 std::string(table) + robot_section));
  ASSERT_LT(settle(w), 1e-2);
  std::vector<LinkTouch> touches;
  w.link_touches(touches);
  const LinkTouch* arm = find(touches, forearm, "table");
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ(arm->surface, -1);
  EXPECT_GT(arm->normal_force, 5.0);  // N: the arm's PD pushes it onto the table
  ASSERT_EQ(touches.size(), 3u);      // two soles and the forearm, nothing else
  // statics: the floor under the soles and the table carry m g together; the soles' share
  // from their surface wrenches (measure_contacts), the table's from link_touches
  const double mg = w.robot_mass() * g(w);
  const double soles = w.contacts()[0].wrench(2) + w.contacts()[1].wrench(2);
  EXPECT_NEAR(soles + arm->normal_force, mg, 5e-3 * mg);
  EXPECT_NEAR(total_force(touches), mg, 5e-3 * mg);
}

}  // namespace
}  // namespace corniche::sim
