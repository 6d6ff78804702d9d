#include "server/core/controller_config.hpp"

#include "control/wholebody/config_file.hpp"

namespace corniche::core {

std::optional<wholebody::ControllerConfig> apply_robot_controller_section(
    const std::filesystem::path& robot_file, const wholebody::ControllerConfig& base) {
  return wholebody::load_controller_section(robot_file, "controller", base);
}

ResolvedController resolve_controller_config(const ControllerSources& sources,
                                             const std::filesystem::path& robot_file,
                                             const wholebody::ControllerConfig& defaults) {
  ResolvedController r;
  r.config = defaults;
  r.layers.push_back("defaults");
  if (!sources.journal_text.empty()) {
    r.config =
        wholebody::parse_controller_config(sources.journal_text, "journal controller", defaults);
    r.layers.push_back("journal");
  } else {
    if (!robot_file.empty())
      if (auto robot = apply_robot_controller_section(robot_file, r.config)) {
        r.config = *robot;
        r.layers.push_back("robot " + robot_file.string());
      }
    if (!sources.file.empty()) {
      r.config = wholebody::load_controller_config(sources.file, r.config);
      r.layers.push_back("file " + sources.file.string());
    }
  }
  if (sources.wbc_period_steps) {
    r.config.wbc_period_steps = *sources.wbc_period_steps;
    wholebody::check_controller_config(r.config, "--wbc-period");
    r.layers.push_back("--wbc-period " + std::to_string(*sources.wbc_period_steps));
  }
  if (sources.torque_mode) {
    // no PD loop to follow an integrated joint state: the QP's torques must be fresh each step
    if (r.config.wbc_period_steps != 1)
      r.overridden.push_back("wbc_period_steps: " + std::to_string(r.config.wbc_period_steps) +
                             " -> 1");
    if (r.config.internal_joint_state)
      r.overridden.push_back("internal_joint_state: true -> false");
    r.config.wbc_period_steps = 1;
    r.config.internal_joint_state = false;
    wholebody::check_controller_config(r.config, "--joint-mode torque");
    r.layers.push_back("--joint-mode torque");
  }
  return r;
}

nlohmann::json controller_json(const wholebody::ControllerConfig& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const wholebody::ConfigField& f : wholebody::controller_config_fields()) {
    nlohmann::json& slot =
        f.group.empty() ? j[std::string(f.key)] : j[std::string(f.group)][std::string(f.key)];
    std::visit([&slot](auto v) { slot = v; }, f.value(c));
  }
  return j;
}

}  // namespace corniche::core
