#include "control/stance/from_robot.hpp"

#include <limits>
#include <stdexcept>

#include "control/model/center_of_mass.hpp"
#include "control/model/data.hpp"
#include "control/model/kinematics.hpp"

namespace corniche::stance {

RobotSetup robot_setup(const model::RobotDescription& robot, const scene::Scene& scene) {
  const model::Model& m = robot.model;
  RobotSetup out;
  out.mass = m.total_mass;
  for (const model::ContactSurface& c : robot.contacts) {
    RobotSurface s;
    s.name = c.name;
    s.link = c.frame;
    for (const Eigen::Vector3d& v : c.vertices) s.polygon.emplace_back(v.x(), v.y());
    s.friction = c.friction;
    out.surfaces.push_back(std::move(s));
  }
  model::Data data(m);
  // Half-sitting CoM height above the soles, before the scene moves the base.
  Eigen::VectorXd q = robot.q_half_sitting;
  model::centerOfMass(m, data, q);
  model::updateFramePlacements(m, data);
  double sole_z = 0.0;
  int soles = 0;
  for (const char* role : {"left_foot", "right_foot"}) {
    const int f = robot.endEffectorFrame(role);
    if (f >= 0) sole_z += model::framePlacement(m, data, f).p.z(), ++soles;
  }
  if (soles > 0) out.com_height = data.com.z() - sole_z / soles;

  q.head<3>() = scene.robot.base.position;
  const Eigen::Quaterniond& o = scene.robot.base.orientation;
  q.segment<4>(3) << o.x(), o.y(), o.z(), o.w();
  for (const scene::JointOverride& j : scene.robot.joints) {
    const int id = m.jointId(j.joint);
    if (id < 0) throw std::runtime_error("scene joint override: unknown joint '" + j.joint + "'");
    q(7 + id) = j.position;
  }
  model::centerOfMass(m, data, q);
  model::updateFramePlacements(m, data);
  for (const model::ContactSurface& c : robot.contacts)
    out.initial_surface_positions[c.name] = model::framePlacement(m, data, c.frame_id).p;
  if (scene.robot.base_height_from_ground && !scene.stances.empty()) {
    // Lower (or raise) the base so the lowest surface of the first stance meets its contact.
    double best = std::numeric_limits<double>::infinity(), shift = 0.0;
    for (const scene::Contact& c : scene.stances.front().contacts) {
      const auto it = out.initial_surface_positions.find(c.robot_surface);
      if (it == out.initial_surface_positions.end())
        throw std::runtime_error("unknown robot surface '" + c.robot_surface + "'");
      if (it->second.z() < best) best = it->second.z(), shift = c.pose.position.z() - best;
    }
    q(2) += shift;
    for (auto& [name, p] : out.initial_surface_positions) p.z() += shift;
    model::centerOfMass(m, data, q);
  }
  out.initial_com = data.com;
  out.q_initial = q;
  return out;
}

SequenceOptions sequence_options(const RobotSetup& setup) {
  SequenceOptions o;
  o.com_height = setup.com_height;
  o.initial_surface_positions = setup.initial_surface_positions;
  return o;
}

}  // namespace corniche::stance
