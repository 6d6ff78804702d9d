#include "control/wholebody/collision.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace corniche::wholebody {

namespace {

Eigen::Isometry3d iso(const model::SE3& X) {
  Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  I.linear() = X.R;
  I.translation() = X.p;
  return I;
}

// Signed distance from a point to a box (pose, full size), for the broad phase.
double box_point_distance(const Eigen::Isometry3d& X, const Eigen::Vector3d& size,
                          const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (X.inverse() * p).cwiseAbs() - 0.5 * size;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

MonitoredPair make_pair(int a, int b, int terrain) {
  MonitoredPair p;
  p.a = a;
  p.b = b;
  p.terrain = terrain;
  return p;
}

}  // namespace

CollisionDampers::CollisionDampers(const model::Model& model, const model::RobotDescription& robot,
                                   const DamperSettings& settings)
    : model_(model),
      settings_(settings),
      J_(Eigen::MatrixXd::Zero(kMaxCollisionRows, model.nv)),
      b_(Eigen::VectorXd::Zero(kMaxCollisionRows)),
      Jrow_(Eigen::RowVectorXd::Zero(model.nv)),
      row_pair_(kMaxCollisionRows, -1) {
  // Every primitive of every link the description names, once.
  std::set<std::string> links;
  for (const auto& p : robot.collisions.self) links.insert(p.a), links.insert(p.b);
  for (const auto& l : robot.collisions.environment) links.insert(l);
  for (const model::Body& body : model.bodies)
    for (const model::Geometry& g : body.collisions) {
      if (!links.count(g.link)) continue;
      LinkShape s;
      s.link = g.link;
      s.body = g.body;
      s.X_body_shape = g.X_body_geometry;
      switch (g.type) {
        case model::Geometry::Type::Box:
          s.shape = ConvexShape::box(g.size);
          break;
        case model::Geometry::Type::Cylinder:
          s.shape = ConvexShape::cylinder(g.radius, g.length);
          break;
        case model::Geometry::Type::Sphere:
          s.shape = ConvexShape::sphere(g.radius);
          break;
        case model::Geometry::Type::Mesh:
          continue;  // meshes are not monitored (no primitive to run GJK on)
      }
      s.bounding = s.shape.bounding_radius();
      shapes_.push_back(s);
    }
  std::vector<int> sa, sb;
  for (const auto& p : robot.collisions.self) {
    if (shape_of(p.a, sa) == 0 || shape_of(p.b, sb) == 0)
      throw std::invalid_argument("collision pair " + p.a + "-" + p.b +
                                  ": a link without primitive collision geometry");
    for (int a : sa)
      for (int b : sb) pairs_.push_back(make_pair(a, b, -1));
  }
  n_self_ = static_cast<int>(pairs_.size());
  environment_links_ = robot.collisions.environment;
  surfaces_ = robot.contacts;
  candidates_.reserve(pairs_.size());
}

int CollisionDampers::shape_of(const std::string& link, std::vector<int>& out) const {
  out.clear();
  for (int i = 0; i < static_cast<int>(shapes_.size()); ++i)
    if (shapes_[static_cast<std::size_t>(i)].link == link) out.push_back(i);
  return static_cast<int>(out.size());
}

void CollisionDampers::set_environment(const scene::Scene& scene,
                                       const std::vector<scene::Stance>& stances) {
  terrain_ = scene.terrain;
  pairs_.resize(static_cast<std::size_t>(n_self_));
  // (body, surface) pairs some stance puts in contact: never monitored.
  std::set<std::pair<int, std::string>> planned;
  for (const scene::Stance& st : stances)
    for (const scene::Contact& c : st.contacts)
      for (const model::ContactSurface& s : surfaces_)
        if (s.name == c.robot_surface)
          planned.insert(
              {model_.frames[static_cast<std::size_t>(s.frame_id)].body, c.environment_surface});
  std::vector<int> ids;
  for (const std::string& link : environment_links_) {
    shape_of(link, ids);
    for (int a : ids)
      for (int t = 0; t < static_cast<int>(terrain_.size()); ++t)
        if (!planned.count({shapes_[static_cast<std::size_t>(a)].body,
                            terrain_[static_cast<std::size_t>(t)].name}))
          pairs_.push_back(make_pair(a, -1, t));
  }
  candidates_.reserve(pairs_.size());
}

Eigen::Isometry3d CollisionDampers::placement(const model::Data& data, int shape) const {
  const LinkShape& s = shapes_[static_cast<std::size_t>(shape)];
  return iso(data.X_world_body[static_cast<std::size_t>(s.body)] * s.X_body_shape);
}

Distance CollisionDampers::pair_distance(const model::Data& data, int i,
                                         const Eigen::Vector3d* guess, double stop_beyond) const {
  const MonitoredPair& p = pairs_[static_cast<std::size_t>(i)];
  const ConvexShape& A = shapes_[static_cast<std::size_t>(p.a)].shape;
  const Eigen::Isometry3d Xa = placement(data, p.a);
  if (p.b >= 0)
    return distance(A, Xa, shapes_[static_cast<std::size_t>(p.b)].shape, placement(data, p.b),
                    guess, stop_beyond);
  const scene::Terrain& t = terrain_[static_cast<std::size_t>(p.terrain)];
  if (t.kind == scene::TerrainKind::Plane)
    return distance_to_halfspace(A, Xa, t.pose.position,
                                 t.pose.orientation * Eigen::Vector3d::UnitZ());
  return distance(A, Xa, ConvexShape::box(t.size), t.pose.isometry(), guess, stop_beyond);
}

void CollisionDampers::distance_jacobian(const model::Data& data, int i, const Distance& d,
                                         Eigen::Ref<Eigen::RowVectorXd> Jd) const {
  const MonitoredPair& p = pairs_[static_cast<std::size_t>(i)];
  Jd.setZero();
  // nᵀ v_p with v_p = v_0 + ω × p (world twist at the origin): the row [n; p × n]ᵀ J.
  auto add = [&](int shape, const Eigen::Vector3d& point, double sign) {
    const int body = shapes_[static_cast<std::size_t>(shape)].body;
    const Eigen::Vector3d m = point.cross(d.normal);
    for (int k : model_.bodies[static_cast<std::size_t>(body)].support)
      Jd(k) += sign * (d.normal.dot(data.J.col(k).head<3>()) + m.dot(data.J.col(k).tail<3>()));
  };
  add(p.a, d.p_a, 1.0);
  if (p.b >= 0) add(p.b, d.p_b, -1.0);
}

double CollisionDampers::distance_bias(const model::Data& data, int i, const Distance& d) const {
  const MonitoredPair& p = pairs_[static_cast<std::size_t>(i)];
  // Classical acceleration of a material point r (body axes) for q̈ = 0:
  // R (a + α × r + ω × (v + ω × r)) with [v; ω] the body twist and [a; α] its bias.
  auto point_bias = [&](int shape, const Eigen::Vector3d& point) {
    const auto body = static_cast<std::size_t>(shapes_[static_cast<std::size_t>(shape)].body);
    const model::SE3& X = data.X_world_body[body];
    const Eigen::Vector3d r = X.R.transpose() * (point - X.p);
    const model::Motion& v = data.v_body[body];
    const model::Motion& a = data.a_bias_body[body];
    return Eigen::Vector3d(X.R * (a.v + a.w.cross(r) + v.w.cross(v.v + v.w.cross(r))));
  };
  double bias = d.normal.dot(point_bias(p.a, d.p_a));
  if (p.b >= 0) bias -= d.normal.dot(point_bias(p.b, d.p_b));
  return bias;
}

int CollisionDampers::update(const model::Data& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                             double dt) {
  const DamperSettings& s = settings_;
  ++updates_;
  rows_ = 0;
  candidates_.clear();
  if (!enabled_) return 0;
  for (int i = 0; i < static_cast<int>(pairs_.size()); ++i) {
    MonitoredPair& p = pairs_[static_cast<std::size_t>(i)];
    p.active = false;
    // Broad phase on bounding spheres.
    const LinkShape& A = shapes_[static_cast<std::size_t>(p.a)];
    const Eigen::Vector3d ca =
        data.X_world_body[static_cast<std::size_t>(A.body)].act(A.X_body_shape.p);
    double gap;
    if (p.b >= 0) {
      const LinkShape& B = shapes_[static_cast<std::size_t>(p.b)];
      const Eigen::Vector3d cb =
          data.X_world_body[static_cast<std::size_t>(B.body)].act(B.X_body_shape.p);
      gap = (ca - cb).norm() - A.bounding - B.bounding;
    } else {
      const scene::Terrain& t = terrain_[static_cast<std::size_t>(p.terrain)];
      gap = (t.kind == scene::TerrainKind::Plane
                 ? (t.pose.orientation * Eigen::Vector3d::UnitZ()).dot(ca - t.pose.position)
                 : box_point_distance(t.pose.isometry(), t.size, ca)) -
            A.bounding;
    }
    if (gap >= s.collision_interval) {
      p.xi = -1.0;
      p.checked = false;
      continue;
    }
    // Warm start from the last normal while the pair stays within the broad phase.
    const bool warm = p.checked && p.last.valid && p.last.exact;
    const Eigen::Vector3d guess = p.last.normal;
    p.last = pair_distance(data, i, warm ? &guess : nullptr, s.collision_interval);
    p.checked = true;
    if (!p.last.valid || p.last.distance >= s.collision_interval) {
      // Deep penetration has no normal to push along; it is counted, not constrained.
      if (p.last.valid) p.xi = -1.0;
      continue;
    }
    candidates_.push_back({p.last.distance, i});
  }
  const auto n = static_cast<int>(candidates_.size());
  if (n > kMaxCollisionRows)
    std::partial_sort(candidates_.begin(), candidates_.begin() + kMaxCollisionRows,
                      candidates_.end());
  const double span = s.collision_interval - s.collision_safety;
  for (int k = 0; k < std::min(n, kMaxCollisionRows); ++k) {
    const int i = candidates_[static_cast<std::size_t>(k)].second;
    MonitoredPair& p = pairs_[static_cast<std::size_t>(i)];
    distance_jacobian(data, i, p.last, Jrow_);
    J_.row(rows_) = Jrow_;
    const double ddot = Jrow_.dot(v);
    const double speed = -ddot;  // approach speed
    const double room = p.last.distance - s.collision_safety;
    double bound;  // largest approach speed allowed after this period
    if (room <= 0.0) {
      // Inside the safety distance: approach no faster than now, braking at the damper rate.
      bound = std::max(0.0, speed * (1.0 - s.collision_damping * dt));
    } else {
      if (p.xi < 0.0) p.xi = s.collision_damping;
      bound = p.xi * room / span;
      if (speed > bound && (speed - bound) / dt > 2.0 * p.xi * speed / span) {
        p.xi = speed * span / room;  // entered too fast: its current speed is the bound
        bound = speed;
      }
    }
    // ḋ + dt d̈ ≥ −bound with d̈ = J_d q̈ + J̇_d v.
    b_(rows_) = (-bound - ddot) / dt - distance_bias(data, i, p.last);
    row_pair_[static_cast<std::size_t>(rows_)] = i;
    p.active = true;
    ++p.active_cycles;
    ++rows_;
  }
  if (rows_ > 0) ++active_updates_;
  return rows_;
}

int CollisionDampers::write(Eigen::Ref<Eigen::MatrixXd> A,
                            Eigen::Ref<Eigen::VectorXd> lower) const {
  A.topRows(rows_) = J_.topRows(rows_);
  lower.head(rows_) = b_.head(rows_);
  return rows_;
}

std::string CollisionDampers::pair_name(int i) const {
  const MonitoredPair& p = pairs_[static_cast<std::size_t>(i)];
  const std::string a = shapes_[static_cast<std::size_t>(p.a)].link;
  if (p.b >= 0) return a + "-" + shapes_[static_cast<std::size_t>(p.b)].link;
  return a + "-" + terrain_[static_cast<std::size_t>(p.terrain)].name;
}

}  // namespace corniche::wholebody
