// URDF -> Model: traversal, fixed-joint merging, validation (see urdf.hpp for the handling).
#include "control/model/urdf.hpp"

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>

namespace corniche::model {
namespace fs = std::filesystem;

namespace {

bool finite(double x) {
  return std::isfinite(x);
}

// The <name> of the package.xml in `dir`, or "".
std::string packageName(const fs::path& dir) {
  std::ifstream in(dir / "package.xml");
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  static const std::regex re("<name>\\s*([^<\\s]+)\\s*</name>");
  std::smatch m;
  const std::string s = ss.str();
  return std::regex_search(s, m, re) ? m[1].str() : "";
}

class Builder {
 public:
  Builder(std::string path, const UrdfOptions& options) : path_(std::move(path)), opt_(options) {}

  Model build() {
    std::ifstream in(path_);
    if (!in) fail("cannot open the file");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string xml = ss.str();
    urdf_ = urdf::parseURDF(xml);
    if (!urdf_) fail("urdfdom could not parse it (its message is printed above)");
    recordDocumentOrder(xml);
    model_.name = urdf_->getName();
    model_.urdf_path = fs::absolute(fs::path(path_)).lexically_normal().string();
    urdf_dir_ = fs::path(model_.urdf_path).parent_path().string();
    checkNames();

    Body base;
    base.name = urdf_->getRoot()->name;
    base.joint_type = JointType::FreeFlyer;
    model_.bodies.push_back(base);
    visit(urdf_->getRoot(), 0, SE3::Identity());

    finish();
    addExtraFrames();
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw ModelError(path_ + ": " + why); }

