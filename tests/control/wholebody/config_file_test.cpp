// The controller file (control/wholebody/config_file.hpp): every key read into its member (a
// hand-written file against the same configuration set member by member in C++), the field
// table covering ControllerConfig, each error naming file, key and reason, the written file
// parsing back to the configuration it was written from, the shipped example files.
#include "control/wholebody/config_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <string>

namespace cw = corniche::wholebody;

namespace {

// Member by member, written out here (not through the table under test).
void expect_same(const cw::ControllerConfig& a, const cw::ControllerConfig& b) {
  EXPECT_EQ(a.physics_dt, b.physics_dt);
  EXPECT_EQ(a.wbc_period_steps, b.wbc_period_steps);
  EXPECT_EQ(a.preview_period_steps, b.preview_period_steps);
  EXPECT_EQ(a.internal_joint_state, b.internal_joint_state);
  EXPECT_EQ(a.eliminate_torques, b.eliminate_torques);
  const cw::TaskWeights &w = a.weights, &v = b.weights;
  EXPECT_EQ(w.com_xy, v.com_xy);
  EXPECT_EQ(w.com_z, v.com_z);
  EXPECT_EQ(w.momentum_xy, v.momentum_xy);
  EXPECT_EQ(w.lz_dot, v.lz_dot);
  EXPECT_EQ(w.posture, v.posture);
  EXPECT_EQ(w.base_orientation, v.base_orientation);
  EXPECT_EQ(w.target_position, v.target_position);
  EXPECT_EQ(w.target_orientation, v.target_orientation);
  EXPECT_EQ(w.wrist_force, v.wrist_force);
  EXPECT_EQ(w.object_com_penalty, v.object_com_penalty);
  EXPECT_EQ(w.force_regularisation, v.force_regularisation);
  EXPECT_EQ(w.torque_regularisation, v.torque_regularisation);
  EXPECT_EQ(w.acceleration_regularisation, v.acceleration_regularisation);
  const cw::TaskGains &g = a.gains, &h = b.gains;
  EXPECT_EQ(g.com_kp, h.com_kp);
  EXPECT_EQ(g.com_kd, h.com_kd);
  EXPECT_EQ(g.momentum_kd, h.momentum_kd);
  EXPECT_EQ(g.momentum_from_plan, h.momentum_from_plan);
  EXPECT_EQ(g.posture_kp, h.posture_kp);
  EXPECT_EQ(g.posture_kd, h.posture_kd);
  EXPECT_EQ(g.posture_on_contact_limbs, h.posture_on_contact_limbs);
  EXPECT_EQ(g.base_kp, h.base_kp);
  EXPECT_EQ(g.base_kd, h.base_kd);
  EXPECT_EQ(g.target_kp, h.target_kp);
  EXPECT_EQ(g.target_kd, h.target_kd);
  EXPECT_EQ(g.contact_kd, h.contact_kd);
  const cw::DamperSettings &d = a.dampers, &e = b.dampers;
  EXPECT_EQ(d.joint_interval, e.joint_interval);
  EXPECT_EQ(d.joint_safety, e.joint_safety);
  EXPECT_EQ(d.joint_damping, e.joint_damping);
  EXPECT_EQ(d.velocity_limit_scale, e.velocity_limit_scale);
  EXPECT_EQ(d.collision_interval, e.collision_interval);
  EXPECT_EQ(d.collision_safety, e.collision_safety);
  EXPECT_EQ(d.collision_damping, e.collision_damping);
  const cw::MachineSettings &m = a.machine, &n = b.machine;
  EXPECT_EQ(m.contact_timeout, n.contact_timeout);
  EXPECT_EQ(m.settle_time, n.settle_time);
  EXPECT_EQ(m.unload_force, n.unload_force);
  EXPECT_EQ(m.approach_speed, n.approach_speed);
  EXPECT_EQ(m.contact_force, n.contact_force);
  EXPECT_EQ(m.fall_height, n.fall_height);
  EXPECT_EQ(m.grasp_force, n.grasp_force);
  EXPECT_EQ(m.pickup_reach_time, n.pickup_reach_time);
  EXPECT_EQ(m.grasp_time, n.grasp_time);
  EXPECT_EQ(m.lift_height, n.lift_height);
  EXPECT_EQ(m.max_qp_failures, n.max_qp_failures);
  const cw::ReplanSettings &r = a.replan, &p = b.replan;
  EXPECT_EQ(r.com_horizontal, p.com_horizontal);
  EXPECT_EQ(r.com_axis, p.com_axis);
  EXPECT_EQ(r.velocity_horizontal, p.velocity_horizontal);
  EXPECT_EQ(r.velocity_axis, p.velocity_axis);
  EXPECT_EQ(r.angular_momentum, p.angular_momentum);
  EXPECT_EQ(r.reference_window, p.reference_window);
}

// Field by field through the table (for configurations the table itself generated).
bool same_values(const cw::ControllerConfig& a, const cw::ControllerConfig& b) {
  for (const cw::ConfigField& f : cw::controller_config_fields())
    if (f.value(a) != f.value(b)) return false;
  return a.physics_dt == b.physics_dt;
}

// The error of parsing `yaml`; fails the test if it parses.
cw::ConfigError error_of(const std::string& yaml, const cw::ControllerConfig& base = {}) {
  try {
    cw::parse_controller_config(yaml, "test.yaml", base);
  } catch (const cw::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed without error:\n" << yaml;
  return cw::ConfigError("", "", "");
}

#define EXPECT_CONFIG_ERROR(yaml, key_path, reason_part)                                  \
  do {                                                                                    \
    const cw::ConfigError e_ = error_of(yaml);                                            \
    EXPECT_EQ(e_.file(), "test.yaml");                                                    \
    EXPECT_EQ(e_.key(), key_path) << e_.what();                                           \
    EXPECT_NE(e_.reason().find(reason_part), std::string::npos) << e_.what();             \
    EXPECT_EQ(std::string(e_.what()).rfind("test.yaml: " + std::string(key_path), 0), 0u) \
        << e_.what();                                                                     \
  } while (0)

}  // namespace

TEST(ControllerConfigFile, EveryKeyIsReadIntoItsMember) {
  // every field at a value that differs from its default and from every other field's value
  // booleans: the opposite of their defaults, which other sessions may change
  const cw::ControllerConfig d0;
  auto flip = [](bool b) { return std::string(b ? "false" : "true"); };
  const std::string yaml =
      "wbc_period_steps: 4\npreview_period_steps: 60\n"
      "internal_joint_state: " +
      flip(d0.internal_joint_state) + "\n" + "eliminate_torques: " + flip(d0.eliminate_torques) +
      "\n" + R"(
weights:
  com_xy: 201.5
  com_z: 21.5
  momentum_xy: 1.25
  lz_dot: 0.75
  posture: 2.5
  base_orientation: 3.25
  target_position: 22.5
  target_orientation: 151.5
  wrist_force: 0.0025
  object_com_penalty: 6.5
  force_regularisation: 2.5e-6
  torque_regularisation: 3.5e-7
  acceleration_regularisation: 4.5e-6
gains:
  com_kp: 101.5
  com_kd: 19.5
  momentum_kd: 9.5
  momentum_from_plan: )" +
      flip(d0.gains.momentum_from_plan) + R"(
  posture_kp: 1.0
  posture_kd: 2.0
  posture_on_contact_limbs: )" +
      flip(d0.gains.posture_on_contact_limbs) + R"(
  base_kp: 26.5
  base_kd: 11.5
  target_kp: 401.5
  target_kd: 41.5
  contact_kd: 18.5
