// The field table of the controller file and its reader/writer. Adding a field of config.hpp
// to the file is one CORNICHE_FIELD line in kFields (tests/control/wholebody/config_file_test
// fails while a field of ControllerConfig is missing from it).
#include "control/wholebody/config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace corniche::wholebody {

ConfigError::ConfigError(std::string file, std::string key, std::string reason)
    : std::runtime_error(file + ": " + key + ": " + reason),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr FieldRange kNonNegative{0.0, kInf, false};
constexpr FieldRange kPositive{0.0, kInf, true};
constexpr FieldRange kFraction{0.0, 1.0, true};
constexpr FieldRange kBoolean{};
constexpr FieldRange integers(int lo, int hi) {
  return {static_cast<double>(lo), static_cast<double>(hi), false};
}

template <auto Member>
FieldRef top_ref(ControllerConfig& c) {
  return &(c.*Member);
}

template <auto Group, auto Member>
FieldRef group_ref(ControllerConfig& c) {
  return &((c.*Group).*Member);
}

// One line per field: the key is the member's name, so file and struct cannot disagree.
#define CORNICHE_TOP(member, range, doc)                         \
  ConfigField {                                                  \
    "", #member, &top_ref<&ControllerConfig::member>, range, doc \
  }
#define CORNICHE_FIELD(group, member, range, doc)               \
  ConfigField {                                                 \
#group, #member, &group_ref < &ControllerConfig::group,     \
        &decltype(ControllerConfig::group)::member>, range, doc \
  }

const ConfigGroup kGroups[] = {
    {"", "How the controller runs in the loop (the physics step is the simulator's, 1 ms)."},
    {"weights",
     "Weights of the whole-body QP tasks (cost = sum of weight * |task error|^2; Section V-A)."},
    {"gains",
     "Feedback gains turning task errors into desired accelerations "
     "(xdd* = xdd_ref + kd de + kp e)."},
    {"dampers", "Limits and velocity dampers (joint limits, collision avoidance)."},
    {"machine", "Timing and thresholds of the stance / pickup state machine."},
    {"replan",
     "Where each preview replan starts: the previous plan's state at that time, within these "
     "offsets of the measured state (0 = measured, large = the previous plan); and the speed "
     "window of the CoM reference the plans track."},
};

