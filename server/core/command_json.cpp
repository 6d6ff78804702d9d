#include "server/core/command_json.hpp"

namespace corniche::core {

namespace {

using nlohmann::json;

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != N) {
    throw CommandJsonError(field, "expected an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) {
    if (!j[i].is_number()) throw CommandJsonError(field, "expected numbers");
    v[i] = j[i].get<double>();
  }
  return v;
}

scene::Pose pose_from(const json& j, const std::string& field) {
  scene::Pose p;
  if (j.contains("position")) p.position = vec<3>(j["position"], field + ".position");
  if (j.contains("orientation")) {
    const Eigen::Vector4d q = vec<4>(j["orientation"], field + ".orientation");
    p.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);  // stored x y z w
  }
  return p;
}

template <typename T>
T get(const json& j, const char* key, T fallback, const std::string& prefix = "") {
  if (!j.contains(key)) return fallback;
  try {
    return j[key].get<T>();
  } catch (const json::exception&) {
    throw CommandJsonError(prefix + key, "wrong type");
  }
}

}  // namespace

json to_json(const scene::Pose& p) {
  const auto& q = p.orientation;
  return json{{"position", {p.position.x(), p.position.y(), p.position.z()}},
              {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

json to_json(const scene::Stance& s) {
  json contacts = json::array();
  for (const scene::Contact& k : s.contacts) {
    json jk = to_json(k.pose);
    jk["robot_surface"] = k.robot_surface;
    jk["environment_surface"] = k.environment_surface;
    if (k.friction) jk["friction"] = *k.friction;
    contacts.push_back(std::move(jk));
  }
  json j{{"label", s.label}, {"contacts", std::move(contacts)}};
  if (s.com) j["com"] = {s.com->x(), s.com->y(), s.com->z()};
  if (s.duration) j["duration"] = *s.duration;
  return j;
}

scene::Stance stance_from_json(const json& j, const std::string& field) {
  if (!j.is_object()) throw CommandJsonError(field, "expected an object");
  scene::Stance s;
  s.label = get<std::string>(j, "label", "", field + ".");
  if (j.contains("contacts")) {
    if (!j["contacts"].is_array()) throw CommandJsonError(field + ".contacts", "expected an array");
    for (std::size_t i = 0; i < j["contacts"].size(); ++i) {
      const json& jk = j["contacts"][i];
      const std::string f = field + ".contacts[" + std::to_string(i) + "]";
      if (!jk.is_object()) throw CommandJsonError(f, "expected an object");
      scene::Contact k;
      k.robot_surface = get<std::string>(jk, "robot_surface", "", f + ".");
      k.environment_surface = get<std::string>(jk, "environment_surface", "", f + ".");
      k.pose = pose_from(jk, f);
      if (jk.contains("friction")) k.friction = get<double>(jk, "friction", 0.0, f + ".");
      s.contacts.push_back(std::move(k));
    }
  }
  if (j.contains("com")) s.com = vec<3>(j["com"], field + ".com");
  if (j.contains("duration")) s.duration = get<double>(j, "duration", 0.0, field + ".");
  return s;
}

json to_json(const Command& c) {
  json j{{"id", c.id},
         {"client", c.client},
         {"kind", to_string(c.kind)},
         {"stance_index", c.stance_index},
         {"stance_label", c.stance_label},
         {"robot_surface", c.robot_surface},
         {"environment_surface", c.environment_surface},
         {"pose", to_json(c.pose)},
         {"duration", c.duration},
         {"object", c.object},
         {"steps", c.steps},
         {"scene", c.scene},
         {"clock", to_string(c.clock)}};
  if (c.kind == CommandKind::InsertStance || c.kind == CommandKind::UpdateStance) {
    j["stance"] = to_json(c.stance);
  }
  return j;
}

Command command_from_json(const json& j) {
  if (!j.is_object()) throw CommandJsonError("command", "expected an object");
  Command c;
  const std::string kind = get<std::string>(j, "kind", "");
  auto k = command_kind_from_string(kind);
  if (!k) throw CommandJsonError("kind", "'" + kind + "' is not a command");
  c.kind = *k;
  c.id = get<std::uint64_t>(j, "id", 0);
  c.client = get<std::string>(j, "client", "");
  c.stance_index = get<int>(j, "stance_index", -1);
  c.stance_label = get<std::string>(j, "stance_label", "");
  if (j.contains("stance")) c.stance = stance_from_json(j["stance"]);
  c.robot_surface = get<std::string>(j, "robot_surface", "");
  c.environment_surface = get<std::string>(j, "environment_surface", "");
  if (j.contains("pose")) c.pose = pose_from(j["pose"], "pose");
  c.duration = get<double>(j, "duration", -1.0);
  c.object = get<std::string>(j, "object", "");
  c.steps = get<std::uint32_t>(j, "steps", 0);
  c.scene = get<std::string>(j, "scene", "");
  const std::string clock = get<std::string>(j, "clock", "realtime");
  auto m = clock_mode_from_string(clock);
  if (!m) throw CommandJsonError("clock", "'" + clock + "' is not realtime, fast or stepped");
  c.clock = *m;
  return c;
}

json to_json(const Reply& r) {
  return json{{"id", r.id},
              {"client", r.client},
              {"code", to_string(r.code)},
              {"accepted", r.accepted()},
              {"step", r.step},
              {"field", r.field},
              {"message", r.message}};
}

}  // namespace corniche::core