dampers:
  joint_interval: 0.15
  joint_safety: 0.02
  joint_damping: 6.5
  velocity_limit_scale: 0.9
  collision_interval: 0.06
  collision_safety: 0.005
  collision_damping: 4.5
machine:
  contact_timeout: 1.75
  settle_time: 0.25
  unload_force: 15.5
  approach_speed: 0.065
  contact_force: 24.5
  fall_height: 0.35
  grasp_force: 44.5
  pickup_reach_time: 1.6
  grasp_time: 0.45
  lift_height: 0.12
  max_qp_failures: 7
replan:
  com_horizontal: 0.0125
  com_axis: 0.0375
  velocity_horizontal: 0.0625
  velocity_axis: 0.0875
  angular_momentum: 0.5625
  reference_window: 1.25
)";
  cw::ControllerConfig want;
  want.wbc_period_steps = 4;
  want.preview_period_steps = 60;
  want.internal_joint_state = !d0.internal_joint_state;
  want.eliminate_torques = !d0.eliminate_torques;
  want.weights.com_xy = 201.5;
  want.weights.com_z = 21.5;
  want.weights.momentum_xy = 1.25;
  want.weights.lz_dot = 0.75;
  want.weights.posture = 2.5;
  want.weights.base_orientation = 3.25;
  want.weights.target_position = 22.5;
  want.weights.target_orientation = 151.5;
  want.weights.wrist_force = 0.0025;
  want.weights.object_com_penalty = 6.5;
  want.weights.force_regularisation = 2.5e-6;
  want.weights.torque_regularisation = 3.5e-7;
  want.weights.acceleration_regularisation = 4.5e-6;
  want.gains.com_kp = 101.5;
  want.gains.com_kd = 19.5;
  want.gains.momentum_kd = 9.5;
  want.gains.momentum_from_plan = !d0.gains.momentum_from_plan;
  want.gains.posture_kp = 1.0;
  want.gains.posture_kd = 2.0;
  want.gains.posture_on_contact_limbs = !d0.gains.posture_on_contact_limbs;
  want.gains.base_kp = 26.5;
  want.gains.base_kd = 11.5;
  want.gains.target_kp = 401.5;
  want.gains.target_kd = 41.5;
  want.gains.contact_kd = 18.5;
  want.dampers.joint_interval = 0.15;
  want.dampers.joint_safety = 0.02;
  want.dampers.joint_damping = 6.5;
  want.dampers.velocity_limit_scale = 0.9;
  want.dampers.collision_interval = 0.06;
  want.dampers.collision_safety = 0.005;
  want.dampers.collision_damping = 4.5;
  want.machine.contact_timeout = 1.75;
  want.machine.settle_time = 0.25;
  want.machine.unload_force = 15.5;
  want.machine.approach_speed = 0.065;
  want.machine.contact_force = 24.5;
  want.machine.fall_height = 0.35;
  want.machine.grasp_force = 44.5;
  want.machine.pickup_reach_time = 1.6;
  want.machine.grasp_time = 0.45;
  want.machine.lift_height = 0.12;
  want.machine.max_qp_failures = 7;
  want.replan.com_horizontal = 0.0125;
  want.replan.com_axis = 0.0375;
  want.replan.velocity_horizontal = 0.0625;
  want.replan.velocity_axis = 0.0875;
  want.replan.angular_momentum = 0.5625;
  want.replan.reference_window = 1.25;
  // the test's own values must all differ from the defaults, or the comparison proves nothing
  const cw::ControllerConfig defaults;
  for (const cw::ConfigField& f : cw::controller_config_fields())
    EXPECT_NE(f.value(want), f.value(defaults)) << f.path() << " is at its default in the test";

  const cw::ControllerConfig got = cw::parse_controller_config(yaml, "all_keys.yaml");
  expect_same(got, want);
}