const ConfigField kFields[] = {
    CORNICHE_TOP(wbc_period_steps, integers(1, 100),
                 "whole-body QP every N physics steps (1 = 1 kHz, 5 = the paper's 200 Hz); the "
                 "joint command is integrated at the physics rate in between"),
    CORNICHE_TOP(preview_period_steps, integers(1, 1000),
                 "preview replan every N physics steps (100 = 10 Hz, Section V-A)"),
    CORNICHE_TOP(internal_joint_state, kBoolean,
                 "true: linearise the QP at the internally integrated joint state (mc_rtc's "
                 "open loop); false: at the measured state"),
    CORNICHE_TOP(eliminate_torques, kBoolean,
                 "true: the QP on (qdd, lambda) with the torques eliminated (same solution, "
                 "fewer variables); false: eq. (18) with torque variables"),

    CORNICHE_FIELD(weights, com_xy, kNonNegative, "CoM position/velocity, x and y (paper: 200)"),
    CORNICHE_FIELD(weights, com_z, kNonNegative, "CoM position/velocity, z (paper: 20)"),
    CORNICHE_FIELD(weights, momentum_xy, kNonNegative,
                   "angular momentum about x and y (paper: 1; see config.hpp for ours)"),
    CORNICHE_FIELD(weights, lz_dot, kNonNegative,
                   "track the preview's Lz rate (the paper's future-work option; 0 = off)"),
    CORNICHE_FIELD(weights, posture, kNonNegative,
                   "posture: the stance's reference configuration (paper: 2; see config.hpp)"),
    CORNICHE_FIELD(weights, base_orientation, kNonNegative,
                   "base orientation to the stance posture's (not in the paper; config.hpp)"),
    CORNICHE_FIELD(weights, target_position, kNonNegative, "contact target position (paper: 20)"),
    CORNICHE_FIELD(weights, target_orientation, kNonNegative,
                   "contact target orientation (paper: 150)"),
    CORNICHE_FIELD(weights, wrist_force, kNonNegative,
                   "holding force on both wrists, per N^2 of normal force error"),
    CORNICHE_FIELD(weights, object_com_penalty, kNonNegative,
                   "V-C: penalise the held object's acceleration, per (m/s^2)^2"),
    CORNICHE_FIELD(weights, force_regularisation, kPositive,
                   "on the generator coefficients lambda (keeps the QP's Hessian definite)"),
    CORNICHE_FIELD(weights, torque_regularisation, kPositive, "on the joint torques"),
    CORNICHE_FIELD(weights, acceleration_regularisation, kPositive,
                   "on the accelerations qdd (keeps the QP's Hessian definite)"),

    CORNICHE_FIELD(gains, com_kp, kNonNegative, "CoM tracking stiffness, 1/s^2"),
    CORNICHE_FIELD(gains, com_kd, kNonNegative, "CoM tracking damping, 1/s"),
    CORNICHE_FIELD(gains, momentum_kd, kNonNegative, "angular momentum: Ldot* = -kd L, 1/s"),
    CORNICHE_FIELD(gains, momentum_from_plan, kBoolean,
                   "true: track the preview's L and Ldot; false: regulate L to zero"),
    CORNICHE_FIELD(gains, posture_kp, kNonNegative, "posture stiffness, 1/s^2"),
    CORNICHE_FIELD(gains, posture_kd, kNonNegative, "posture damping, 1/s"),
    CORNICHE_FIELD(gains, posture_on_contact_limbs, kBoolean,
                   "true: the posture task on every joint (mc_rtc); false: not on the limbs "
                   "that carry a contact or a contact target (config.hpp)"),
    CORNICHE_FIELD(gains, base_kp, kNonNegative, "base orientation stiffness, 1/s^2"),
    CORNICHE_FIELD(gains, base_kd, kNonNegative, "base orientation damping, 1/s"),
    CORNICHE_FIELD(gains, target_kp, kNonNegative, "contact targets / swing tracking stiffness"),
    CORNICHE_FIELD(gains, target_kd, kNonNegative, "contact targets / swing tracking damping"),
    CORNICHE_FIELD(gains, contact_kd, kNonNegative, "drift damping on non-sliding contacts, 1/s"),

    CORNICHE_FIELD(dampers, joint_interval, kPositive,
                   "rad: the joint-limit damper acts within this of a limit"),
    CORNICHE_FIELD(dampers, joint_safety, kNonNegative,
                   "rad: kept away from the limit (< joint_interval)"),
    CORNICHE_FIELD(dampers, joint_damping, kPositive, "1/s: joint damper gain xi"),
    CORNICHE_FIELD(dampers, velocity_limit_scale, kFraction,
                   "fraction of the URDF velocity limit used"),
    CORNICHE_FIELD(dampers, collision_interval, kPositive,
                   "m: a collision damper acts within this distance"),
    CORNICHE_FIELD(dampers, collision_safety, kNonNegative,
                   "m: distance kept between the shapes (< collision_interval)"),
    CORNICHE_FIELD(dampers, collision_damping, kPositive, "1/s: collision damper gain"),

    CORNICHE_FIELD(machine, contact_timeout, kPositive,
                   "s after the planned contact time before a move fails"),
    CORNICHE_FIELD(machine, settle_time, kNonNegative,
                   "s held after the last stance before reporting completed"),
    CORNICHE_FIELD(machine, unload_force, kNonNegative,
                   "N: a released contact counts as unloaded below this"),
    CORNICHE_FIELD(machine, approach_speed, kPositive,
                   "m/s: approach after the swing until the contact is measured"),
    CORNICHE_FIELD(machine, contact_force, kPositive,
                   "N: measured normal force above which a contact is made"),
    CORNICHE_FIELD(machine, fall_height, kNonNegative,
                   "m: the base below this over the ground is a fall"),
    CORNICHE_FIELD(machine, grasp_force, kNonNegative,
                   "N: normal force each hand presses on a held object"),
    CORNICHE_FIELD(machine, pickup_reach_time, kPositive, "s to reach the pre-grasp posture"),
    CORNICHE_FIELD(machine, grasp_time, kPositive, "s to close the hands"),
    CORNICHE_FIELD(machine, lift_height, kNonNegative, "m to lift the object above its support"),
    CORNICHE_FIELD(machine, max_qp_failures, integers(1, 1000000),
                   "consecutive QP failures before the controller reports failure"),

    CORNICHE_FIELD(replan, com_horizontal, kNonNegative,
                   "m: largest horizontal (w1, w2) offset of the start CoM from the measured one"),
    CORNICHE_FIELD(replan, com_axis, kNonNegative,
                   "m: largest offset along the preferred axis w3 of the start CoM"),
    CORNICHE_FIELD(replan, velocity_horizontal, kNonNegative,
                   "m/s: largest horizontal offset of the start CoM velocity"),
    CORNICHE_FIELD(replan, velocity_axis, kNonNegative,
                   "m/s: largest offset along w3 of the start CoM velocity"),
    CORNICHE_FIELD(replan, angular_momentum, kNonNegative,
                   "kg m^2/s: largest offset of the start angular momentum"),
    CORNICHE_FIELD(replan, reference_window, kNonNegative,
                   "s: sliding window of the CoM reference's speed (0 = one constant speed)"),
};

