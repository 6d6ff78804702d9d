// Building the server's worlds: a scene file (or a scene name under assets/scenes), the robot
// description it names (or the --robot override), a Bullet plant and a brain.
#pragma once

#include <filesystem>
#include <string>

#include "control/wholebody/config.hpp"
#include "server/core/controller_config.hpp"
#include "server/core/world.hpp"
#include "server/sim/world.hpp"

namespace corniche::core {

/// Which brain drives the robot.
enum class BrainKind {
  Wholebody,  ///< the closed-loop controller of control/wholebody
  Hold,       ///< hold the initial posture (no controller)
};

struct WorldSpec {
  std::filesystem::path robot;  ///< robot description; empty: the one the scene names
  BrainKind brain = BrainKind::Wholebody;
  std::filesystem::path assets_dir;  ///< where `scenes/<name>.yaml` are looked up
  sim::WorldOptions sim;
  /// PositionPd (the paper's: position commands to the robot's PD loop) or Torque (the QP's
  /// torques applied alone; needs controller_sources.torque_mode).
  sim::JointMode joint_mode = sim::JointMode::PositionPd;
  /// The whole-body brain's defaults; each world applies its robot's `controller:` section and
  /// then `controller_sources` over them (resolve_controller_config).
  wholebody::ControllerConfig controller;
  ControllerSources controller_sources;
};

/// The robot description a world of `spec` uses for `scene_file`: spec.robot, else the one the
/// scene names (loads the scene).
std::filesystem::path robot_file_for(const WorldSpec& spec,
                                     const std::filesystem::path& scene_file);

/// The scene file for `name_or_file`: a bare name (no folder, no extension) is
/// `<assets_dir>/scenes/<name>.yaml` when that exists (so `--scene corniche` run from `build/bin`
/// does not read the `corniche` client binary there), otherwise an existing file as is, else the
/// named one; throws std::runtime_error naming both if neither exists.
std::filesystem::path resolve_scene(const std::string& name_or_file,
                                    const std::filesystem::path& assets_dir);

/// A factory of worlds for the server (robot descriptions are loaded once per file).
WorldFactory make_world_factory(WorldSpec spec);

}  // namespace corniche::core
