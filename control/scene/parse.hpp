// Reading a scene YAML file into a Scene (setup only: throws SceneError on any bad input).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/scene/scene.hpp"

namespace corniche::scene {

/// A scene file that cannot be used. what() reads "<file>: <key path>: <reason>".
class SceneError : public std::runtime_error {
 public:
  SceneError(std::string file, std::string key, std::string reason);
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }  ///< e.g. "stances[3].contacts[0].pose"
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, key_, reason_;
};

/// Reads and validates a scene file; relative paths inside resolve against its folder.
Scene load_scene(const std::filesystem::path& file);

/// Parses scene YAML text; `file_label` names it in errors, `base_dir` resolves relative paths.
Scene parse_scene(const std::string& yaml_text, const std::string& file_label,
                  const std::filesystem::path& base_dir);

/// Checks every contact's robot surface against the robot description's surface names and
/// throws SceneError naming the stance key if one is unknown (the scene parser itself does
/// not read the robot YAML).
void check_robot_surfaces(const Scene& scene, const std::vector<std::string>& robot_surfaces);

}  // namespace corniche::scene
