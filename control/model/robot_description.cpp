// Robot description YAML -> RobotDescription, validated key by key.
#include "control/model/robot_description.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace corniche::model {
namespace fs = std::filesystem;

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw RobotDescriptionError(file_ + ": key '" + key + "': " + why);
  }
  double number(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) fail(key, "expected a number");
    double x;
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(key, "must be finite");
    return x;
  }
  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar() || n.Scalar().empty()) fail(key, "expected a non-empty string");
    return n.Scalar();
  }
  Eigen::VectorXd vector(const YAML::Node& n, const std::string& key, int min, int max) const {
    if (!n || !n.IsSequence()) fail(key, "expected a list of numbers");
    const int k = static_cast<int>(n.size());
    if (k < min || k > max) {
      std::string why = "expected ";
      why += std::to_string(min);
      if (min != max) why += " to " + std::to_string(max);
      why += " numbers, got ";
      why += std::to_string(k);
      fail(key, why);
    }
    Eigen::VectorXd v(k);
    for (int i = 0; i < k; ++i) v(i) = number(n[i], key + "[" + std::to_string(i) + "]");
    return v;
  }
  std::map<std::string, double> numberMap(const YAML::Node& n, const std::string& key) const {
    std::map<std::string, double> out;
    if (!n) return out;
    if (!n.IsMap()) fail(key, "expected a map of joint name to number");
    for (const auto& kv : n) {
      const std::string name = kv.first.as<std::string>();
      out[name] = number(kv.second, key + "." + name);
    }
    return out;
  }
  void onlyKeys(const YAML::Node& n, const std::string& key,
                const std::set<std::string>& allowed) const {
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) fail(key.empty() ? k : key + "." + k, "unknown key");
    }
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

std::string resolve(const fs::path& base, const std::string& p) {
  const fs::path x(p);
  return (x.is_absolute() ? x : base / x).lexically_normal().string();
}

}  // namespace

const ContactSurface* RobotDescription::contact(const std::string& n) const {
  for (const auto& c : contacts)
    if (c.name == n) return &c;
  return nullptr;
}

int RobotDescription::endEffectorFrame(const std::string& role) const {
  auto it = end_effectors.find(role);
  return it == end_effectors.end() ? -1 : model.frameId(it->second);
}

std::string defaultRobotPath(const std::string& source_dir) {
  return (fs::path(source_dir) / "assets" / "robots" / "mistral.yaml").string();
}

