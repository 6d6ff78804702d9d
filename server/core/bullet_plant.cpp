#include "server/core/bullet_plant.hpp"

#include "control/model/center_of_mass.hpp"
#include "control/model/centroidal.hpp"
#include "control/model/kinematics.hpp"

namespace corniche::core {

namespace {

scene::Pose to_pose(const Eigen::Isometry3d& X) {
  scene::Pose p;
  p.position = X.translation();
  p.orientation = Eigen::Quaterniond(X.rotation()).normalized();
  return p;
}

}  // namespace

BulletPlant::BulletPlant(const model::RobotDescription& robot, const scene::Scene& scene,
                         const sim::WorldOptions& options, sim::JointMode mode)
    : robot_(robot), world_(robot, scene, options), mode_(mode), data_(robot.model) {
  world_.set_mode(mode_);
  const model::Model& m = robot.model;
  layout_.robot_description = robot.yaml_path;
  layout_.urdf = robot.urdf_path;
  layout_.joint_names = m.joint_names;
  for (const model::Body& b : m.bodies) layout_.link_names.push_back(b.name);
  for (const scene::Object& o : scene.objects) layout_.object_names.push_back(o.name);
  for (const model::ContactSurface& c : robot.contacts) {
    layout_.surface_names.push_back(c.name);
    std::vector<Eigen::Vector2d> poly;
    for (const Eigen::Vector3d& v : c.vertices) poly.emplace_back(v.x(), v.y());
    layout_.surface_polygons.push_back(std::move(poly));
    layout_.surface_friction.push_back(c.friction);
  }
}

void BulletPlant::command(const JointTargets& t) {
  if (mode_ == sim::JointMode::Torque) {
    world_.set_torques(t.tau);
    return;
  }
  world_.set_position_targets(t.q, t.v);
  world_.set_feedforward(t.tau);
}

void BulletPlant::measure(PlantState& out) const {
  const model::Model& m = robot_.model;
  const Eigen::VectorXd& q = world_.q();
  const Eigen::VectorXd& v = world_.v();
  out.q_model = q;
  out.v_model = v;
  out.q = q.tail(m.nj);
  out.dq = v.tail(m.nj);
  out.tau = world_.applied_torques();
  const Eigen::Isometry3d X_base = world_.base_pose();
  out.base = to_pose(X_base);
  // the model's base twist is local: the loop reports it in world axes
  out.base_twist.head<3>().noalias() = X_base.rotation() * v.head<3>();
  out.base_twist.tail<3>().noalias() = X_base.rotation() * v.segment<3>(3);

  // links that carry a contact surface are the surfaces' business (contacts, friction check)
  world_.link_touches(touches_);
  out.link_touches.clear();
  for (const sim::LinkTouch& t : touches_)
    if (t.surface < 0)
      out.link_touches.push_back(
          {m.bodies[static_cast<std::size_t>(t.body)].name, t.touching, t.normal_force});

  const auto& bodies = world_.body_poses();
  out.link_poses.resize(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) out.link_poses[i] = to_pose(bodies[i]);
  const auto& objects = world_.objects();
  out.object_poses.resize(objects.size());
  out.object_twists.resize(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    out.object_poses[i] = to_pose(objects[i].pose);
    out.object_twists[i] << objects[i].linear_velocity, objects[i].angular_velocity;
  }

  // CoM, its velocity and the centroidal momentum from the model at the measured state
  model::computeCentroidalMomentumTimeVariation(m, data_, q, v);
  model::updateCenterOfMass(m, data_, true, false);
  model::updateFramePlacements(m, data_);
  out.com = data_.com;
  out.com_velocity = data_.com_vel;
  out.momentum = data_.hg;

  // contact wrenches: surface frame (sim) -> world axes about the surface origin (loop)
  const auto& contacts = world_.contacts();
  out.surface_wrench.resize(contacts.size());
  out.surface_in_contact.resize(contacts.size());
  out.contacts.clear();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const sim::SurfaceContact& c = contacts[i];
    out.surface_wrench[i] = c.wrench;
    out.surface_in_contact[i] = c.in_contact;
    if (!c.in_contact) continue;
    const Eigen::Matrix3d R = data_.X_world_frame[c.frame].R;
    ContactWrench w;
    w.robot_surface = c.name;
    w.environment_surface = c.touching;
    w.force.noalias() = R * c.wrench.head<3>();
    w.torque.noalias() = R * c.wrench.tail<3>();
    w.pose.position = data_.X_world_frame[c.frame].p;
    w.pose.orientation = Eigen::Quaterniond(R).normalized();
    out.contacts.push_back(std::move(w));
  }
}

}  // namespace corniche::core
