// Scene parsing: values land where the format says, and every kind of bad input is rejected
// with a message naming the file, the key path and the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "control/scene/geometry.hpp"
#include "scene_fixture.hpp"

namespace corniche::scene {
namespace {

using testing::parse;

constexpr const char* kTerrain = R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
  - {type: box, name: table, position: [1, 0, 0.4], size: [0.4, 0.6, 0.8], rpy_deg: [0, 0, 90]}
  - {type: step, name: step, position: [2, 0], size: [0.4, 1.0], height: 0.1}
  - {type: slope, name: ramp, start: [3, 0, 0.1], length: 1.0, width: 1.0, angle_deg: 12}
objects:
  - {name: box, size: [0.3, 0.3, 0.3], mass: 2, friction: 0.6, position: [1, 0, 0.95]}
)";

TEST(SceneParse, TerrainObjectsAndRobotAsWritten) {
  const Scene s = parse(kTerrain,
                        "  base: {position: [0.1, 0.2], rpy: [0, 0, 0.5]}\n"
                        "  joints: {L_KNEE: 0.7}\n");
  ASSERT_EQ(s.terrain.size(), 4u);
  EXPECT_EQ(s.terrain[0].kind, TerrainKind::Plane);
  EXPECT_DOUBLE_EQ(s.terrain[0].friction, 0.8);
  EXPECT_DOUBLE_EQ(s.terrain[1].friction, 1.0);  // default
  // rpy_deg yaw 90 maps local x to world y
  EXPECT_NEAR(
      (s.terrain[1].pose.orientation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
      0.0, 1e-12);
  // a step is a box from z = 0 to its height
  EXPECT_NEAR(s.terrain[2].pose.position.z(), 0.05, 1e-12);
  EXPECT_NEAR(s.terrain[2].size.z(), 0.1, 1e-12);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(s.objects[0].mass, 2.0);
  EXPECT_TRUE(s.objects[0].pickable);
  EXPECT_TRUE(s.robot.base_height_from_ground);
  EXPECT_DOUBLE_EQ(s.robot.base.position.y(), 0.2);
  ASSERT_EQ(s.robot.joints.size(), 1u);
  EXPECT_EQ(s.robot.joints[0].joint, "L_KNEE");
  EXPECT_EQ(s.name, "test");
  EXPECT_TRUE(s.has_surface("box"));
  EXPECT_FALSE(s.has_surface("nothing"));
}

TEST(SceneParse, SlopeTopSurfaceRisesAtItsAngle) {
  const Scene s = parse(kTerrain);
  const Terrain& ramp = *s.find_terrain("ramp");
  const double a = 12.0 * std::numbers::pi / 180.0;
  // top surface passes through start and rises tan(a) per metre of run
  const auto p0 = top_surface_pose(ramp, 3.0 + 1e-9, 0.0, 0.0);
  const auto p1 = top_surface_pose(ramp, 3.5, 0.2, 0.0);
  ASSERT_TRUE(p0 && p1);
  EXPECT_NEAR(p0->position.z(), 0.1, 1e-9);
  EXPECT_NEAR(p1->position.z(), 0.1 + 0.5 * std::tan(a), 1e-12);
  // the normal is tilted back by the slope angle
  const Eigen::Vector3d n = p1->orientation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(n.x(), -std::sin(a), 1e-12);
  EXPECT_NEAR(n.z(), std::cos(a), 1e-12);
  // beyond the far end (run = L cos a) there is no top face
  EXPECT_FALSE(top_surface_pose(ramp, 3.0 + std::cos(a) + 1e-3, 0.0, 0.0));
  // the highest ground at x = 2 is the step top
  EXPECT_NEAR(ground_pose(s, 2.0, 0.0, 0.0)->position.z(), 0.1, 1e-12);
  EXPECT_NEAR(ground_pose(s, 5.0, 0.0, 0.0)->position.z(), 0.0, 1e-12);
}

TEST(SceneParse, SignedDistanceOfBoxes) {
  const Scene s = parse(kTerrain);
  const Object& box = s.objects[0];
  EXPECT_NEAR(signed_distance(box, Eigen::Vector3d(1.0, 0.0, 0.95)), -0.15, 1e-12);
  EXPECT_NEAR(signed_distance(box, Eigen::Vector3d(1.0, 0.35, 0.95)), 0.2, 1e-12);
  EXPECT_NEAR(signed_distance(*s.find_terrain("floor"), Eigen::Vector3d(5, 5, 0.3)), 0.3, 1e-12);
}

TEST(SceneParse, StanceContactsWithQuaternionAndOverrides) {
  const Scene s = parse(std::string(kTerrain) + R"(
stances:
  - contacts:
      - {robot: left_sole, surface: floor, position: [0, 0.1, 0], quaternion: [1, 0, 0, 0]}
      - {robot: right_sole, surface: floor, position: [0, -0.1, 0], friction: 0.5}
    com: [0, 0, 0.8]
    duration: 1.5
    label: start
  - contacts:
      - {robot: left_palm, surface: box, position: [1, 0.15, 0.95], rpy_deg: [90, 0, 0]}
)");
  ASSERT_EQ(s.stances.size(), 2u);
  EXPECT_EQ(s.stances[0].contacts.size(), 2u);
  EXPECT_DOUBLE_EQ(*s.stances[0].contacts[1].friction, 0.5);
  EXPECT_FALSE(s.stances[0].contacts[0].friction.has_value());
  EXPECT_DOUBLE_EQ(s.stances[0].com->z(), 0.8);
  EXPECT_DOUBLE_EQ(*s.stances[0].duration, 1.5);
  EXPECT_EQ(s.stances[0].label, "start");
  EXPECT_FALSE(s.stances[1].duration.has_value());
  // roll 90 deg turns the contact normal (local z) to world -y
  const Eigen::Vector3d n = s.stances[1].contacts[0].pose.orientation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((n + Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NO_THROW(check_robot_surfaces(s, {"left_sole", "right_sole", "left_palm"}));
  try {
    check_robot_surfaces(s, {"left_sole", "right_sole"});
    FAIL() << "unknown robot surface accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key(), "stances[1].contacts[0].robot");
  }
}

struct BadCase {
  const char* name;
  std::string yaml;
  std::string key;     // expected key path
  std::string reason;  // expected substring of the reason
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class SceneParseRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneParseRejects, NamesFileKeyAndReason) {
  const BadCase& c = GetParam();
  try {
    if (c.yaml.rfind("robot:", 0) == 0)
      parse_scene(c.yaml, "test.yaml", testing::fixture_dir());
    else
      parse(c.yaml);
    FAIL() << "accepted: " << c.yaml;
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "test.yaml");
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml: " + c.key + ": "), std::string::npos);
  }
}

const char* kFloor = "terrain:\n  - {type: plane, name: floor}\n";

INSTANTIATE_TEST_SUITE_P(
    BadFiles, SceneParseRejects,
    ::testing::Values(
        BadCase{"UnknownTopKey", "terain: []\n", "terain", "unknown key"},
        BadCase{"UnknownTerrainKey", "terrain:\n  - {type: plane, name: f, frixion: 1}\n",
                "terrain[0].frixion", "unknown key"},
        BadCase{"UnknownType", "terrain:\n  - {type: cone, name: f}\n", "terrain[0].type",
                "unknown terrain type"},
        BadCase{"NanSize",
                "terrain:\n  - {type: box, name: b, position: [0,0,0], size: [1,.nan,1]}\n",
                "terrain[0].size[1]", "not finite"},
        BadCase{"InfPosition",
                "objects:\n  - {name: o, size: [1,1,1], mass: 1, position: [0,.inf,0]}\n",
                "objects[0].position[1]", "not finite"},
        BadCase{"NegativeMass",
                "objects:\n  - {name: o, size: [1,1,1], mass: -2, position: [0,0,0]}\n",
                "objects[0].mass", "> 0"},
        BadCase{"ZeroSize", "objects:\n  - {name: o, size: [1,0,1], mass: 1, position: [0,0,0]}\n",
                "objects[0].size[1]", "> 0"},
        BadCase{"NegativeFriction", "terrain:\n  - {type: plane, name: f, friction: -1}\n",
                "terrain[0].friction", ">= 0"},
        BadCase{"NotANumber", "terrain:\n  - {type: plane, name: f, friction: abc}\n",
                "terrain[0].friction", "expected a number"},
        BadCase{"ShortList", "objects:\n  - {name: o, size: [1,1], mass: 1, position: [0,0,0]}\n",
                "objects[0].size", "list of 3"},
        BadCase{"MissingKey", "objects:\n  - {name: o, size: [1,1,1], position: [0,0,0]}\n",
                "objects[0].mass", "missing"},
        BadCase{"DuplicateName",
                "terrain:\n  - {type: plane, name: a}\n  - {type: plane, name: a}\n",
                "terrain[1].name", "used twice"},
        BadCase{"BadQuaternion",
                std::string(kFloor) + "stances:\n  - contacts:\n      - {robot: left_sole, "
                                      "surface: floor, position: [0,0,0], quaternion: [2,0,0,0]}\n",
                "stances[0].contacts[0].quaternion", "unit norm"},
        BadCase{"TwoOrientations",
                std::string(kFloor) + "stances:\n  - contacts:\n      - {robot: l, surface: floor, "
                                      "position: [0,0,0], rpy: [0,0,0], rpy_deg: [0,0,0]}\n",
                "stances[0].contacts[0].rpy", "only one"},
        BadCase{"UnknownSurface",
                std::string(kFloor) + "stances:\n  - contacts:\n      - {robot: left_sole, "
                                      "surface: flor, position: [0,0,0]}\n",
                "stances[0].contacts[0].surface", "no terrain or object named 'flor'"},
        BadCase{"EmptyStance", std::string(kFloor) + "stances:\n  - contacts: []\n",
                "stances[0].contacts", "non-empty"},
        BadCase{"NegativeDuration",
                std::string(kFloor) + "stances:\n  - contacts:\n      - {robot: l, surface: floor, "
                                      "position: [0,0,0]}\n    duration: -1\n",
                "stances[0].duration", "> 0"},
        BadCase{"WalkUnknownKey",
                std::string(kFloor) + "stances:\n  - walk: {from: [0,0], to: [1,0], "
                                      "step_length: 0.2, step_width: 0.2, stride: 1}\n",
                "stances[0].walk.stride", "unknown key"},
        BadCase{"WalkOffTerrain",
                "terrain:\n  - {type: box, name: b, position: [0,0,-0.05], size: [1,1,0.1]}\n"
                "stances:\n  - walk: {from: [0,0], to: [2,0], step_length: 0.2, step_width: 0.2}\n",
                "stances[0].walk step 3", "above no terrain"},
        BadCase{"RobotFileMissing", "robot:\n  description: nowhere.yaml\n", "robot.description",
                "file not found"},
        // the fixture puts two robot lines first
        BadCase{"YamlSyntax", "terrain: [\n", "line 4", "YAML syntax"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SceneLoad, MissingFileNamesTheFile) {
  try {
    load_scene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scene.yaml");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace corniche::scene
