#include "server/http/command_json.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace corniche::http {
namespace {

using nlohmann::json;

// A field-type error: the message names the field and what was expected.
struct FieldError {
  std::string field, message;
};

double number(const json& j, const std::string& field) {
  if (!j.is_number()) throw FieldError{field, field + " must be a number"};
  return j.get<double>();
}

std::string text(const json& j, const std::string& field) {
  if (!j.is_string()) throw FieldError{field, field + " must be a string"};
  return j.get<std::string>();
}

std::int64_t integer(const json& j, const std::string& field) {
  if (!j.is_number_integer()) throw FieldError{field, field + " must be an integer"};
  return j.get<std::int64_t>();
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != N)
    throw FieldError{field, field + " must be an array of " + std::to_string(N) + " numbers"};
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = number(j[i], field + "[" + std::to_string(i) + "]");
  return v;
}

scene::Pose pose(const json& j, const std::string& field) {
  if (!j.is_object()) throw FieldError{field, field + " must be an object"};
  scene::Pose p;
  if (!j.contains("position")) throw FieldError{field + ".position", "missing position"};
  p.position = vec<3>(j["position"], field + ".position");
  if (j.contains("orientation")) {
    const Eigen::Vector4d q = vec<4>(j["orientation"], field + ".orientation");  // x y z w
    p.orientation = Eigen::Quaterniond(
        q[3], q[0], q[1], q[2]);  // a non-unit one is rejected by core::validate_fields
  }
  return p;
}

scene::Stance stance(const json& j, const std::string& field) {
  if (!j.is_object()) throw FieldError{field, field + " must be an object"};
  scene::Stance s;
  if (j.contains("label")) s.label = text(j["label"], field + ".label");
  if (j.contains("duration") && !j["duration"].is_null())
    s.duration = number(j["duration"], field + ".duration");
  if (j.contains("com") && !j["com"].is_null()) s.com = vec<3>(j["com"], field + ".com");
  if (!j.contains("contacts") || !j["contacts"].is_array())
    throw FieldError{field + ".contacts", field + ".contacts must be an array"};
  for (std::size_t i = 0; i < j["contacts"].size(); ++i) {
    const json& c = j["contacts"][i];
    const std::string f = field + ".contacts[" + std::to_string(i) + "]";
    if (!c.is_object()) throw FieldError{f, f + " must be an object"};
    scene::Contact contact;
    if (!c.contains("robot_surface")) throw FieldError{f + ".robot_surface", "missing"};
    contact.robot_surface = text(c["robot_surface"], f + ".robot_surface");
    if (!c.contains("environment_surface")) throw FieldError{f + ".environment_surface", "missing"};
    contact.environment_surface = text(c["environment_surface"], f + ".environment_surface");
    if (!c.contains("pose")) throw FieldError{f + ".pose", "missing"};
    contact.pose = pose(c["pose"], f + ".pose");
    if (c.contains("friction") && !c["friction"].is_null())
      contact.friction = number(c["friction"], f + ".friction");
    s.contacts.push_back(std::move(contact));
  }
  return s;
}

}  // namespace

std::optional<core::Reply> command_from_json(const json& msg, core::Command& out) {
  try {
    if (msg.contains("id")) {
      const std::int64_t id = integer(msg["id"], "id");
      if (id < 0) throw FieldError{"id", "id must be >= 0"};
      out.id = static_cast<std::uint64_t>(id);
    }
    if (!msg.contains("kind")) throw FieldError{"kind", "missing command kind"};
    const std::string kind = text(msg["kind"], "kind");
    const auto k = core::command_kind_from_string(kind);
    if (!k) throw FieldError{"kind", "unknown command kind '" + kind + "'"};
    out.kind = *k;
    if (msg.contains("stance_index")) {
      const std::int64_t i = integer(msg["stance_index"], "stance_index");
      if (i < -1 || i > std::numeric_limits<int>::max())
        throw FieldError{"stance_index", "stance_index out of range"};
      out.stance_index = static_cast<int>(i);
    }
    if (msg.contains("stance_label")) out.stance_label = text(msg["stance_label"], "stance_label");
    if (msg.contains("stance")) out.stance = stance(msg["stance"], "stance");
    if (msg.contains("robot_surface"))
      out.robot_surface = text(msg["robot_surface"], "robot_surface");
    if (msg.contains("environment_surface"))
      out.environment_surface = text(msg["environment_surface"], "environment_surface");
    if (msg.contains("pose")) out.pose = pose(msg["pose"], "pose");
    if (msg.contains("duration")) out.duration = number(msg["duration"], "duration");
    if (msg.contains("object")) out.object = text(msg["object"], "object");
    if (msg.contains("steps")) {
      const std::int64_t n = integer(msg["steps"], "steps");
      if (n < 0 || n > std::numeric_limits<std::uint32_t>::max())
        throw FieldError{"steps", "steps out of range"};
      out.steps = static_cast<std::uint32_t>(n);
    }
    if (msg.contains("scene")) out.scene = text(msg["scene"], "scene");
    if (msg.contains("clock")) {
      const std::string c = text(msg["clock"], "clock");
      const auto m = core::clock_mode_from_string(c);
      if (!m) throw FieldError{"clock", "unknown clock mode '" + c + "'"};
      out.clock = *m;
    }
  } catch (const FieldError& e) {
    return core::reject(out, core::ReplyCode::InvalidArgument, e.field, e.message);
  }
  return std::nullopt;
}

json reply_to_json(const core::Reply& r) {
  return json{{"type", "reply"},          {"id", r.id},
              {"accepted", r.accepted()}, {"code", core::to_string(r.code)},
              {"step", r.step},           {"field", r.field},
              {"message", r.message}};
}

json pose_to_json(const scene::Pose& p) {
  const auto& q = p.orientation;
  return json{{"position", {p.position.x(), p.position.y(), p.position.z()}},
              {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

json stance_to_json(const scene::Stance& s) {
  json j{{"label", s.label}, {"contacts", json::array()}};
  j["duration"] = s.duration ? json(*s.duration) : json(nullptr);
  if (s.com) j["com"] = {s.com->x(), s.com->y(), s.com->z()};
  for (const auto& c : s.contacts)
    j["contacts"].push_back({{"robot_surface", c.robot_surface},
                             {"environment_surface", c.environment_surface},
                             {"pose", pose_to_json(c.pose)}});
  return j;
}

}  // namespace corniche::http
