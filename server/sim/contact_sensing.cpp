#include "server/sim/contact_sensing.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>

namespace corniche::sim {

void measure_contacts(const btDispatcher& dispatcher, const BulletRobot& robot,
                      const std::vector<SurfaceMount>& mounts,
                      const std::vector<std::string>& env_names, double dt, double threshold,
                      ContactScratch& scratch, std::vector<SurfaceContact>& out) {
  const std::size_t ns = mounts.size(), ne = env_names.size();
  scratch.env_force.resize(ns * ne);  // no-op after the first call
  std::fill(scratch.env_force.begin(), scratch.env_force.end(), 0.0);
  // world pose of every surface this step
  for (std::size_t s = 0; s < ns; ++s) {
    out[s].wrench.setZero();
    out[s].points = 0;
  }
  const int nm = dispatcher.getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man =
        const_cast<btDispatcher&>(dispatcher).getManifoldByIndexInternal(m);
    const int b0 = robot.body_of(man->getBody0());
    const int b1 = robot.body_of(man->getBody1());
    if ((b0 >= 0) == (b1 >= 0)) continue;  // robot-robot or environment-environment
    const bool robot_is_a = b0 >= 0;
    const int body = robot_is_a ? b0 : b1;
    const int env = (robot_is_a ? man->getBody1() : man->getBody0())->getUserIndex2();
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& pt = man->getContactPoint(k);
      if (pt.m_appliedImpulse == 0.0 && pt.m_appliedImpulseLateral1 == 0.0 &&
          pt.m_appliedImpulseLateral2 == 0.0)
        continue;
      // The solver's impulses act on body A along +normal (normalWorldOnB points B -> A)
      // and +friction directions; the robot gets the opposite when it is body B.
      btVector3 J = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                    pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                    pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      if (!robot_is_a) J = -J;
      const Eigen::Vector3d f = to_eigen(J) / dt;
      const Eigen::Vector3d p =
          to_eigen(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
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
      const Eigen::Vector3d f_s = Rt * f;
      const Eigen::Vector3d r_s = Rt * (p - X_w_s.translation());
      out[best].wrench.head<3>() += f_s;
      out[best].wrench.tail<3>() += r_s.cross(f_s);
      out[best].points += 1;
      if (env >= 0 && env < static_cast<int>(ne)) scratch.env_force[best * ne + env] += f_s.z();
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
    int arg = -1;
    for (std::size_t e = 0; e < ne; ++e)
      if (scratch.env_force[s * ne + e] > 0.0 &&
          (arg < 0 || scratch.env_force[s * ne + e] > scratch.env_force[s * ne + arg]))
        arg = static_cast<int>(e);
    // assign only when it changes, so the string does not reallocate every step
    if (arg < 0) {
      if (!c.touching.empty()) c.touching.clear();
    } else if (c.touching != env_names[arg]) {
      c.touching = env_names[arg];
    }
  }
}

}  // namespace corniche::sim