#undef CORNICHE_TOP
#undef CORNICHE_FIELD

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& why) {
  throw ConfigError(file, key, why);
}

std::string join(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // "200" reads as an integer to a YAML reader; the writer marks reals as reals
  if (std::isfinite(v) && s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

bool in_range(const FieldRange& r, double v) {
  return (r.min_open ? v > r.min : v >= r.min) && v <= r.max;
}

std::string value_text(const FieldValue& v) {
  if (const double* d = std::get_if<double>(&v)) return number_text(*d);
  if (const int* i = std::get_if<int>(&v)) return std::to_string(*i);
  return std::get<bool>(v) ? "true" : "false";
}

/// The first range violation of field f in c, as ConfigError(origin, prefix.key).
void check_range(const ConfigField& f, const ControllerConfig& c, const std::string& origin,
                 const std::string& prefix) {
  const FieldValue v = f.value(c);
  if (std::holds_alternative<bool>(v)) return;
  const bool integer = std::holds_alternative<int>(v);
  const double x = integer ? std::get<int>(v) : std::get<double>(v);
  if (!std::isfinite(x)) fail(origin, join(prefix, f.path()), "must be finite");
  if (!in_range(f.range, x))
    fail(origin, join(prefix, f.path()),
         "must be " + f.range.describe(integer) + " (got " + value_text(v) + ")");
}

const ConfigField* find_field(std::string_view group, std::string_view key) {
  for (const ConfigField& f : kFields)
    if (f.group == group && f.key == key) return &f;
  return nullptr;
}

bool is_group(std::string_view key) {
  for (const ConfigGroup& g : kGroups)
    if (!g.key.empty() && g.key == key) return true;
  return false;
}

/// "known: a, b, c" for the keys of `group` (the groups too at the top level).
std::string known_keys(std::string_view group) {
  std::string out = "known keys: ";
  bool first = true;
  auto add = [&](std::string_view k) {
    out += first ? "" : ", ";
    out += k;
    first = false;
  };
  for (const ConfigField& f : kFields)
    if (f.group == group) add(f.key);
  if (group.empty())
    for (const ConfigGroup& g : kGroups)
      if (!g.key.empty()) add(g.key);
  return out;
}

std::string line_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? " (line " + std::to_string(m.line + 1) + ")" : "";
}

/// Reads one scalar into field f of c; `key` is its full key path for errors.
void read_value(const ConfigField& f, const YAML::Node& n, ControllerConfig& c,
                const std::string& origin, const std::string& key) {
  FieldRef ref = f.ref(c);
  const std::string got = n.IsScalar() ? "'" + n.Scalar() + "'"
                          : n.IsNull() ? std::string("nothing")
                          : n.IsMap()  ? std::string("a map")
                                       : std::string("a list");
  const char* want = std::holds_alternative<double*>(ref) ? "a number"
                     : std::holds_alternative<int*>(ref)  ? "an integer"
                                                          : "true or false";
  if (!n.IsScalar())
    fail(origin, key, std::string("expected ") + want + ", got " + got + line_of(n));
  if (double** d = std::get_if<double*>(&ref)) {
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(origin, key, "expected a number, got " + got + line_of(n));
    }
    if (!std::isfinite(v)) fail(origin, key, "must be finite (got " + got + ")" + line_of(n));
    if (!in_range(f.range, v))
      fail(origin, key, "must be " + f.range.describe(false) + " (got " + got + ")" + line_of(n));
    **d = v;
  } else if (int** i = std::get_if<int*>(&ref)) {
    long long v = 0;
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(origin, key, "expected an integer, got " + got + line_of(n));
    }
    if (!in_range(f.range, static_cast<double>(v)))
      fail(origin, key,
           "must be " + f.range.describe(true) + " (got " + std::to_string(v) + ")" + line_of(n));
    **i = static_cast<int>(v);
  } else {
    bool v = false;
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(origin, key, "expected true or false, got " + got + line_of(n));
    }
    *std::get<bool*>(ref) = v;
  }
}

