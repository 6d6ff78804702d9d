// Shared helpers: scene YAML text written inline, parsed with a robot description that exists.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "control/scene/parse.hpp"

namespace corniche::scene::testing {

/// A folder with a stand-in robot description, so scenes parse before the real one is read.
inline std::filesystem::path fixture_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "corniche_scene_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.yaml") << "# stand-in robot description\n";
  return dir;
}

/// Parses `body` prefixed with a robot section that points at the stand-in description.
inline Scene parse(const std::string& body, const std::string& robot_extra = "") {
  const std::string text = "robot:\n  description: robot.yaml\n" + robot_extra + body;
  return parse_scene(text, "test.yaml", fixture_dir());
}

}  // namespace corniche::scene::testing