TEST(ControllerConfigFile, TableCoversEveryMemberOfControllerConfig) {
  // Every field of the table points into a distinct member; sorted by address, the members
  // leave no hole wide enough for a double (an unlisted field) other than physics_dt, the
  // simulator's step, which the file does not set.
  cw::ControllerConfig c;
  const char* base = reinterpret_cast<const char*>(&c);
  struct Span {
    std::size_t begin, end;
    std::string name;
  };
  std::vector<Span> spans;
  std::set<std::string> paths;
  for (const cw::ConfigField& f : cw::controller_config_fields()) {
    EXPECT_TRUE(paths.insert(f.path()).second) << "duplicate key " << f.path();
    EXPECT_FALSE(f.doc.empty()) << f.path();
    const cw::FieldRef r = f.ref(c);
    const auto [p, size] = std::visit(
        [](auto* q) {
          return std::pair{reinterpret_cast<const char*>(q), sizeof(*q)};
        },
        r);
    spans.push_back(
        {static_cast<std::size_t>(p - base), static_cast<std::size_t>(p - base) + size, f.path()});
  }
  const char* dt = reinterpret_cast<const char*>(&c.physics_dt);
  spans.push_back({static_cast<std::size_t>(dt - base),
                   static_cast<std::size_t>(dt - base) + sizeof(double), "physics_dt"});
  std::sort(spans.begin(), spans.end(),
            [](const Span& a, const Span& b) { return a.begin < b.begin; });
  std::size_t at = 0;
  std::string after = "<start>";
  for (const Span& s : spans) {
    EXPECT_GE(s.begin, at) << s.name << " overlaps " << after;
    EXPECT_LT(s.begin - std::min(s.begin, at), sizeof(double))
        << "a member of ControllerConfig between " << after << " and " << s.name
        << " is not in the field table (control/wholebody/config_file.cpp)";
    at = s.end;
    after = s.name;
  }
  EXPECT_LT(sizeof(cw::ControllerConfig) - at, sizeof(double))
      << "a member of ControllerConfig after " << after << " is not in the field table";
  // each group's fields are together and the groups are the table's
  std::set<std::string_view> groups;
  for (const cw::ConfigGroup& g : cw::controller_config_groups()) groups.insert(g.key);
  for (const cw::ConfigField& f : cw::controller_config_fields())
    EXPECT_TRUE(groups.count(f.group)) << f.path();
}