  // Joint order as written in the file (urdfdom keeps joints in a name-sorted map).
  void recordDocumentOrder(const std::string& xml) {
    static const std::regex re("<joint\\s[^>]*name\\s*=\\s*\"([^\"]+)\"");
    int k = 0;
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), re); it != std::sregex_iterator();
         ++it)
      order_.emplace((*it)[1].str(), k++);
  }
  int order(const std::string& joint) const {
    auto it = order_.find(joint);
    return it == order_.end() ? 1 << 30 : it->second;
  }

  void checkNames() const {
    auto check = [&](const std::map<std::string, double>& m, const char* what) {
      for (const auto& [name, value] : m) {
        auto j = urdf_->getJoint(name);
        const std::string key = std::string(what) + "." + name;
        if (!j) fail(key + ": no such joint in the URDF");
        if (j->type == urdf::Joint::FIXED) fail(key + ": the joint is fixed");
        if (!finite(value)) fail(key + ": value is not finite");
      }
    };
    check(opt_.locked_joints, "locked_joints");
    check(opt_.effort_limits, "torque_limits");
    check(opt_.velocity_limits, "velocity_limits");
    check(opt_.armature, "rotor_inertia");
    for (const auto& [name, j] : urdf_->joints_) {
      if (j->mimic && !urdf_->getJoint(j->mimic->joint_name))
        fail("joint '" + name + "' mimics unknown joint '" + j->mimic->joint_name + "'");
    }
  }

  SE3 pose(const urdf::Pose& P, const std::string& where) const {
    const auto& t = P.position;
    const auto& r = P.rotation;
    for (double x : {t.x, t.y, t.z, r.x, r.y, r.z, r.w})
      if (!finite(x)) fail(where + ": origin has a non-finite number");
    SE3 X;
    X.p = Eigen::Vector3d(t.x, t.y, t.z);
    Eigen::Quaterniond quat(r.w, r.x, r.y, r.z);
    if (quat.norm() < 1e-9) fail(where + ": origin rotation is degenerate");
    X.R = quat.normalized().toRotationMatrix();
    return X;
  }

  Inertia linkInertia(const urdf::Link& link) const {
    if (!link.inertial) return Inertia::Zero();
    const auto& in = *link.inertial;
    const std::string where = "link '" + link.name + "'";
    for (double x : {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
      if (!finite(x)) fail(where + ": inertial has a non-finite number");
    if (in.mass < 0.0) fail(where + ": negative mass " + std::to_string(in.mass));
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (in.mass == 0.0 && I.norm() > 0.0) fail(where + ": rotational inertia without mass");
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    const double tol = 1e-9 * std::max(1.0, l.cwiseAbs().maxCoeff());
    if (l.minCoeff() < -tol) fail(where + ": rotational inertia is not positive semidefinite");
    if (l(0) + l(1) < l(2) - tol) fail(where + ": principal moments break the triangle inequality");
    const SE3 X = pose(in.origin, where + " inertial");
    return Inertia::fromMassComInertia(in.mass, X.p, X.R * I * X.R.transpose());
  }

  Geometry geometry(const urdf::Geometry& g, const SE3& X_body_geom, const std::string& name,
                    const std::string& link, int body) const {
    Geometry out;
    out.name = name;
    out.link = link;
    out.body = body;
    out.X_body_geometry = X_body_geom;
    const std::string where = "link '" + link + "' geometry '" + name + "'";
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        out.type = Geometry::Type::Box;
        out.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        if (!out.size.allFinite() || (out.size.array() <= 0.0).any())
          fail(where + ": box sizes must be positive");
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        out.type = Geometry::Type::Cylinder;
        out.radius = c.radius;
        out.length = c.length;
        if (!(c.radius > 0.0 && c.length > 0.0 && finite(c.radius) && finite(c.length)))
          fail(where + ": cylinder radius and length must be positive");
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& s = static_cast<const urdf::Sphere&>(g);
        out.type = Geometry::Type::Sphere;
        out.radius = s.radius;
        if (!(s.radius > 0.0 && finite(s.radius))) fail(where + ": sphere radius must be positive");
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        out.type = Geometry::Type::Mesh;
        out.mesh_uri = m.filename;
        out.scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
        if (!out.scale.allFinite()) fail(where + ": mesh scale is not finite");
        out.mesh_path = resolveMeshPath(m.filename, urdf_dir_, opt_.package_dirs);
        if (out.mesh_path.empty()) {
          if (opt_.check_mesh_files)
            fail(where + ": mesh '" + m.filename +
                 "' not found (package:// is searched in package_dirs, then in the ancestors "
                 "of the URDF)");
          out.mesh_path = m.filename;
        }
        break;
      }
    }
    return out;
  }

  void addGeometry(const urdf::Link& link, int b, const SE3& X_body_link) {
    Body& body = model_.bodies[b];
    for (size_t k = 0; k < link.visual_array.size(); ++k) {
      const auto& v = *link.visual_array[k];
      if (!v.geometry) continue;
      const std::string name = v.name.empty() ? link.name + "/visual" + std::to_string(k) : v.name;
      Geometry g = geometry(*v.geometry, X_body_link * pose(v.origin, "link '" + link.name + "'"),
                            name, link.name, b);
      if (v.material) {
        const auto& c = v.material->color;
        g.rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
        g.has_color = true;
      }
      body.visuals.push_back(std::move(g));
    }
    for (size_t k = 0; k < link.collision_array.size(); ++k) {
      const auto& c = *link.collision_array[k];
      if (!c.geometry) continue;
      const std::string name =
          c.name.empty() ? link.name + "/collision" + std::to_string(k) : c.name;
      body.collisions.push_back(geometry(*c.geometry,
                                         X_body_link * pose(c.origin, "link '" + link.name + "'"),
                                         name, link.name, b));
    }
  }

  // Position at which a non-fixed joint is frozen, if it is.
  bool lockedAt(const urdf::Joint& j, double& value) {
    if (auto it = opt_.locked_joints.find(j.name); it != opt_.locked_joints.end()) {
      value = it->second;
      model_.warnings.push_back("joint '" + j.name + "' locked at " + std::to_string(value) +
                                " as requested");
      return true;
    }
    if (j.mimic) {
      value = j.mimic->offset;
      model_.warnings.push_back("mimic joint '" + j.name + "' (follows '" + j.mimic->joint_name +
                                "') is locked at its offset " + std::to_string(value));
      return true;
    }
    return false;
  }

  Eigen::Vector3d axis(const urdf::Joint& j) const {
    Eigen::Vector3d a(j.axis.x, j.axis.y, j.axis.z);
    if (!a.allFinite()) fail("joint '" + j.name + "': axis is not finite");
    if (a.norm() < 1e-9) fail("joint '" + j.name + "': axis is zero");
    return a.normalized();
  }

  SE3 jointMotion(const urdf::Joint& j, double q) const {
    SE3 X;
    if (j.type == urdf::Joint::PRISMATIC)
      X.p = axis(j) * q;
    else if (j.type != urdf::Joint::FIXED)
      X.R = axisRotation(axis(j), q);
    return X;
  }

  void visit(const urdf::LinkConstSharedPtr& link, int b, const SE3& X_body_link) {
    Frame f;
    f.name = link->name;
    f.type = X_body_link.p.isZero(0.0) && X_body_link.R.isIdentity(0.0) &&
                     model_.bodies[b].name == link->name
                 ? Frame::Type::Body
                 : Frame::Type::Link;
    f.body = b;
    f.X_body_frame = X_body_link;
    model_.frames.push_back(f);
    model_.bodies[b].inertia += X_body_link.act(linkInertia(*link));
    addGeometry(*link, b, X_body_link);

    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::stable_sort(children.begin(), children.end(),
                     [&](const auto& a, const auto& c) { return order(a->name) < order(c->name); });
    for (const auto& j : children) {
      const auto child = urdf_->getLink(j->child_link_name);
      const std::string where = "joint '" + j->name + "'";
      const SE3 X_link_joint = pose(j->parent_to_joint_origin_transform, where);
      if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR ||
          j->type == urdf::Joint::UNKNOWN)
        fail(where + ": floating, planar and unknown joint types are not supported");
      double lock = 0.0;
      if (j->type == urdf::Joint::FIXED || lockedAt(*j, lock)) {
        if (j->type != urdf::Joint::FIXED) model_.locked_joints.push_back(j->name);
        visit(child, b, X_body_link * X_link_joint * jointMotion(*j, lock));
        continue;
      }
      Body body;
      body.name = child->name;
      body.parent = b;
      body.joint_name = j->name;
      body.joint_type = j->type == urdf::Joint::PRISMATIC  ? JointType::Prismatic
                        : j->type == urdf::Joint::REVOLUTE ? JointType::Revolute
                                                           : JointType::Continuous;
      body.axis = axis(*j);
      body.X_parent_joint = X_body_link * X_link_joint;
      body.limits = limits(*j);
      if (j->dynamics) {
        body.damping = j->dynamics->damping;
        body.friction = j->dynamics->friction;
        if (!finite(body.damping) || !finite(body.friction))
          fail(where + ": dynamics has a non-finite number");
      }
      if (auto it = opt_.armature.find(j->name); it != opt_.armature.end()) {
        if (it->second < 0.0) fail("rotor inertia of '" + j->name + "' is negative");
        body.armature = it->second;
      }
      model_.bodies.push_back(std::move(body));
      visit(child, static_cast<int>(model_.bodies.size()) - 1, SE3::Identity());
    }
  }

  JointLimits limits(const urdf::Joint& j) {
    JointLimits L;
    const std::string where = "joint '" + j.name + "'";
    if (j.limits) {
      const auto& l = *j.limits;
      for (double x : {l.lower, l.upper, l.effort, l.velocity})
        if (!finite(x)) fail(where + ": limit has a non-finite number");
      if (j.type != urdf::Joint::CONTINUOUS) {
        if (l.lower > l.upper) fail(where + ": lower limit > upper limit");
        L.lower = l.lower;
        L.upper = l.upper;
      }
      if (l.effort < 0.0 || l.velocity < 0.0) fail(where + ": negative effort or velocity limit");
      if (l.effort > 0.0)
        L.effort = l.effort;
      else
        model_.warnings.push_back(where + ": effort limit 0 (unset), treated as unbounded");
      if (l.velocity > 0.0)
        L.velocity = l.velocity;
      else
        model_.warnings.push_back(where + ": velocity limit 0 (unset), treated as unbounded");
    } else if (j.type != urdf::Joint::CONTINUOUS) {
      fail(where + ": revolute and prismatic joints need <limit>");
    }
    if (auto it = opt_.effort_limits.find(j.name); it != opt_.effort_limits.end()) {
      if (!(it->second > 0.0)) fail("effort limit override of '" + j.name + "' must be > 0");
      L.effort = it->second;
    }
    if (auto it = opt_.velocity_limits.find(j.name); it != opt_.velocity_limits.end()) {
      if (!(it->second > 0.0)) fail("velocity limit override of '" + j.name + "' must be > 0");
      L.velocity = it->second;
    }
    return L;
  }

  void finish() {
    Model& m = model_;
    const int nb = static_cast<int>(m.bodies.size());
    m.nj = nb - 1;
    m.nq = 7 + m.nj;
    m.nv = 6 + m.nj;
    m.q_lower.resize(m.nj);
    m.q_upper.resize(m.nj);
    m.v_max.resize(m.nj);
    m.tau_max.resize(m.nj);
    m.bodies[0].support = {0, 1, 2, 3, 4, 5};
    for (int i = 1; i < nb; ++i) {
      Body& b = m.bodies[i];
      b.idx_q = 6 + i;
      b.idx_v = 5 + i;
      m.joint_names.push_back(b.joint_name);
      m.q_lower(i - 1) = b.limits.lower;
      m.q_upper(i - 1) = b.limits.upper;
      m.v_max(i - 1) = b.limits.velocity;
      m.tau_max(i - 1) = b.limits.effort;
      b.support = m.bodies[b.parent].support;
      b.support.push_back(b.idx_v);
    }
    // Subtree inertias at the zero configuration: every joint must move some inertia, or M
    // is singular.
    std::vector<Inertia> Ic(nb);
    for (int i = 0; i < nb; ++i) Ic[i] = m.bodies[i].inertia;
    for (int i = nb - 1; i > 0; --i)
      Ic[m.bodies[i].parent] += m.bodies[i].X_parent_joint.act(Ic[i]);
    m.total_mass = Ic[0].m;
    if (!(Ic[0].m > 0.0))
      fail("root body '" + m.bodies[0].name + "' (floating base) has no mass after merging");
    const Eigen::Matrix3d I0 = Ic[0].inertiaAboutCom();
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I0).eigenvalues().minCoeff() <= 0.0)
      fail("the robot's total rotational inertia is singular");
    for (int i = 1; i < nb; ++i) {
      const Body& b = m.bodies[i];
      const Motion S = b.S();
      const Force F = Ic[i] * S;
      if (!(S.v.dot(F.f) + S.w.dot(F.n) + b.armature > 1e-12))
        fail("joint '" + b.joint_name + "' moves no mass or inertia (body '" + b.name +
             "' and its children are massless): M would be singular");
    }
  }

  void addExtraFrames() {
    std::set<std::string> names;
    for (const auto& f : model_.frames) names.insert(f.name);
    for (const auto& e : opt_.extra_frames) {
      if (names.count(e.name)) fail("extra frame '" + e.name + "': a frame has that name");
      const int p = model_.frameId(e.parent);
      if (p < 0) fail("extra frame '" + e.name + "': unknown parent frame '" + e.parent + "'");
      if (!e.X_parent_frame.p.allFinite() || !e.X_parent_frame.R.allFinite())
        fail("extra frame '" + e.name + "': non-finite placement");
      Frame f;
      f.name = e.name;
      f.type = Frame::Type::Extra;
      f.body = model_.frames[p].body;
      f.X_body_frame = model_.frames[p].X_body_frame * e.X_parent_frame;
      model_.frames.push_back(f);
      names.insert(e.name);
    }
  }

  std::string path_;
  const UrdfOptions& opt_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::string urdf_dir_;
  std::map<std::string, int> order_;
  Model model_;
};

}  // namespace

