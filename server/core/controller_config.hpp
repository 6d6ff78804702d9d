// The whole-body controller's configuration of a server run, from its layers (lowest
// precedence first): the built-in defaults (control/wholebody/config.hpp), the robot
// description's optional `controller:` section, the `--controller FILE.yaml` file, then the
// command-line flags (--wbc-period). A replay takes the journal's configuration instead.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "control/wholebody/config.hpp"

namespace corniche::core {

/// The layers above the defaults; empty members do not apply.
struct ControllerSources {
  std::filesystem::path file;           ///< --controller FILE.yaml
  std::optional<int> wbc_period_steps;  ///< --wbc-period N
  /// --joint-mode torque: the QP at every physics step on the measured state
  /// (wbc_period_steps 1, internal_joint_state false), over every other layer.
  bool torque_mode = false;
  /// A journal's recorded configuration (write_controller_config text): replaces the defaults,
  /// the robot's section and the file, so that a replay runs the controller it recorded.
  std::string journal_text;
};

/// A configuration and the layers it was made of ("defaults", "robot R: controller", "file F",
/// "--wbc-period 5", "journal J").
struct ResolvedController {
  wholebody::ControllerConfig config;
  std::vector<std::string> layers;
  std::vector<std::string> overridden;  ///< values the torque mode replaced ("key: from -> to")
};

/// `defaults` with the robot description's `controller:` section (when `robot_file` has one),
/// the file and the flags applied in that order; throws wholebody::ConfigError naming the
/// layer (file, key path, reason) that is invalid, checked after every layer.
ResolvedController resolve_controller_config(const ControllerSources& sources,
                                             const std::filesystem::path& robot_file,
                                             const wholebody::ControllerConfig& defaults = {});

/// The robot description's `controller:` section applied over `base`; nullopt when the file
/// has none. Keys are named `controller.<path>` in errors.
std::optional<wholebody::ControllerConfig> apply_robot_controller_section(
    const std::filesystem::path& robot_file, const wholebody::ControllerConfig& base);

/// {"wbc_period_steps": 1, ..., "weights": {"com_xy": 200, ...}, ...}: every field of the
/// controller file (control/wholebody/config_file.hpp), nested by group.
nlohmann::json controller_json(const wholebody::ControllerConfig& c);

}  // namespace corniche::core
