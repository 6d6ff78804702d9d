#include "client/command_spec.hpp"

#include <cmath>
#include <cstring>

namespace corniche::client {

namespace {

char* cstr(const std::string& s) {
  return const_cast<char*>(s.c_str());
}

template <std::size_t N>
std::array<double, N> numbers(const YAML::Node& n, const std::string& where) {
  if (!n.IsSequence() || n.size() != N) {
    throw SpecError(where + ": expected a list of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) {
    try {
      a[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      throw SpecError(where + "[" + std::to_string(i) + "]: not a number");
    }
  }
  return a;
}

template <typename T>
T scalar(const YAML::Node& n, const std::string& where) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw SpecError(where + ": wrong type");
  }
}

std::array<double, 4> yaw_quaternion(double degrees) {
  const double h = 0.5 * degrees * M_PI / 180.0;
  return {0.0, 0.0, std::sin(h), std::cos(h)};
}

// orientation: [x, y, z, w] or yaw: degrees
std::array<double, 4> orientation(const YAML::Node& n, const std::string& where,
                                  std::array<double, 4> fallback) {
  if (n["orientation"]) return numbers<4>(n["orientation"], where + ".orientation");
  if (n["yaw"]) return yaw_quaternion(scalar<double>(n["yaw"], where + ".yaw"));
  return fallback;
}

void check_keys(const YAML::Node& n, const std::string& where,
                std::initializer_list<const char*> allowed) {
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) throw SpecError(where + "." + key + ": unknown key");
  }
}

}  // namespace

std::optional<corniche_msg_CommandKind> command_kind(const std::string& name) {
  for (int k = corniche_msg_CMD_INSERT_STANCE; k <= corniche_msg_CMD_SET_CLOCK; ++k) {
    const auto kind = static_cast<corniche_msg_CommandKind>(k);
    if (name == proto::command_kind_name(kind)) return kind;
  }
  return std::nullopt;
}

std::optional<corniche_msg_ClockMode> clock_mode(const std::string& name) {
  for (int k = corniche_msg_CLOCK_REALTIME; k <= corniche_msg_CLOCK_STEPPED; ++k) {
    const auto m = static_cast<corniche_msg_ClockMode>(k);
    if (name == proto::clock_mode_name(m)) return m;
  }
  return std::nullopt;
}

StanceSpec stance_from_yaml(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) throw SpecError(where + ": expected a map");
  check_keys(n, where, {"label", "contacts", "duration", "com"});
  StanceSpec s;
  if (n["label"]) s.label = scalar<std::string>(n["label"], where + ".label");
  if (n["duration"]) s.duration = scalar<double>(n["duration"], where + ".duration");
  if (n["com"]) s.com = numbers<3>(n["com"], where + ".com");
  if (n["contacts"]) {
    if (!n["contacts"].IsSequence()) throw SpecError(where + ".contacts: expected a list");
    for (std::size_t i = 0; i < n["contacts"].size(); ++i) {
      const YAML::Node k = n["contacts"][i];
      const std::string w = where + ".contacts[" + std::to_string(i) + "]";
      if (!k.IsMap()) throw SpecError(w + ": expected a map");
      check_keys(
          k, w,
          {"robot_surface", "environment_surface", "position", "orientation", "yaw", "friction"});
      ContactSpec c;
      if (k["robot_surface"])
        c.robot_surface = scalar<std::string>(k["robot_surface"], w + ".robot_surface");
      if (k["environment_surface"]) {
        c.environment_surface =
            scalar<std::string>(k["environment_surface"], w + ".environment_surface");
      }
      if (k["position"]) c.position = numbers<3>(k["position"], w + ".position");
      c.orientation = orientation(k, w, c.orientation);
      if (k["friction"]) c.friction = scalar<double>(k["friction"], w + ".friction");
      s.contacts.push_back(std::move(c));
    }
  }
  return s;
}