std::string resolveMeshPath(const std::string& uri, const std::string& urdf_dir,
                            const std::vector<std::string>& package_dirs) {
  auto exists = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
  };
  auto normal = [](const fs::path& p) { return fs::absolute(p).lexically_normal().string(); };
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  if (uri.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos) return "";
    const std::string pkg = rest.substr(0, slash), sub = rest.substr(slash + 1);
    std::vector<fs::path> dirs(package_dirs.begin(), package_dirs.end());
    for (fs::path d = fs::path(urdf_dir); !d.empty(); d = d.parent_path()) {
      dirs.push_back(d);
      if (d == d.parent_path()) break;
    }
    for (const auto& d : dirs) {
      if (exists(d / pkg / sub)) return normal(d / pkg / sub);
      if ((d.filename() == pkg || packageName(d) == pkg) && exists(d / sub)) return normal(d / sub);
    }
    return "";
  }
  if (uri.rfind(file_prefix, 0) == 0) {
    const fs::path p = uri.substr(file_prefix.size());
    return exists(p) ? normal(p) : "";
  }
  const fs::path p = fs::path(uri).is_absolute() ? fs::path(uri) : fs::path(urdf_dir) / uri;
  return exists(p) ? normal(p) : "";
}

Model loadUrdf(const std::string& path, const UrdfOptions& options) {
  return Builder(path, options).build();
}

}  // namespace corniche::model
