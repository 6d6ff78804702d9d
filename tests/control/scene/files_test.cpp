// The shipped scenes in assets/scenes load, and their stances are plausible: every contact
// lies on the surface it names, sole steps stay short, and each stance keeps a support.
#include <gtest/gtest.h>

#include <filesystem>

#include "control/model/robot_description.hpp"
#include "control/scene/geometry.hpp"
#include "control/scene/parse.hpp"

namespace corniche::scene {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(CORNICHE_SOURCE_DIR) / "assets/scenes";

double distance_to_surface(const Scene& s, const Contact& c) {
  if (const Terrain* t = s.find_terrain(c.environment_surface))
    return signed_distance(*t, c.pose.position);
  return signed_distance(*s.find_object(c.environment_surface), c.pose.position);
}

class SceneFile : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneFile, LoadsWithContactsOnTheirSurfaces) {
  const auto path = kScenes / (GetParam() + ".yaml");
  if (!std::filesystem::exists(kScenes.parent_path() / "robots/mistral.yaml"))
    GTEST_SKIP() << "assets/robots/mistral.yaml not there yet";
  const Scene s = load_scene(path);
  ASSERT_GE(s.stances.size(), 3u);
  std::vector<std::string> names;
  for (const auto& c : model::loadRobotDescription(s.robot.description_file.string()).contacts)
    names.push_back(c.name);
  EXPECT_NO_THROW(check_robot_surfaces(s, names));
  for (const Stance& st : s.stances) {
    bool has_sole = false;
    for (const Contact& c : st.contacts) {
      EXPECT_NEAR(distance_to_surface(s, c), 0.0, 1e-6) << st.key << " " << c.robot_surface;
      has_sole = has_sole || c.robot_surface.find("foot") != std::string::npos;
    }
    EXPECT_TRUE(has_sole) << st.key;
  }
  // a sole moves at most 0.6 m (a stride) between its successive placements
  for (const char* sole : {"left_foot", "right_foot"}) {
    const Contact* last = nullptr;
    for (const Stance& st : s.stances) {
      for (const Contact& c : st.contacts) {
        if (c.robot_surface != sole) continue;
        if (last) {
          EXPECT_LE((c.pose.position - last->pose.position).norm(), 0.6) << st.key;
        }
        last = &c;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Assets, SceneFile,
                         ::testing::Values("flat", "flat_long", "corniche", "carry"));

}  // namespace
}  // namespace corniche::scene
