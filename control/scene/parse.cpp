// Scene YAML → Scene. Each section has its own reader; every map is closed with finish(), so a
// misspelt key is an error rather than a silently ignored default.
#include "control/scene/parse.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "control/scene/walk.hpp"
#include "control/scene/yaml_reader.hpp"

#ifndef CORNICHE_REPO_DIR
#define CORNICHE_REPO_DIR "."
#endif

namespace corniche::scene {

SceneError::SceneError(std::string file, std::string key, std::string reason)
    : std::runtime_error(file + ": " + key + ": " + reason),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

namespace detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond rpy_to_quaternion(const Eigen::Vector3d& rpy) {
  // URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
  return Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
}

Eigen::Quaterniond read_orientation(MapReader& m) {
  const int given = int(m.has("rpy")) + int(m.has("rpy_deg")) + int(m.has("quaternion"));
  if (given > 1) fail(m.file(), m.path("rpy"), "give only one of rpy, rpy_deg, quaternion");
  if (m.has("rpy")) return rpy_to_quaternion(m.numbers("rpy", 3));
  if (m.has("rpy_deg")) return rpy_to_quaternion(m.numbers("rpy_deg", 3) * kDeg);
  if (m.has("quaternion")) {
    const Eigen::Vector4d wxyz = m.numbers("quaternion", 4);
    const double norm = wxyz.norm();
    if (std::abs(norm - 1.0) > 1e-3)
      fail(m.file(), m.path("quaternion"),
           "quaternion [w, x, y, z] must have unit norm (norm is " + std::to_string(norm) + ")");
    return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized();
  }
  return Eigen::Quaterniond::Identity();
}

double positive(MapReader& m, const std::string& key) {
  const double v = m.number(key);
  if (!(v > 0.0)) fail(m.file(), m.path(key), "must be > 0 (got " + std::to_string(v) + ")");
  return v;
}

double friction_or(MapReader& m, double fallback) {
  const double mu = m.number_or("friction", fallback);
  if (mu < 0.0) fail(m.file(), m.path("friction"), "friction must be >= 0");
  return mu;
}

Eigen::Vector3d positive_size(MapReader& m, const std::string& key, int n) {
  Eigen::VectorXd s = m.numbers(key, n);
  for (int i = 0; i < n; ++i)
    if (!(s[i] > 0.0))
      fail(m.file(), m.path(key) + "[" + std::to_string(i) + "]", "size must be > 0");
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  out.head(n) = s;
  return out;
}

Terrain read_terrain(const YAML::Node& node, const std::string& file, const std::string& key) {
  MapReader m(node, file, key);
  Terrain t;
  t.name = m.text("name");
  const std::string type = m.text("type");
  t.friction = friction_or(m, 1.0);
  if (type == "plane") {
    t.kind = TerrainKind::Plane;
    t.pose.position =
        m.has("position") ? Eigen::Vector3d(m.numbers("position", 3)) : Eigen::Vector3d::Zero();
    t.pose.orientation = read_orientation(m);
  } else if (type == "box") {
    t.kind = TerrainKind::Box;
    t.pose.position = m.numbers("position", 3);
    t.pose.orientation = read_orientation(m);
    t.size = positive_size(m, "size", 3);
  } else if (type == "step") {
    // Written by its top: an upright box from `bottom` to `height` under a footprint.
    t.kind = TerrainKind::Step;
    const Eigen::Vector2d xy = m.numbers("position", 2);
    const Eigen::Vector3d footprint = positive_size(m, "size", 2);
    const double top = m.number("height");
    const double bottom = m.number_or("bottom", 0.0);
    if (!(top > bottom)) fail(file, m.path("height"), "height must be above bottom");
    const double yaw = m.number_or("yaw_deg", 0.0) * kDeg;
    t.pose.position = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * (top + bottom));
    t.pose.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    t.size = Eigen::Vector3d(footprint.x(), footprint.y(), top - bottom);
  } else if (type == "slope") {
    // Written as a ramp: `start` is the middle of the lower edge of the top surface, the top
    // surface rises along the heading `yaw_deg` at `angle_deg` over `length` (along the surface).
    t.kind = TerrainKind::Slope;
    const Eigen::Vector3d start = m.numbers("start", 3);
    const double length = positive(m, "length");
    const double width = positive(m, "width");
    const double angle = m.number("angle_deg") * kDeg;
    if (std::abs(angle) >= 0.5 * std::numbers::pi)
      fail(file, m.path("angle_deg"), "slope angle must be within (-90, 90) degrees");
    const double yaw = m.number_or("yaw_deg", 0.0) * kDeg;
    const double thickness = m.has("thickness") ? positive(m, "thickness") : 0.1;
    // Ry(-angle) turns local +x upward.
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitY()));
    const Eigen::Vector3d along = q * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d normal = q * Eigen::Vector3d::UnitZ();
    t.pose.orientation = q;
    t.pose.position = start + 0.5 * length * along - 0.5 * thickness * normal;
    t.size = Eigen::Vector3d(length, width, thickness);
  } else {
    fail(file, m.path("type"), "unknown terrain type '" + type + "' (plane, box, step, slope)");
  }
  m.finish();
  return t;
}