/// Applies the keys of one map (the root when group is "", else a group's map).
void read_map(const YAML::Node& map, std::string_view group, ControllerConfig& c,
              const std::string& origin, const std::string& prefix) {
  const std::string here = join(prefix, group);
  if (map.IsNull()) return;  // `weights:` with nothing under it
  if (!map.IsMap())
    fail(origin, here.empty() ? "<root>" : here, "expected a map of keys" + line_of(map));
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) fail(origin, here.empty() ? "<root>" : here, "keys must be names");
    const std::string k = kv.first.Scalar();
    const std::string key = join(here, k);
    if (!seen.insert(k).second) fail(origin, key, "duplicate key" + line_of(kv.first));
    if (group.empty() && is_group(k)) {
      read_map(kv.second, k, c, origin, prefix);
    } else if (const ConfigField* f = find_field(group, k)) {
      read_value(*f, kv.second, c, origin, key);
    } else {
      fail(origin, key, "unknown key" + line_of(kv.first) + " (" + known_keys(group) + ")");
    }
  }
}

void check_relations(const ControllerConfig& c, const std::string& origin,
                     const std::string& prefix) {
  const DamperSettings& d = c.dampers;
  if (!(d.joint_safety < d.joint_interval))
    fail(origin, join(prefix, "dampers.joint_safety"),
         "must be < dampers.joint_interval (" + number_text(d.joint_safety) +
             " >= " + number_text(d.joint_interval) + "): the damper would act inside its " +
             "safety distance");
  if (!(d.collision_safety < d.collision_interval))
    fail(origin, join(prefix, "dampers.collision_safety"),
         "must be < dampers.collision_interval (" + number_text(d.collision_safety) +
             " >= " + number_text(d.collision_interval) +
             "): the damper would act inside its safety distance");
  if (c.wbc_period_steps > c.preview_period_steps)
    fail(origin, join(prefix, "wbc_period_steps"),
         "must be <= preview_period_steps (" + std::to_string(c.wbc_period_steps) + " > " +
             std::to_string(c.preview_period_steps) +
             "): the preview replans at a whole-body step, once per preview period");
}

/// `text` as `# ...` lines of at most 100 columns, broken at spaces.
std::string comment(const std::string& text, const std::string& indent) {
  constexpr std::size_t kWidth = 100;
  std::string out, line = indent + "#";
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (line.size() + 1 + w.size() > kWidth && line.size() > indent.size() + 1) {
      out += line + "\n";
      line = indent + "#";
    }
    line += " " + w;
  }
  return out + line + "\n";
}

}  // namespace

