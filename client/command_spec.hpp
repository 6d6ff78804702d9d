// Commands as the client builds them (from flags or YAML), and the DDS sample made from one.
// YAML field names are the IDL's (proto/corniche.idl); enums by their lowercase names.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "proto/dds.hpp"

namespace corniche::client {

/// A script or edit file that cannot be used; what() names the file, the key path and why.
class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ContactSpec {
  std::string robot_surface, environment_surface;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0, 0, 0, 1};  ///< x y z w
  double friction = -1.0;                         ///< < 0: default
};

struct StanceSpec {
  std::string label;
  std::vector<ContactSpec> contacts;
  double duration = -1.0;
  std::optional<std::array<double, 3>> com;
};

/// `stance_index: last` in scripts: the client resolves it to the last stance of the sequence.
inline constexpr int kLastStance = -2;

struct CommandSpec {
  corniche_msg_CommandKind kind = corniche_msg_CMD_PAUSE;
  int stance_index = -1;
  std::string stance_label;
  StanceSpec stance;
  std::string robot_surface, environment_surface;
  std::array<double, 3> position{};
  std::array<double, 4> orientation{0, 0, 0, 1};
  bool has_orientation = false;  ///< orientation or yaw was given
  /// move_contact in scripts: move the contact by this from where the sequence has it now
  /// (the client reads the stance sequence first); position is then ignored.
  std::optional<std::array<double, 3>> offset;
  double duration = -1.0;
  std::string object;
  std::uint32_t steps = 0;
  std::string scene;
  corniche_msg_ClockMode clock = corniche_msg_CLOCK_REALTIME;
};

/// The command kind named `name` ("move_contact"), if any.
std::optional<corniche_msg_CommandKind> command_kind(const std::string& name);
/// The clock mode named `name` ("fast"), if any.
std::optional<corniche_msg_ClockMode> clock_mode(const std::string& name);

/// Reads a command map ({kind: ..., ...}); `where` prefixes errors ("script.yaml: steps[3]").
/// An orientation is [x, y, z, w] or `yaw: degrees`.
CommandSpec command_from_yaml(const YAML::Node& n, const std::string& where);
/// Reads a stance map ({label, contacts: [...], duration, com}).
StanceSpec stance_from_yaml(const YAML::Node& n, const std::string& where);

/// A DDS sample for a spec; its pointers refer to storage inside this object. Not movable.
class CommandSample {
 public:
  explicit CommandSample(CommandSpec spec);
  CommandSample(const CommandSample&) = delete;
  CommandSample& operator=(const CommandSample&) = delete;
  corniche_msg_Command& get() { return sample_; }
  const CommandSpec& spec() const { return spec_; }

 private:
  CommandSpec spec_;
  std::vector<corniche_msg_Contact> contacts_;
  corniche_msg_Command sample_{};
};

}  // namespace corniche::client
