#include "server/render/scene_drawer.hpp"

#include <map>

namespace corniche::render {
namespace {

Eigen::Isometry3f to_isometry(const model::SE3& X) {
  Eigen::Isometry3f out = Eigen::Isometry3f::Identity();
  out.linear() = X.R.cast<float>();
  out.translation() = X.p.cast<float>();
  return out;
}

Color to_color(const Eigen::Vector4d& c) {
  return {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
}

}  // namespace

Eigen::Isometry3f to_isometry(const scene::Pose& p) {
  Eigen::Isometry3f out = Eigen::Isometry3f::Identity();
  out.linear() = p.orientation.normalized().toRotationMatrix().cast<float>();
  out.translation() = p.position.cast<float>();
  return out;
}

SceneDrawer::SceneDrawer(std::shared_ptr<const model::RobotDescription> robot, SceneStyle style)
    : robot_(std::move(robot)), style_(style) {
  if (!robot_) return;
  const model::Model& m = robot_->model;
  std::map<std::string, std::shared_ptr<const MeshData>> meshes;  // one load per file
  for (const model::Body& body : m.bodies) {
    for (const model::Geometry& g : body.visuals) {
      Visual v;
      v.link = body.name;
      Shape& s = v.shape;
      s.X_world_shape = to_isometry(g.X_body_geometry);
      s.color = g.has_color ? to_color(g.rgba) : style_.robot;
      switch (g.type) {
        case model::Geometry::Type::Box:
          s.kind = ShapeKind::Box;
          s.size = g.size.cast<float>();
          break;
        case model::Geometry::Type::Cylinder:
          s.kind = ShapeKind::Cylinder;
          s.size = Eigen::Vector3f(float(g.radius), float(g.radius), float(g.length));
          break;
        case model::Geometry::Type::Sphere:
          s.kind = ShapeKind::Sphere;
          s.size = Eigen::Vector3f::Constant(float(g.radius));
          break;
        case model::Geometry::Type::Mesh: {
          s.kind = ShapeKind::Mesh;
          s.size = g.scale.cast<float>();
          auto& mesh = meshes[g.mesh_path];
          if (!mesh) mesh = std::make_shared<const MeshData>(load_mesh(g.mesh_path));
          s.mesh = mesh;
          break;
        }
      }
      visuals_.push_back(std::move(v));
    }
  }
  for (const model::ContactSurface& c : robot_->contacts) {
    if (c.frame_id < 0 || c.frame_id >= static_cast<int>(m.frames.size())) continue;
    const model::Frame& f = m.frames[c.frame_id];
    Surface s;
    s.link = m.bodies[f.body].name;
    s.X_link_surface = to_isometry(f.X_body_frame);
    if (!c.vertices.empty()) {
      Eigen::Vector2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
      for (const auto& v : c.vertices) {
        lo = lo.cwiseMin(v.head<2>().cast<float>());
        hi = hi.cwiseMax(v.head<2>().cast<float>());
      }
      s.size = hi - lo;
      s.centre = 0.5f * (hi + lo);
    }
    surfaces_.emplace(c.name, s);
  }
}

const Eigen::Isometry3f* SceneDrawer::link_pose(const core::Snapshot& s, const std::string& link) {
  if (s.layout.get() != layout_) {
    layout_ = s.layout.get();
    link_index_.clear();
    if (layout_)
      for (std::size_t i = 0; i < layout_->link_names.size(); ++i)
        link_index_.emplace(layout_->link_names[i], i);
  }
  const auto it = link_index_.find(link);
  if (it == link_index_.end() || it->second >= link_poses_.size()) return nullptr;
  return &link_poses_[it->second];
}

void SceneDrawer::fill(const core::Snapshot& s, DrawList& out) {
  // Terrain and objects.
  if (s.scene) {
    for (const scene::Terrain& t : s.scene->terrain) {
      Shape sh;
      sh.kind = ShapeKind::Box;
      if (t.kind == scene::TerrainKind::Plane) {
        // A plane is a half-space below its local xy: draw a wide slab under the surface.
        sh.size = Eigen::Vector3f(30.0f, 30.0f, 0.02f);
        sh.X_world_shape = to_isometry(t.pose) * Eigen::Translation3f(0, 0, -0.01f);
        sh.color = style_.ground;
        sh.checker = true;
      } else {
        sh.size = t.size.cast<float>();
        sh.X_world_shape = to_isometry(t.pose);
        sh.color = style_.terrain;
      }
      out.shapes.push_back(std::move(sh));
    }
    for (std::size_t i = 0; i < s.scene->objects.size(); ++i) {
      const scene::Object& o = s.scene->objects[i];
      Shape sh;
      sh.kind = ShapeKind::Box;
      sh.size = o.size.cast<float>();
      sh.X_world_shape = to_isometry(i < s.object_poses.size() ? s.object_poses[i] : o.pose);
      sh.color = style_.object;
      out.shapes.push_back(std::move(sh));
    }
  }

  // The robot at its link poses.
  link_poses_.resize(s.link_poses.size());
  for (std::size_t i = 0; i < s.link_poses.size(); ++i)
    link_poses_[i] = to_isometry(s.link_poses[i]);
  std::size_t drawn = 0;
  for (const Visual& v : visuals_) {
    const Eigen::Isometry3f* X = link_pose(s, v.link);
    if (!X) continue;
    Shape sh = v.shape;
    sh.X_world_shape = *X * v.shape.X_world_shape;
    out.shapes.push_back(std::move(sh));
    ++drawn;
  }
  if (drawn == 0) {  // no model or no link poses: a torso-sized box at the base
    Shape sh;
    sh.kind = ShapeKind::Box;
    sh.size = Eigen::Vector3f(0.25f, 0.35f, 0.5f);
    sh.X_world_shape = to_isometry(s.base);
    sh.color = style_.robot;
    out.shapes.push_back(std::move(sh));
  }

  // Stance footprints: the active stance and the ones to come.
  if (s.stances) {
    const auto& seq = *s.stances;
    for (std::size_t i = 0; i < seq.stances.size(); ++i) {
      const bool active = static_cast<int>(i) == seq.active;
      if (i < seq.status.size() && seq.status[i] == core::StanceStatus::Done && !active) continue;
      for (const scene::Contact& c : seq.stances[i].contacts) {
        Footprint f;
        const auto it = surfaces_.find(c.robot_surface);
        const Eigen::Vector2f centre =
            it != surfaces_.end() ? it->second.centre : Eigen::Vector2f::Zero();
        if (it != surfaces_.end()) f.size = it->second.size;
        f.X_world_footprint = to_isometry(c.pose) * Eigen::Translation3f(centre.x(), centre.y(), 0);
        f.color = active ? style_.footprint_active : style_.footprint_future;
        out.footprints.push_back(f);
      }
    }
  }

  // Measured contact forces, drawn from the robot surface frame.
  for (const core::ContactWrench& w : s.contacts) {
    Arrow a;
    a.vector = (w.force * style_.force_scale).cast<float>();
    a.color = style_.force;
    a.radius = 0.012f;
    a.origin = w.pose.position.cast<float>();  // the measured surface frame
    out.arrows.push_back(a);
  }

  // The preview's planned CoM trajectory and the measured CoM.
  if (s.plan && s.plan->samples.size() >= 2) {
    LineStrip l;
    l.color = style_.com_plan;
    l.width = 3.0f;
    l.points.reserve(s.plan->samples.size());
    for (const auto& p : s.plan->samples) l.points.push_back(p.com.cast<float>());
    out.lines.push_back(std::move(l));
  }
  Shape com;
  com.kind = ShapeKind::Sphere;
  com.size = Eigen::Vector3f::Constant(0.03f);
  com.X_world_shape = Eigen::Isometry3f(Eigen::Translation3f(s.com.cast<float>()));
  com.color = style_.com;
  out.shapes.push_back(com);
}

}  // namespace corniche::render
