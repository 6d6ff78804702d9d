#include "server/sim/contact_sensing.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>

namespace corniche::sim {
namespace {

using Wrench = Eigen::Matrix<double, 6, 1>;

// The impulse the solver applied on body A at this point: along +normal (normalWorldOnB points
// B -> A) and the +friction directions; body B gets the opposite.
Eigen::Vector3d impulse_on_a(const btManifoldPoint& pt) {
  return to_eigen(pt.m_normalWorldOnB * pt.m_appliedImpulse +
                  pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                  pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2);
}

bool solved(const btManifoldPoint& pt) {
  return pt.m_appliedImpulse != 0.0 || pt.m_appliedImpulseLateral1 != 0.0 ||
         pt.m_appliedImpulseLateral2 != 0.0;
}

// Adds force f (world) applied at p to w = [force; moment about c].
void add(Wrench& w, const Eigen::Vector3d& f, const Eigen::Vector3d& p, const Eigen::Vector3d& c) {
  w.head<3>() += f;
  w.tail<3>() += (p - c).cross(f);
}

// Scene object of a non-robot body, or -1 (terrain).
int object_of(const btCollisionObject* o, int first_object, int count) {
  const int k = o->getUserIndex2() - first_object;
  return k >= 0 && k < count ? k : -1;
}

// Manifold m of `dispatcher`, and the robot bodies on its two sides (-1: not the robot's).
const btPersistentManifold& manifold_sides(const btDispatcher& dispatcher, const BulletRobot& robot,
                                           int m, int& b0, int& b1) {
  const btPersistentManifold* man =
      const_cast<btDispatcher&>(dispatcher).getManifoldByIndexInternal(m);
  b0 = robot.body_of(man->getBody0());
  b1 = robot.body_of(man->getBody1());
  return *man;
}

}  // namespace

void measure_contacts(const btDispatcher& dispatcher, const BulletRobot& robot,
                      const std::vector<SurfaceMount>& mounts,
                      const std::vector<std::string>& env_names, int first_object, double dt,
                      double threshold, ContactScratch& scratch, std::vector<SurfaceContact>& out,
                      std::vector<ObjectState>& objects) {
  const std::size_t ns = mounts.size(), ne = env_names.size();
  const int no = static_cast<int>(objects.size());
  scratch.env_force.resize(ns * ne);  // no-op after the first call
  std::fill(scratch.env_force.begin(), scratch.env_force.end(), 0.0);
  scratch.object_force.resize(ns * objects.size());
  std::fill(scratch.object_force.begin(), scratch.object_force.end(), 0.0);
  for (std::size_t s = 0; s < ns; ++s) {
    out[s].wrench.setZero();
    out[s].object_wrench.setZero();
    out[s].points = 0;
  }
  for (auto& o : objects) {
    o.robot_wrench.setZero();
    o.environment_wrench.setZero();
  }
  const int nm = dispatcher.getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    int b0 = -1, b1 = -1;
    const btPersistentManifold* man = &manifold_sides(dispatcher, robot, m, b0, b1);
    if (b0 >= 0 && b1 >= 0) continue;  // robot against itself
    const int o0 = b0 >= 0 ? -1 : object_of(man->getBody0(), first_object, no);
    const int o1 = b1 >= 0 ? -1 : object_of(man->getBody1(), first_object, no);
    const bool with_robot = b0 >= 0 || b1 >= 0;
    if (!with_robot && o0 < 0 && o1 < 0) continue;  // terrain against terrain
    const bool robot_is_a = b0 >= 0;
    const int body = robot_is_a ? b0 : b1;
    const int env =
        !with_robot ? -1 : (robot_is_a ? man->getBody1() : man->getBody0())->getUserIndex2();
    const int env_object = robot_is_a ? o1 : o0;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (!solved(pt)) continue;
      const Eigen::Vector3d f_a = impulse_on_a(pt) / dt;  // on body A, world
      const Eigen::Vector3d p_a = to_eigen(pt.getPositionWorldOnA());
      const Eigen::Vector3d p_b = to_eigen(pt.getPositionWorldOnB());
      if (o0 >= 0)
        add(b1 >= 0 ? objects[o0].robot_wrench : objects[o0].environment_wrench, f_a, p_a,
            objects[o0].pose.translation());
      if (o1 >= 0)
        add(b0 >= 0 ? objects[o1].robot_wrench : objects[o1].environment_wrench, -f_a, p_b,
            objects[o1].pose.translation());
      if (!with_robot) continue;

      const Eigen::Vector3d f = robot_is_a ? f_a : Eigen::Vector3d(-f_a);  // on the robot
      const Eigen::Vector3d& p = robot_is_a ? p_a : p_b;
      // nearest surface on this body
      int best = -1;
      double best_d = 0.0;
      Eigen::Isometry3d X_w_s;
      for (std::size_t s = 0; s < ns; ++s) {
        if (mounts[s].body != body) continue;
        const Eigen::Isometry3d X = robot.body_pose(body) * mounts[s].X_body_surface;
        const double d = (X.translation() - p).squaredNorm();
        if (best < 0 || d < best_d) {
          best = static_cast<int>(s);
          best_d = d;
          X_w_s = X;
        }
      }
      if (best < 0) continue;  // a contact on a part without a contact surface
      const Eigen::Matrix3d Rt = X_w_s.linear().transpose();
      Wrench w_s;
      w_s.head<3>() = Rt * f;
      w_s.tail<3>() = (Rt * (p - X_w_s.translation())).cross(w_s.head<3>());
      out[best].wrench += w_s;
      if (env_object >= 0) {
        out[best].object_wrench += w_s;
        scratch.object_force[best * no + env_object] += f.norm();
      }
      out[best].points += 1;
      if (env >= 0 && env < static_cast<int>(ne)) scratch.env_force[best * ne + env] += w_s.z();
    }
  }
  for (std::size_t s = 0; s < ns; ++s) {
    SurfaceContact& c = out[s];
    const double fz = c.wrench[2];
    c.in_contact = fz > threshold;
    c.cop.setZero();
    if (fz > 1e-9) {
      c.cop.x() = -c.wrench[4] / fz;
      c.cop.y() = c.wrench[3] / fz;
    }
    const double* force = &scratch.env_force[s * ne];
    int arg = -1;
    for (std::size_t e = 0; e < ne; ++e)
      if (force[e] > 0.0 && (arg < 0 || force[e] > force[arg])) arg = static_cast<int>(e);
    const double* push = &scratch.object_force[s * no];
    int arg_object = -1;
    for (int k = 0; k < no; ++k)
      if (push[k] > 0.0 && (arg_object < 0 || push[k] > push[arg_object])) arg_object = k;
    c.object = arg_object;
    // assign only when it changes, so the string does not reallocate every step
    if (arg < 0) {
      if (!c.touching.empty()) c.touching.clear();
    } else if (c.touching != env_names[arg]) {
      c.touching = env_names[arg];
    }
  }
}

