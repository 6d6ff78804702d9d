// The scene's terrain (static bodies) and objects (free boxes) in a Bullet world.
#pragma once

#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <memory>
#include <vector>

#include "control/scene/scene.hpp"
#include "server/sim/shapes.hpp"

namespace corniche::sim {

/// Static terrain bodies and dynamic object bodies of one scene, owned together. Each body's
/// userIndex2 is its surface id: terrain k -> k, object k -> terrain.size() + k.
class Environment {
 public:
  Environment(const scene::Scene& scene, ShapeStore& shapes);
  ~Environment();
  void add_to(btMultiBodyDynamicsWorld& world);
  void remove_from(btMultiBodyDynamicsWorld& world);
  /// The rigid body of object k (scene order).
  btRigidBody& object(int k) { return *objects_[k]; }
  const btRigidBody& object(int k) const { return *objects_[k]; }
  int object_count() const { return static_cast<int>(objects_.size()); }

 private:
  std::vector<std::unique_ptr<btRigidBody>> terrain_, objects_;
};

}  // namespace corniche::sim
