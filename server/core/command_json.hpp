// Commands and replies as JSON (the journal, the browser's commands, the client's --json).
// Field names are those of the IDL; enums are their lowercase names ("move_contact").
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "server/core/command.hpp"

namespace corniche::core {

/// A JSON command that cannot be read; what() names the field.
class CommandJsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
/// {id, client, code, step, field, message, accepted}.
nlohmann::json to_json(const Reply& r);

}  // namespace corniche::core