TEST(ControllerConfigFile, EachKeyAloneChangesOnlyItsField) {
  // a file with one key changes that field and leaves every other at the base value
  const cw::ControllerConfig base;
  for (const cw::ConfigField& f : cw::controller_config_fields()) {
    const cw::FieldValue v = f.value(base);
    std::string text;
    if (const double* d = std::get_if<double>(&v)) {
      // inside the range: halve or grow, keep the relations (safety < interval) valid
      const bool grow = f.path().find("safety") == std::string::npos && *d < f.range.max / 2;
      text = std::to_string(grow ? *d * 1.5 + 0.125 : *d * 0.5);
    } else if (const int* i = std::get_if<int>(&v)) {
      text = std::to_string(*i + 1);
    } else {
      text = std::get<bool>(v) ? "false" : "true";
    }
    const std::string yaml =
        f.group.empty() ? std::string(f.key) + ": " + text
                        : std::string(f.group) + ":\n  " + std::string(f.key) + ": " + text + "\n";
    SCOPED_TRACE(yaml);
    const cw::ControllerConfig got = cw::parse_controller_config(yaml, "one_key.yaml", base);
    for (const cw::ConfigField& g : cw::controller_config_fields()) {
      if (&g == &f)
        EXPECT_NE(g.value(got), g.value(base)) << g.path() << " was not applied";
      else
        EXPECT_EQ(g.value(got), g.value(base)) << g.path() << " changed by " << f.path();
    }
  }
}

TEST(ControllerConfigFile, AbsentKeysKeepTheBase) {
  cw::ControllerConfig base;  // a base that differs from the defaults
  base.weights.posture = 0.5;
  base.wbc_period_steps = 3;
  for (const std::string yaml : {"", "# only a comment\n", "---\n", "weights:\n"})
    expect_same(cw::parse_controller_config(yaml, "empty.yaml", base), base);
  const cw::ControllerConfig got =
      cw::parse_controller_config("weights: {com_z: 30}\n", "flow.yaml", base);
  cw::ControllerConfig want = base;
  want.weights.com_z = 30.0;
  expect_same(got, want);
}

TEST(ControllerConfigFile, NumbersAsWritten) {
  // integers and exponents read as the reals they denote; yes/no are YAML booleans
  const cw::ControllerConfig c = cw::parse_controller_config(
      "weights: {com_xy: 300, wrist_force: 1e-3, force_regularisation: 2.0E-6}\n"
      "gains: {momentum_from_plan: yes}\neliminate_torques: no\n",
      "numbers.yaml");
  EXPECT_EQ(c.weights.com_xy, 300.0);
  EXPECT_EQ(c.weights.wrist_force, 0.001);
  EXPECT_EQ(c.weights.force_regularisation, 2e-6);
  EXPECT_TRUE(c.gains.momentum_from_plan);  // both against their defaults
  EXPECT_FALSE(c.eliminate_torques);
}