CommandSpec command_from_yaml(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) throw SpecError(where + ": expected a map with a kind");
  check_keys(n, where,
             {"kind", "stance_index", "stance_label", "stance", "robot_surface",
              "environment_surface", "position", "orientation", "yaw", "duration", "object",
              "steps", "scene", "clock", "offset"});
  if (!n["kind"]) throw SpecError(where + ".kind: missing");
  const std::string kind = scalar<std::string>(n["kind"], where + ".kind");
  CommandSpec c;
  auto k = command_kind(kind);
  if (!k) throw SpecError(where + ".kind: '" + kind + "' is not a command");
  c.kind = *k;
  if (n["stance_index"]) {
    c.stance_index = n["stance_index"].IsScalar() && n["stance_index"].Scalar() == "last"
                         ? kLastStance
                         : scalar<int>(n["stance_index"], where + ".stance_index");
  }
  if (n["stance_label"])
    c.stance_label = scalar<std::string>(n["stance_label"], where + ".stance_label");
  if (n["stance"]) c.stance = stance_from_yaml(n["stance"], where + ".stance");
  if (n["robot_surface"])
    c.robot_surface = scalar<std::string>(n["robot_surface"], where + ".robot_surface");
  if (n["environment_surface"]) {
    c.environment_surface =
        scalar<std::string>(n["environment_surface"], where + ".environment_surface");
  }
  if (n["position"]) c.position = numbers<3>(n["position"], where + ".position");
  c.orientation = orientation(n, where, c.orientation);
  c.has_orientation = n["orientation"] || n["yaw"];
  if (n["offset"]) c.offset = numbers<3>(n["offset"], where + ".offset");
  if (n["duration"]) c.duration = scalar<double>(n["duration"], where + ".duration");
  if (n["object"]) c.object = scalar<std::string>(n["object"], where + ".object");
  if (n["steps"]) c.steps = scalar<std::uint32_t>(n["steps"], where + ".steps");
  if (n["scene"]) c.scene = scalar<std::string>(n["scene"], where + ".scene");
  if (n["clock"]) {
    const std::string m = scalar<std::string>(n["clock"], where + ".clock");
    auto mode = clock_mode(m);
    if (!mode) throw SpecError(where + ".clock: '" + m + "' is not realtime, fast or stepped");
    c.clock = *mode;
  }
  return c;
}

CommandSample::CommandSample(CommandSpec spec) : spec_(std::move(spec)) {
  std::memset(&sample_, 0, sizeof sample_);
  static const std::string empty;
  sample_.instance = cstr(empty);
  sample_.client = cstr(empty);
  sample_.kind = spec_.kind;
  sample_.stance_index = spec_.stance_index;
  sample_.stance_label = cstr(spec_.stance_label);
  corniche_msg_Stance& st = sample_.stance_value;
  st.label = cstr(spec_.stance.label);
  contacts_.assign(spec_.stance.contacts.size(), corniche_msg_Contact{});
  for (std::size_t i = 0; i < contacts_.size(); ++i) {
    const ContactSpec& k = spec_.stance.contacts[i];
    corniche_msg_Contact& o = contacts_[i];
    o.robot_surface = cstr(k.robot_surface);
    o.environment_surface = cstr(k.environment_surface);
    std::copy(k.position.begin(), k.position.end(), o.pose.position);
    std::copy(k.orientation.begin(), k.orientation.end(), o.pose.orientation);
    o.friction = k.friction;
  }
  st.contacts._maximum = st.contacts._length = static_cast<uint32_t>(contacts_.size());
  st.contacts._buffer = contacts_.empty() ? nullptr : contacts_.data();
  st.contacts._release = false;
  st.duration = spec_.stance.duration;
  st.has_com = spec_.stance.com.has_value();
  if (spec_.stance.com) std::copy(spec_.stance.com->begin(), spec_.stance.com->end(), st.com);
  st.status = corniche_msg_STANCE_FUTURE;
  sample_.robot_surface = cstr(spec_.robot_surface);
  sample_.environment_surface = cstr(spec_.environment_surface);
  std::copy(spec_.position.begin(), spec_.position.end(), sample_.pose.position);
  std::copy(spec_.orientation.begin(), spec_.orientation.end(), sample_.pose.orientation);
  sample_.duration = spec_.duration;
  sample_.object = cstr(spec_.object);
  sample_.steps = spec_.steps;
  sample_.scene = cstr(spec_.scene);
  sample_.clock = spec_.clock;
}

}  // namespace corniche::client
