#include "control/wholebody/controller.hpp"

#include "control/model/robot_description.hpp"
#include "control/scene/scene.hpp"

namespace corniche::wholebody {

const char* to_string(Status s) {
  switch (s) {
    case Status::Running:
      return "running";
    case Status::Holding:
      return "holding";
    case Status::Completed:
      return "completed";
    case Status::Failed:
      return "failed";
  }
  return "unknown";
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Idle:
      return "idle";
    case Phase::Standing:
      return "standing";
    case Phase::Support:
      return "support";
    case Phase::MoveRelease:
      return "move_release";
    case Phase::MoveSwing:
      return "move_swing";
    case Phase::MoveApproach:
      return "move_approach";
    case Phase::PickupReach:
      return "pickup_reach";
    case Phase::PickupGrasp:
      return "pickup_grasp";
    case Phase::PickupLift:
      return "pickup_lift";
    case Phase::Releasing:
      return "releasing";
    case Phase::Done:
      return "done";
    case Phase::Failed:
      return "failed";
  }
  return "unknown";
}

MeasuredState MeasuredState::zeros(const model::Model& model, const model::RobotDescription& robot,
                                   const scene::Scene& scene) {
  MeasuredState m;
  m.q = Eigen::VectorXd::Zero(model.nq);
  m.q(6) = 1.0;
  m.v = Eigen::VectorXd::Zero(model.nv);
  m.surface_wrench.assign(robot.contacts.size(), Eigen::Matrix<double, 6, 1>::Zero());
  m.surface_in_contact.assign(robot.contacts.size(), false);
  Eigen::Matrix<double, 7, 1> pose = Eigen::Matrix<double, 7, 1>::Zero();
  pose(6) = 1.0;
  m.object_pose.assign(scene.objects.size(), pose);
  m.object_twist.assign(scene.objects.size(), Eigen::Matrix<double, 6, 1>::Zero());
  return m;
}

// Stub until the state machine lands: holds the joint positions measured at reset().
struct Controller::Impl {
  const model::Model& model;
  const model::RobotDescription& robot;
  const scene::Scene& scene;
  ControllerConfig config;
  JointCommand command;
  Snapshot snapshot;
};

Controller::Controller(const model::Model& model, const model::RobotDescription& robot,
                       const scene::Scene& scene, const ControllerConfig& config)
    : impl_(std::make_unique<Impl>(Impl{model, robot, scene, config, {}, {}})) {
  impl_->command.q_target = Eigen::VectorXd::Zero(model.nj);
  impl_->command.v_target = Eigen::VectorXd::Zero(model.nj);
  impl_->command.tau = Eigen::VectorXd::Zero(model.nj);
}

Controller::~Controller() = default;

void Controller::reset(const MeasuredState& measured) {
  impl_->command.q_target = measured.q.tail(impl_->model.nj);
  impl_->command.v_target.setZero();
  impl_->command.tau.setZero();
  impl_->snapshot = Snapshot{};
  impl_->snapshot.phase = Phase::Standing;
}

const JointCommand& Controller::update(const MeasuredState&, double t) {
  impl_->snapshot.time = t;
  return impl_->command;
}

const Snapshot& Controller::snapshot() const {
  return impl_->snapshot;
}

Timings Controller::timings() const {
  return {};
}

CommandReply Controller::edit_stance(int, const scene::Stance&) {
  return {false, "stance edits are not implemented yet"};
}

CommandReply Controller::pickup(const std::string&) {
  return {false, "pickup is not implemented yet"};
}

CommandReply Controller::release(const std::string&) {
  return {false, "release is not implemented yet"};
}

const ControllerConfig& Controller::config() const {
  return impl_->config;
}

}  // namespace corniche::wholebody