TEST(ControllerConfigFile, ErrorsNameFileKeyAndReason) {
  EXPECT_CONFIG_ERROR("weight:\n  com_xy: 1\n", "weight", "unknown key");
  EXPECT_CONFIG_ERROR("weights:\n  momentum_x: 1\n", "weights.momentum_x", "unknown key");
  EXPECT_CONFIG_ERROR("weights:\n  momentum_x: 1\n", "weights.momentum_x", "momentum_xy");
  EXPECT_CONFIG_ERROR("gains:\n  com_xy: 1\n", "gains.com_xy", "unknown key");
  EXPECT_CONFIG_ERROR("physics_dt: 0.002\n", "physics_dt", "unknown key");
  EXPECT_CONFIG_ERROR("weights:\n  momentum_xy: -1\n", "weights.momentum_xy",
                      "must be in [0, inf) (got '-1')");
  EXPECT_CONFIG_ERROR("weights:\n  momentum_xy: high\n", "weights.momentum_xy",
                      "expected a number, got 'high'");
  EXPECT_CONFIG_ERROR("weights:\n  posture: [1, 2]\n", "weights.posture",
                      "expected a number, got a list");
  EXPECT_CONFIG_ERROR("weights:\n  posture:\n", "weights.posture",
                      "expected a number, got nothing");
  EXPECT_CONFIG_ERROR("weights:\n  com_z: .nan\n", "weights.com_z", "must be finite");
  EXPECT_CONFIG_ERROR("weights:\n  com_z: .inf\n", "weights.com_z", "must be finite");
  EXPECT_CONFIG_ERROR("weights:\n  force_regularisation: 0\n", "weights.force_regularisation",
                      "must be in (0, inf)");
  EXPECT_CONFIG_ERROR("gains:\n  com_kp: -100\n", "gains.com_kp", "must be in [0, inf)");
  EXPECT_CONFIG_ERROR("gains:\n  momentum_from_plan: 2\n", "gains.momentum_from_plan",
                      "expected true or false, got '2'");
  EXPECT_CONFIG_ERROR("wbc_period_steps: 0\n", "wbc_period_steps",
                      "must be an integer in [1, 100] (got 0)");
  EXPECT_CONFIG_ERROR("wbc_period_steps: 2.5\n", "wbc_period_steps",
                      "expected an integer, got '2.5'");
  EXPECT_CONFIG_ERROR("wbc_period_steps: 99999999999999\n", "wbc_period_steps",
                      "must be an integer in [1, 100]");
  EXPECT_CONFIG_ERROR("preview_period_steps: -5\n", "preview_period_steps",
                      "must be an integer in [1, 1000]");
  EXPECT_CONFIG_ERROR("machine:\n  max_qp_failures: 0\n", "machine.max_qp_failures",
                      "must be an integer in [1, 1000000]");
  EXPECT_CONFIG_ERROR("dampers:\n  velocity_limit_scale: 1.5\n", "dampers.velocity_limit_scale",
                      "must be in (0, 1]");
  EXPECT_CONFIG_ERROR("dampers:\n  joint_safety: 0.2\n", "dampers.joint_safety",
                      "must be < dampers.joint_interval");
  EXPECT_CONFIG_ERROR("dampers:\n  collision_interval: 0.01\n", "dampers.collision_safety",
                      "must be < dampers.collision_interval");
  EXPECT_CONFIG_ERROR("wbc_period_steps: 20\npreview_period_steps: 10\n", "wbc_period_steps",
                      "must be <= preview_period_steps");
  EXPECT_CONFIG_ERROR("weights:\n  com_z: 1\n  com_z: 2\n", "weights.com_z", "duplicate key");
  EXPECT_CONFIG_ERROR("weights: 3\n", "weights", "expected a map of keys");
  EXPECT_CONFIG_ERROR("- 1\n- 2\n", "<root>", "expected a map of keys");
  EXPECT_CONFIG_ERROR("weights: {com_z: 1\n", "<root>", "YAML syntax");
  // the line of the offending value is named
  EXPECT_CONFIG_ERROR("weights:\n  com_xy: 1\n  com_z: -2\n", "weights.com_z", "(line 3)");
}

TEST(ControllerConfigFile, ErrorsInsideARobotDescriptionCarryItsPrefix) {
  try {
    cw::parse_controller_config("gains: {posture_kp: -1}\n", "jvrc1.yaml", {}, "controller");
    FAIL() << "parsed";
  } catch (const cw::ConfigError& e) {
    EXPECT_EQ(e.file(), "jvrc1.yaml");
    EXPECT_EQ(e.key(), "controller.gains.posture_kp");
  }
}