std::string FieldRange::describe(bool integer) const {
  auto num = [integer](double v) {
    if (std::isinf(v)) return std::string("inf");
    if (integer) return std::to_string(static_cast<long long>(v));
    char buf[64];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  };
  if (integer) return "an integer in [" + num(min) + ", " + num(max) + "]";
  return std::string(min_open ? "in (" : "in [") + num(min) + ", " + num(max) +
         (std::isinf(max) ? ")" : "]");
}

std::string ConfigField::path() const {
  return join(std::string(group), key);
}

FieldValue ConfigField::value(const ControllerConfig& c) const {
  // ref() only forms a pointer to the member; nothing is written through it here
  const FieldRef r = ref(const_cast<ControllerConfig&>(c));
  return std::visit([](auto* p) { return FieldValue(*p); }, r);
}

std::span<const ConfigField> controller_config_fields() {
  return kFields;
}

std::span<const ConfigGroup> controller_config_groups() {
  return kGroups;
}

void check_controller_config(const ControllerConfig& c, const std::string& origin) {
  for (const ConfigField& f : kFields) check_range(f, c, origin, "");
  check_relations(c, origin, "");
}

namespace {

ControllerConfig apply_root(const YAML::Node& root, const std::string& origin,
                            const ControllerConfig& base, const std::string& prefix) {
  ControllerConfig c = base;
  read_map(root, "", c, origin, prefix);
  for (const ConfigField& f : kFields) check_range(f, c, origin, prefix);
  check_relations(c, origin, prefix);
  return c;
}

[[noreturn]] void fail_syntax(const std::string& origin, const std::string& key,
                              const YAML::Exception& e) {
  fail(origin, key, "YAML syntax: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
}

}  // namespace

ControllerConfig parse_controller_config(std::string_view yaml, const std::string& origin,
                                         const ControllerConfig& base, const std::string& prefix) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    fail_syntax(origin, prefix.empty() ? "<root>" : prefix, e);
  }
  return apply_root(root, origin, base, prefix);
}

std::optional<ControllerConfig> load_controller_section(const std::filesystem::path& file,
                                                        const std::string& section,
                                                        const ControllerConfig& base) {
  if (!std::filesystem::is_regular_file(file))
    fail(file.string(), "<file>", "cannot open the file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    fail_syntax(file.string(), "<root>", e);
  }
  if (!root.IsMap() || !root[section]) return std::nullopt;
  return apply_root(root[section], file.string(), base, section);
}

ControllerConfig load_controller_config(const std::filesystem::path& file,
                                        const ControllerConfig& base) {
  std::ifstream in(file);
  if (!in) fail(file.string(), "<file>", "cannot open the controller file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail(file.string(), "<file>", "read failed");
  return parse_controller_config(text.str(), file.string(), base);
}

std::string write_controller_config(const ControllerConfig& c) {
  std::ostringstream out;
  out << comment(
      "Whole-body controller configuration (control/wholebody/config.hpp), every field with "
      "its value. corniche-server --controller FILE.yaml reads such a file over the defaults: "
      "every key is optional; unknown keys, and values outside the range given in their "
      "comment, are errors. Precedence: defaults < the robot description's `controller:` "
      "section < the file < command-line flags (--wbc-period). assets/controller/README.md "
      "explains the keys.",
      "");
  for (const ConfigGroup& g : kGroups) {
    out << "\n" << comment(std::string(g.doc), "");
    const std::string indent = g.key.empty() ? "" : "  ";
    if (!g.key.empty()) out << g.key << ":\n";
    for (const ConfigField& f : kFields) {
      if (f.group != g.key) continue;
      const FieldValue v = f.value(c);
      std::string doc(f.doc);
      if (!std::holds_alternative<bool>(v))
        doc += "; " + f.range.describe(std::holds_alternative<int>(v));
      out << comment(doc, indent) << indent << f.key << ": " << value_text(v) << "\n";
    }
  }
  return out.str();
}

}  // namespace corniche::wholebody
