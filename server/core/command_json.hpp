// Commands and replies as JSON (the journal, the browser's commands, the client's --json).
// Field names are those of the IDL; enums are their lowercase names ("move_contact").
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "server/core/command.hpp"

namespace corniche::core {

/// A JSON command that cannot be read: what() is "<field>: <reason>".
class CommandJsonError : public std::runtime_error {
 public:
  CommandJsonError(const std::string& field, const std::string& reason)
      : std::runtime_error(field + ": " + reason), field_(field) {}
  /// The offending field, e.g. "stance.contacts[1].position" (a reply's `field`).
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// Every field of the command (doubles round-trip exactly).
nlohmann::json to_json(const Command& c);
/// Reads a command: only `kind` is required, missing fields keep their defaults; throws
/// CommandJsonError naming the field on a wrong type or unknown enum name.
Command command_from_json(const nlohmann::json& j);
/// A stance as {label, contacts: [{robot_surface, environment_surface, position, orientation
/// (x y z w), friction?}], com?, duration?}.
nlohmann::json to_json(const scene::Stance& s);
scene::Stance stance_from_json(const nlohmann::json& j, const std::string& field = "stance");
/// A pose as {position: [x, y, z], orientation: [x, y, z, w]} (the form every message uses).
nlohmann::json to_json(const scene::Pose& p);
/// {id, client, code, step, field, message, accepted}.
nlohmann::json to_json(const Reply& r);

}  // namespace corniche::core