TEST(ControllerConfigFile, MissingFileIsNamed) {
  try {
    cw::load_controller_config("/nonexistent/controller.yaml");
    FAIL() << "loaded";
  } catch (const cw::ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/controller.yaml");
    EXPECT_EQ(e.key(), "<file>");
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

TEST(ControllerConfigFile, CheckNamesTheFieldOfAConfigurationBuiltInCode) {
  cw::ControllerConfig c;
  EXPECT_NO_THROW(cw::check_controller_config(c, "defaults"));
  c.wbc_period_steps = 0;
  try {
    cw::check_controller_config(c, "--wbc-period");
    FAIL() << "accepted wbc_period_steps 0";
  } catch (const cw::ConfigError& e) {
    EXPECT_EQ(e.file(), "--wbc-period");
    EXPECT_EQ(e.key(), "wbc_period_steps");
  }
  c = {};
  c.weights.posture = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(cw::check_controller_config(c, "code"), cw::ConfigError);
}

TEST(ControllerConfigFile, WrittenDefaultsParseBackToTheDefaults) {
  const cw::ControllerConfig defaults;
  const std::string text = cw::write_controller_config(defaults);
  expect_same(cw::parse_controller_config(text, "defaults.yaml", {}), defaults);
  // over a base far from the defaults too: the file sets every field
  cw::ControllerConfig other;
  other.weights.posture = 7.0;
  other.gains.momentum_from_plan = !other.gains.momentum_from_plan;
  other.machine.max_qp_failures = 3;
  other.wbc_period_steps = 9;
  expect_same(cw::parse_controller_config(text, "defaults.yaml", other), defaults);
  // every key path appears, each as `key: value` under its group, each with its comment (the
  // comments are wrapped at 100 columns)
  const std::string unwrapped = std::regex_replace(text, std::regex("\n *# "), " ");
  for (const cw::ConfigField& f : cw::controller_config_fields()) {
    const std::string line = (f.group.empty() ? "\n" : "\n  ") + std::string(f.key) + ": ";
    EXPECT_NE(text.find(line), std::string::npos) << f.path();
    EXPECT_NE(unwrapped.find(std::string(f.doc)), std::string::npos) << f.path();
  }
}

TEST(ControllerConfigFile, WrittenRandomConfigurationsRoundTripExactly) {
  // random in-range values with full 53-bit mantissas: the written text must give the same bits
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    cw::ControllerConfig c;
    for (const cw::ConfigField& f : cw::controller_config_fields()) {
      const cw::FieldRef r = f.ref(c);
      if (double* const* d = std::get_if<double*>(&r)) {
        const double hi = std::isinf(f.range.max) ? 1e3 : f.range.max;
        const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        **d = f.range.min + (hi - f.range.min) * (0.001 + 0.998 * u) * std::exp(-10.0 * u);
      } else if (int* const* i = std::get_if<int*>(&r)) {
        **i = std::uniform_int_distribution<int>(static_cast<int>(f.range.min),
                                                 static_cast<int>(f.range.max))(rng);
      } else {
        *std::get<bool*>(r) = rng() & 1u;
      }
    }
    c.dampers.joint_safety = 0.5 * c.dampers.joint_interval;
    c.dampers.collision_safety = 0.25 * c.dampers.collision_interval;
    c.wbc_period_steps = std::min(c.wbc_period_steps, c.preview_period_steps);
    ASSERT_NO_THROW(cw::check_controller_config(c, "random"));
    const std::string text = cw::write_controller_config(c);
    const cw::ControllerConfig back = cw::parse_controller_config(text, "random.yaml");
    ASSERT_TRUE(same_values(back, c)) << text;
    expect_same(back, c);
  }
}

TEST(ControllerConfigFile, ShippedControllerFilesParse) {
  const std::filesystem::path dir =
      std::filesystem::path(CORNICHE_SOURCE_DIR) / "assets" / "controller";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(cw::load_controller_config(entry.path()));
    ++n;
  }
  EXPECT_GE(n, 1) << "no example controller file in " << dir;
}

// The defaults are the paper's walking table (Section V-A: CoM x,y 200, z 20; angular momentum
// x,y 1; posture 2; target position 20, orientation 150), written out here from the paper.
// paper_posture.yaml pins the posture weight and its two task choices at those defaults, and
// posture_0_2.yaml differs from them in exactly those three keys (the former default).
TEST(ControllerConfigFile, DefaultsAreThePapersTableAndTheShippedFilesSayWhatTheyPin) {
  const cw::ControllerConfig d;
  EXPECT_EQ(d.weights.com_xy, 200.0);
  EXPECT_EQ(d.weights.com_z, 20.0);
  EXPECT_EQ(d.weights.momentum_xy, 1.0);
  EXPECT_EQ(d.weights.posture, 2.0);
  EXPECT_EQ(d.weights.target_position, 20.0);
  EXPECT_EQ(d.weights.target_orientation, 150.0);
  EXPECT_FALSE(d.gains.posture_on_contact_limbs);
  EXPECT_FALSE(d.gains.momentum_from_plan);
  const std::filesystem::path dir =
      std::filesystem::path(CORNICHE_SOURCE_DIR) / "assets" / "controller";
  expect_same(cw::load_controller_config(dir / "paper_posture.yaml"), d);
  cw::ControllerConfig old = d;
  old.weights.posture = 0.2;
  old.gains.posture_on_contact_limbs = true;
  old.gains.momentum_from_plan = true;
  expect_same(cw::load_controller_config(dir / "posture_0_2.yaml"), old);
}
