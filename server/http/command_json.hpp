// Browser commands as JSON, turned into the same core::Command the DDS bridge builds, and
// replies back into JSON. Field names follow core::Command (see PROTOCOL.md).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "server/core/command.hpp"

namespace corniche::http {

/// Fills `out` from a "command" message (`kind` plus the fields of that kind). Returns a
/// rejection (InvalidArgument or InvalidValue, naming the field) if a field has the wrong type
/// or an unknown enum value; the checks on values are left to core::validate_fields.
std::optional<core::Reply> command_from_json(const nlohmann::json& msg, core::Command& out);

/// The "reply" message for a reply.
nlohmann::json reply_to_json(const core::Reply& r);

/// A pose as {"position": [x, y, z], "orientation": [x, y, z, w]}.
nlohmann::json pose_to_json(const scene::Pose& p);

/// A stance as {"label", "duration"?, "com"?, "contacts": [...]}.
nlohmann::json stance_to_json(const scene::Stance& s);

}  // namespace corniche::http