RobotDescription loadRobotDescription(const std::string& yaml_path,
                                      const DescriptionOptions& options) {
  const std::string abs = fs::absolute(fs::path(yaml_path)).lexically_normal().string();
  const Reader r(abs);
  YAML::Node root;
  try {
    root = YAML::LoadFile(abs);
  } catch (const YAML::Exception& e) {
    throw RobotDescriptionError(abs + ": " + e.what());
  }
  if (!root.IsMap()) throw RobotDescriptionError(abs + ": expected a map at the top level");
  // `controller:` holds robot-specific controller settings; control/wholebody/config_file reads
  // and validates it (load_controller_section), the model ignores it.
  r.onlyKeys(root, "",
             {"name", "urdf", "package_dirs", "frames", "locked_joints", "contacts",
              "end_effectors", "half_sitting", "gains", "torque_limits", "velocity_limits",
              "rotor_inertia", "collisions", "controller"});
  const fs::path base = fs::path(abs).parent_path();

  RobotDescription d;
  d.yaml_path = abs;
  d.name = r.string(root["name"], "name");
  d.urdf_path = resolve(base, r.string(root["urdf"], "urdf"));
  if (!fs::is_regular_file(d.urdf_path)) r.fail("urdf", "file '" + d.urdf_path + "' not found");

  UrdfOptions uo;
  uo.check_mesh_files = options.check_mesh_files;
  if (const auto n = root["package_dirs"]) {
    if (!n.IsSequence()) r.fail("package_dirs", "expected a list of directories");
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string key = "package_dirs[" + std::to_string(i) + "]";
      const std::string dir = resolve(base, r.string(n[i], key));
      if (!fs::is_directory(dir)) r.fail(key, "directory '" + dir + "' not found");
      d.package_dirs.push_back(dir);
    }
  }
  uo.package_dirs = d.package_dirs;
  if (const auto n = root["frames"]) {
    if (!n.IsSequence()) r.fail("frames", "expected a list");
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string key = "frames[" + std::to_string(i) + "]";
      r.onlyKeys(n[i], key, {"name", "parent", "xyz", "rpy"});
      ExtraFrame f;
      f.name = r.string(n[i]["name"], key + ".name");
      f.parent = r.string(n[i]["parent"], key + ".parent");
      const Eigen::Vector3d xyz = n[i]["xyz"]
                                      ? Eigen::Vector3d(r.vector(n[i]["xyz"], key + ".xyz", 3, 3))
                                      : Eigen::Vector3d::Zero();
      const Eigen::Vector3d rpy = n[i]["rpy"]
                                      ? Eigen::Vector3d(r.vector(n[i]["rpy"], key + ".rpy", 3, 3))
                                      : Eigen::Vector3d::Zero();
      f.X_parent_frame = SE3::fromXyzRpy(xyz, rpy);
      uo.extra_frames.push_back(f);
    }
  }
  uo.locked_joints = r.numberMap(root["locked_joints"], "locked_joints");
  uo.effort_limits = r.numberMap(root["torque_limits"], "torque_limits");
  uo.velocity_limits = r.numberMap(root["velocity_limits"], "velocity_limits");
  const auto rotor = r.numberMap(root["rotor_inertia"], "rotor_inertia");
  for (const auto& [name, value] : rotor)
    if (value < 0.0) r.fail("rotor_inertia." + name, "must be >= 0");
  if (options.apply_rotor_inertia) uo.armature = rotor;

  try {
    d.model = loadUrdf(d.urdf_path, uo);
  } catch (const ModelError& e) {
    throw RobotDescriptionError(abs + ": " + e.what());
  }
  const Model& m = d.model;
  auto checkJoint = [&](const std::string& key, const std::string& name) {
    if (m.jointId(name) < 0) r.fail(key + "." + name, "no such actuated joint in the model");
  };
  for (const auto& [name, v] : rotor) checkJoint("rotor_inertia", name);
  d.rotor_inertia = Eigen::VectorXd::Zero(m.nj);
  for (const auto& [name, v] : rotor) d.rotor_inertia(m.jointId(name)) = v;

  // Contacts.
  const auto contacts = root["contacts"];
  if (!contacts || !contacts.IsSequence() || contacts.size() == 0)
    r.fail("contacts", "expected a non-empty list of contact surfaces");
  for (size_t i = 0; i < contacts.size(); ++i) {
    const auto n = contacts[i];
    std::string key = "contacts[" + std::to_string(i) + "]";
    r.onlyKeys(n, key, {"name", "frame", "vertices", "friction"});
    ContactSurface c;
    c.name = r.string(n["name"], key + ".name");
    key = "contacts." + c.name;
    if (d.contact(c.name)) r.fail(key, "duplicate contact name");
    c.frame = r.string(n["frame"], key + ".frame");
    c.frame_id = m.frameId(c.frame);
    if (c.frame_id < 0) r.fail(key + ".frame", "unknown frame '" + c.frame + "'");
    c.friction = r.number(n["friction"], key + ".friction");
    if (!(c.friction > 0.0)) r.fail(key + ".friction", "must be > 0");
    const auto verts = n["vertices"];
    if (!verts || !verts.IsSequence() || verts.size() < 3)
      r.fail(key + ".vertices", "expected at least 3 vertices");
    for (size_t k = 0; k < verts.size(); ++k) {
      const Eigen::VectorXd x =
          r.vector(verts[k], key + ".vertices[" + std::to_string(k) + "]", 2, 3);
      c.vertices.emplace_back(x(0), x(1), x.size() == 3 ? x(2) : 0.0);
    }
    // Counter-clockwise about z and convex: every consecutive cross product positive.
    const size_t nvtx = c.vertices.size();
    for (size_t k = 0; k < nvtx; ++k) {
      const Eigen::Vector3d a = c.vertices[(k + 1) % nvtx] - c.vertices[k];
      const Eigen::Vector3d b = c.vertices[(k + 2) % nvtx] - c.vertices[(k + 1) % nvtx];
      if (a.x() * b.y() - a.y() * b.x() <= 0.0)
        r.fail(key + ".vertices", "polygon must be convex and counter-clockwise about z");
    }
    d.contacts.push_back(std::move(c));
  }

  // End effectors.
  const auto ee = root["end_effectors"];
  if (!ee || !ee.IsMap()) r.fail("end_effectors", "expected a map of role to frame");
  for (const auto& kv : ee) {
    const std::string role = kv.first.as<std::string>();
    const std::string frame = r.string(kv.second, "end_effectors." + role);
    if (m.frameId(frame) < 0) r.fail("end_effectors." + role, "unknown frame '" + frame + "'");
    d.end_effectors[role] = frame;
  }
  for (const char* role : {"left_foot", "right_foot"})
    if (!d.end_effectors.count(role)) r.fail(std::string("end_effectors.") + role, "missing");

  // Half-sitting.
  const auto hs = root["half_sitting"];
  if (!hs || !hs.IsMap()) r.fail("half_sitting", "expected a map");
  r.onlyKeys(hs, "half_sitting", {"base_position", "base_orientation", "joints"});
  d.q_half_sitting = m.neutralConfiguration();
  for (int j = 0; j < m.nj; ++j)
    if (m.q_lower(j) <= 0.0 && m.q_upper(j) >= 0.0) d.q_half_sitting(7 + j) = 0.0;
  d.q_half_sitting.head<3>() = r.vector(hs["base_position"], "half_sitting.base_position", 3, 3);
  if (hs["base_orientation"]) {
    Eigen::Vector4d quat = r.vector(hs["base_orientation"], "half_sitting.base_orientation", 4, 4);
    if (quat.norm() < 1e-9) r.fail("half_sitting.base_orientation", "zero quaternion");
    d.q_half_sitting.segment<4>(3) = quat.normalized();
  }
  for (const auto& [name, value] : r.numberMap(hs["joints"], "half_sitting.joints")) {
    const int j = m.jointId(name);
    if (j < 0) r.fail("half_sitting.joints." + name, "no such actuated joint in the model");
    if (value < m.q_lower(j) || value > m.q_upper(j))
      r.fail("half_sitting.joints." + name, "outside the joint limits");
    d.q_half_sitting(7 + j) = value;
  }

  // Gains.
  const auto gains = root["gains"];
  if (!gains || !gains.IsMap()) r.fail("gains", "expected a map with 'default'");
  r.onlyKeys(gains, "gains", {"default", "joints"});
  auto readGains = [&](const YAML::Node& n, const std::string& key) {
    if (!n || !n.IsMap()) r.fail(key, "expected {kp: .., kd: ..}");
    r.onlyKeys(n, key, {"kp", "kd"});
    JointGains g{r.number(n["kp"], key + ".kp"), r.number(n["kd"], key + ".kd")};
    if (g.kp < 0.0 || g.kd < 0.0) r.fail(key, "gains must be >= 0");
    return g;
  };
  d.gains.assign(m.nj, readGains(gains["default"], "gains.default"));
  if (const auto gj = gains["joints"]) {
    if (!gj.IsMap()) r.fail("gains.joints", "expected a map of joint name to gains");
    for (const auto& kv : gj) {
      const std::string name = kv.first.as<std::string>();
      checkJoint("gains.joints", name);
      d.gains[m.jointId(name)] = readGains(kv.second, "gains.joints." + name);
    }
  }

  // Collision pairs: URDF links that carry at least one primitive collision geometry.
  if (const auto col = root["collisions"]) {
    if (!col.IsMap()) r.fail("collisions", "expected a map with 'self' and/or 'environment'");
    r.onlyKeys(col, "collisions", {"self", "environment"});
    auto checkLink = [&](const YAML::Node& n, const std::string& key) {
      const std::string link = r.string(n, key);
      const int f = m.frameId(link);
      if (f < 0 || m.frames[static_cast<std::size_t>(f)].type == Frame::Type::Extra)
        r.fail(key, "unknown link '" + link + "'");
      bool primitive = false;
      for (const Body& b : m.bodies)
        for (const Geometry& g : b.collisions)
          primitive = primitive || (g.link == link && g.type != Geometry::Type::Mesh);
      if (!primitive)
        r.fail(key, "link '" + link + "' has no box/cylinder/sphere collision geometry");
      return link;
    };
    if (const auto self = col["self"]) {
      if (!self.IsSequence()) r.fail("collisions.self", "expected a list of {a: link, b: link}");
      for (size_t i = 0; i < self.size(); ++i) {
        const std::string key = "collisions.self[" + std::to_string(i) + "]";
        if (!self[i].IsMap()) r.fail(key, "expected {a: link, b: link}");
        r.onlyKeys(self[i], key, {"a", "b"});
        SelfCollisionPair p{checkLink(self[i]["a"], key + ".a"),
                            checkLink(self[i]["b"], key + ".b")};
        if (p.a == p.b) r.fail(key, "a link cannot collide with itself");
        d.collisions.self.push_back(p);
      }
    }
    if (const auto env = col["environment"]) {
      if (!env.IsSequence()) r.fail("collisions.environment", "expected a list of links");
      for (size_t i = 0; i < env.size(); ++i)
        d.collisions.environment.push_back(
            checkLink(env[i], "collisions.environment[" + std::to_string(i) + "]"));
    }
  }
  return d;
}

}  // namespace corniche::model