void collect_link_touches(const btDispatcher& dispatcher, const BulletRobot& robot,
                          const std::vector<int>& surface_of_body,
                          const std::vector<std::string>& env_names, double dt,
                          std::vector<LinkTouch>& out) {
  std::size_t n = 0;  // entries of `out` in use; the rest are kept for their strings
  const int nm = dispatcher.getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    int b0 = -1, b1 = -1;
    const btPersistentManifold* man = &manifold_sides(dispatcher, robot, m, b0, b1);
    if ((b0 >= 0) == (b1 >= 0)) continue;  // robot against itself, or no robot
    const int body = b0 >= 0 ? b0 : b1;
    const int env = (b0 >= 0 ? man->getBody1() : man->getBody0())->getUserIndex2();
    if (env < 0 || env >= static_cast<int>(env_names.size())) continue;
    double force = 0.0;
    int points = 0;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (!solved(pt)) continue;
      force += pt.m_appliedImpulse / dt;  // the normal row's impulse pushes the two apart
      ++points;
    }
    if (points == 0) continue;
    // a compound collider meets a body through one manifold per child shape: merge them
    std::size_t i = 0;
    while (i < n && !(out[i].body == body && out[i].touching == env_names[env])) ++i;
    if (i == n) {
      if (n == out.size()) out.emplace_back();
      LinkTouch& t = out[n++];
      t.body = body;
      t.touching = env_names[env];
      t.normal_force = 0.0;
      t.points = 0;
      t.surface = surface_of_body[static_cast<std::size_t>(body)];
    }
    out[i].normal_force += force;
    out[i].points += points;
  }
  out.resize(n);
}

}  // namespace corniche::sim