Object read_object(const YAML::Node& node, const std::string& file, const std::string& key) {
  MapReader m(node, file, key);
  Object o;
  o.name = m.text("name");
  o.size = positive_size(m, "size", 3);
  o.mass = positive(m, "mass");
  o.friction = friction_or(m, 1.0);
  o.pose.position = m.numbers("position", 3);
  o.pose.orientation = read_orientation(m);
  o.pickable = m.flag_or("pickable", true);
  m.finish();
  return o;
}

std::filesystem::path resolve_file(const std::string& file, const std::string& key,
                                   const std::string& written,
                                   const std::filesystem::path& base_dir) {
  namespace fs = std::filesystem;
  const fs::path p(written);
  std::vector<fs::path> tried;
  if (p.is_absolute()) {
    tried.push_back(p);
  } else {
    tried.push_back(base_dir / p);
    tried.push_back(fs::path(CORNICHE_REPO_DIR) / p);
  }
  for (const auto& c : tried)
    if (fs::is_regular_file(c)) return fs::weakly_canonical(c);
  std::string where;
  for (const auto& c : tried) where += (where.empty() ? "" : ", ") + c.string();
  fail(file, key, "file not found: '" + written + "' (looked at " + where + ")");
}

RobotInit read_robot(const YAML::Node* node, const std::string& file,
                     const std::filesystem::path& base_dir) {
  RobotInit r;
  std::string description = "assets/robots/mistral.yaml";
  if (node == nullptr) {
    r.description_file = resolve_file(file, "robot.description", description, base_dir);
    return r;
  }
  MapReader m(*node, file, "robot");
  description = m.text_or("description", description);
  r.description_file = resolve_file(file, m.path("description"), description, base_dir);
  if (m.has("base")) {
    MapReader b(m.child("base"), file, m.path("base"));
    if (b.has("position")) {
      const Eigen::VectorXd p = b.numbers_of("position", 2, 3);
      r.base.position.head<2>() = p.head<2>();
      r.base_height_from_ground = p.size() == 2;
      if (p.size() == 3) r.base.position.z() = p[2];
    }
    r.base.orientation = read_orientation(b);
    b.finish();
  }
  if (m.has("joints")) {
    const YAML::Node j = m.child("joints");
    if (!j.IsMap()) fail(file, m.path("joints"), "expected a map joint_name: position");
    for (const auto& kv : j) {
      const std::string name = kv.first.Scalar();
      const std::string key = m.path("joints") + "." + name;
      for (const auto& prev : r.joints)
        if (prev.joint == name) fail(file, key, "joint given twice");
      r.joints.push_back({name, scalar_number(kv.second, file, key)});
    }
  }
  m.finish();
  return r;
}

Contact read_contact(const YAML::Node& node, const std::string& file, const std::string& key) {
  MapReader m(node, file, key);
  Contact c;
  c.robot_surface = m.text("robot");
  c.environment_surface = m.text("surface");
  c.pose.position = m.numbers("position", 3);
  c.pose.orientation = read_orientation(m);
  if (m.has("friction")) c.friction = friction_or(m, 0.0);
  m.finish();
  return c;
}

