// The scene's initial robot configuration: half-sitting, overrides, base placed on the ground.
#include <stdexcept>

#include "control/model/kinematics.hpp"
#include "control/scene/geometry.hpp"
#include "server/sim/world.hpp"

namespace corniche::sim {
namespace {

// Contact surfaces used to put the robot on the ground: those on the foot end effectors'
// frames when named, else all of them.
std::vector<const model::ContactSurface*> foot_surfaces(const model::RobotDescription& r) {
  std::vector<const model::ContactSurface*> out;
  for (const auto& c : r.contacts)
    for (const char* role : {"left_foot", "right_foot"}) {
      const auto it = r.end_effectors.find(role);
      if (it != r.end_effectors.end() && it->second == c.frame) out.push_back(&c);
    }
  if (out.empty())
    for (const auto& c : r.contacts) out.push_back(&c);
  return out;
}

}  // namespace

Eigen::VectorXd initial_configuration(const model::RobotDescription& robot,
                                      const scene::Scene& scene) {
  const model::Model& m = robot.model;
  Eigen::VectorXd q = robot.q_half_sitting;
  const std::string file = scene.file.empty() ? scene.name : scene.file.string();
  for (const auto& o : scene.robot.joints) {
    const int j = m.jointId(o.joint);
    if (j < 0)
      throw std::runtime_error(file + ": robot.joints." + o.joint + ": robot '" + m.name +
                               "' has no joint named '" + o.joint + "'");
    q[7 + j] = o.position;
  }
  // orientation: the scene's rotation applied on top of the half-sitting base orientation
  const Eigen::Quaterniond hs(q[6], q[3], q[4], q[5]);
  const Eigen::Quaterniond R = (scene.robot.base.orientation * hs.normalized()).normalized();
  q[3] = R.x();
  q[4] = R.y();
  q[5] = R.z();
  q[6] = R.w();
  q[0] = scene.robot.base.position.x();
  q[1] = scene.robot.base.position.y();
  if (!scene.robot.base_height_from_ground) {
    q[2] = scene.robot.base.position.z();
    return q;
  }
  // lower or raise the base so that the lowest sole vertex touches the ground below it
  model::Data data(m);
  model::forwardKinematics(m, data, q);
  double gap = std::numeric_limits<double>::infinity();
  for (const model::ContactSurface* c : foot_surfaces(robot)) {
    const model::SE3 X = model::framePlacement(m, data, c->frame_id);
    for (const Eigen::Vector3d& v : c->vertices) {
      const Eigen::Vector3d w = X.act(v);
      const auto ground = scene::ground_pose(scene, w.x(), w.y(), 0.0);
      if (ground) gap = std::min(gap, w.z() - ground->position.z());
    }
  }
  if (!std::isfinite(gap))
    throw std::runtime_error(file + ": robot.base: no terrain under the robot's soles");
  q[2] -= gap;
  return q;
}

}  // namespace corniche::sim
