// Shared set-up of the simulation tests: Mistral (or JVRC-1) and inline scenes.
#pragma once

#include <filesystem>
#include <string>

#include "control/model/robot_description.hpp"
#include "control/scene/parse.hpp"
#include "server/sim/world.hpp"

namespace corniche::sim::testing {

inline std::string source(const std::string& rel) {
  return (std::filesystem::path(CORNICHE_SOURCE_DIR) / rel).string();
}

/// Mistral's description, loaded once per test binary.
inline const model::RobotDescription& mistral() {
  static const model::RobotDescription r =
      model::loadRobotDescription(source("assets/robots/mistral.yaml"));
  return r;
}

/// A scene parsed from text, resolved as if it sat in assets/scenes/.
inline scene::Scene scene_from(const std::string& yaml) {
  return scene::parse_scene(yaml, "inline.yaml", source("assets/scenes"));
}

/// Flat floor, robot at the origin.
inline scene::Scene flat_floor() {
  return scene_from("terrain:\n  - {type: plane, name: floor, friction: 0.8}\n");
}

}  // namespace corniche::sim::testing