Stance read_stance(const YAML::Node& node, const std::string& file, const std::string& key) {
  MapReader m(node, file, key);
  Stance s;
  s.key = key;
  const YAML::Node contacts = m.child("contacts");
  if (!contacts.IsSequence() || contacts.size() == 0)
    fail(file, m.path("contacts"), "expected a non-empty list of contacts");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string ck = m.path("contacts") + "[" + std::to_string(i) + "]";
    s.contacts.push_back(read_contact(contacts[i], file, ck));
    for (std::size_t j = 0; j + 1 < s.contacts.size(); ++j)
      if (s.contacts[j].robot_surface == s.contacts.back().robot_surface)
        fail(file, ck + ".robot",
             "robot surface '" + s.contacts.back().robot_surface + "' used twice in one stance");
  }
  if (m.has("com")) s.com = Eigen::Vector3d(m.numbers("com", 3));
  if (m.has("duration")) s.duration = positive(m, "duration");
  s.label = m.text_or("label", "");
  m.finish();
  return s;
}

void check_surfaces(const Scene& scene, const std::string& file) {
  for (const Stance& s : scene.stances)
    for (std::size_t i = 0; i < s.contacts.size(); ++i)
      if (!scene.has_surface(s.contacts[i].environment_surface))
        fail(file, s.key + ".contacts[" + std::to_string(i) + "].surface",
             "no terrain or object named '" + s.contacts[i].environment_surface + "'");
}

}  // namespace
}  // namespace detail

Scene parse_scene(const std::string& yaml_text, const std::string& file_label,
                  const std::filesystem::path& base_dir) {
  using namespace detail;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(file_label, "line " + std::to_string(e.mark.line + 1), "YAML syntax: " + e.msg);
  }
  if (!root || root.IsNull()) fail(file_label, "<root>", "empty scene file");
  MapReader m(root, file_label, "");
  Scene scene;
  scene.name = m.text_or("name", std::filesystem::path(file_label).stem().string());
  if (m.has("gravity")) scene.gravity = m.numbers("gravity", 3);

  auto each = [&](const std::string& key, auto&& fn) {
    if (!m.has(key)) return;
    const YAML::Node list = m.child(key);
    if (!list.IsSequence()) fail(file_label, key, "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i) fn(list[i], key + "[" + std::to_string(i) + "]");
  };
  auto check_unique = [&](const std::string& name, const std::string& key) {
    if (scene.has_surface(name))
      fail(file_label, key + ".name", "name '" + name + "' is used twice");
  };
  each("terrain", [&](const YAML::Node& n, const std::string& key) {
    Terrain t = read_terrain(n, file_label, key);
    check_unique(t.name, key);
    scene.terrain.push_back(std::move(t));
  });
  each("objects", [&](const YAML::Node& n, const std::string& key) {
    Object o = read_object(n, file_label, key);
    check_unique(o.name, key);
    scene.objects.push_back(std::move(o));
  });
  if (m.has("robot")) {
    const YAML::Node r = m.child("robot");
    scene.robot = read_robot(&r, file_label, base_dir);
  } else {
    scene.robot = read_robot(nullptr, file_label, base_dir);
  }
  each("stances", [&](const YAML::Node& n, const std::string& key) {
    if (n.IsMap() && n["walk"]) {
      MapReader w(n, file_label, key);
      expand_walk(w.child("walk"), file_label, w.path("walk"), scene);
      w.finish();
    } else {
      scene.stances.push_back(read_stance(n, file_label, key));
    }
  });
  m.finish();
  check_surfaces(scene, file_label);
  return scene;
}

Scene load_scene(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) detail::fail(file.string(), "<file>", "cannot open scene file");
  std::stringstream text;
  text << in.rdbuf();
  Scene s = parse_scene(text.str(), file.string(), file.parent_path());
  s.file = file;
  return s;
}

void check_robot_surfaces(const Scene& scene, const std::vector<std::string>& robot_surfaces) {
  const std::string file = scene.file.empty() ? scene.name : scene.file.string();
  for (const Stance& s : scene.stances)
    for (std::size_t i = 0; i < s.contacts.size(); ++i) {
      bool known = false;
      for (const auto& r : robot_surfaces) known = known || r == s.contacts[i].robot_surface;
      if (!known)
        detail::fail(file, s.key + ".contacts[" + std::to_string(i) + "].robot",
                     "the robot has no surface named '" + s.contacts[i].robot_surface + "'");
    }
}

const Terrain* Scene::find_terrain(const std::string& n) const {
  for (const auto& t : terrain)
    if (t.name == n) return &t;
  return nullptr;
}

const Object* Scene::find_object(const std::string& n) const {
  for (const auto& o : objects)
    if (o.name == n) return &o;
  return nullptr;
}

}  // namespace corniche::scene
