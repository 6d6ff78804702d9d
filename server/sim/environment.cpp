#include "server/sim/environment.hpp"

#include "server/sim/bullet_robot.hpp"

namespace corniche::sim {
namespace {

std::unique_ptr<btRigidBody> make_body(double mass, btCollisionShape* shape,
                                       const scene::Pose& pose, double friction, int id) {
  btVector3 inertia(0, 0, 0);
  if (mass > 0.0) shape->calculateLocalInertia(mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
  info.m_startWorldTransform = btTransform(to_bt(pose.orientation), to_bt(pose.position));
  info.m_friction = friction;
  info.m_restitution = 0.0;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = 0.0;
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  auto body = std::make_unique<btRigidBody>(info);
  body->setUserIndex2(id);
  if (mass > 0.0) body->setActivationState(DISABLE_DEACTIVATION);  // never sleeps: replayable
  return body;
}

}  // namespace

Environment::Environment(const scene::Scene& scene, ShapeStore& shapes) {
  int id = 0;
  for (const scene::Terrain& t : scene.terrain) {
    btCollisionShape* shape = nullptr;
    if (t.kind == scene::TerrainKind::Plane) {
      shape = shapes.keep(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0));
    } else {
      shape = shapes.keep(std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * t.size))));
      shape->setMargin(std::min(0.004, 0.25 * t.size.minCoeff()));
    }
    terrain_.push_back(make_body(0.0, shape, t.pose, t.friction, id++));
  }
  for (const scene::Object& o : scene.objects) {
    btCollisionShape* shape =
        shapes.keep(std::make_unique<btBoxShape>(to_bt(Eigen::Vector3d(0.5 * o.size))));
    shape->setMargin(std::min(0.004, 0.25 * o.size.minCoeff()));
    objects_.push_back(make_body(o.mass, shape, o.pose, o.friction, id++));
  }
}

Environment::~Environment() = default;

void Environment::add_to(btMultiBodyDynamicsWorld& world) {
  for (auto& b : terrain_) world.addRigidBody(b.get(), kTerrainGroup, kRobotGroup | kObjectGroup);
  for (auto& b : objects_)
    world.addRigidBody(b.get(), kObjectGroup, kRobotGroup | kTerrainGroup | kObjectGroup);
}

void Environment::remove_from(btMultiBodyDynamicsWorld& world) {
  for (auto& b : objects_) world.removeRigidBody(b.get());
  for (auto& b : terrain_) world.removeRigidBody(b.get());
}

}  // namespace corniche::sim
