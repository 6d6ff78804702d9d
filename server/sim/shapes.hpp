// Collision shapes of the robot from the model's geometry: primitives as Bullet primitives,
// meshes (assimp: COLLADA/STL/OBJ, with node transforms and unit scales) as convex hulls.
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>
#include <string>
#include <vector>

#include "control/model/model.hpp"

namespace corniche::sim {

/// Owns every btCollisionShape built for one world (Bullet shapes are not reference counted).
class ShapeStore {
 public:
  /// Takes ownership of a shape and returns it.
  btCollisionShape* keep(std::unique_ptr<btCollisionShape> shape);
  /// The vertices of a mesh file in its own frame (node transforms and unit scale applied,
  /// the file's up axis ignored as URDF tools do), scaled by `scale`; cached per path.
  /// Throws std::runtime_error naming the file if assimp cannot read it.
  const std::vector<btVector3>& mesh_vertices(const std::string& path);
  /// A convex hull of a mesh file (at most `max_vertices` after simplification), owned here.
  btCollisionShape* mesh_hull(const std::string& path, const Eigen::Vector3d& scale);
  /// A Bullet shape for one model geometry (box, cylinder along z, sphere, mesh hull).
  btCollisionShape* geometry(const model::Geometry& g);

 private:
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::pair<std::string, std::vector<btVector3>>> meshes_;
};

/// The vertices of a mesh file as assimp reads it with the root and node transforms applied
/// (unit scale included), in the mesh file frame; throws std::runtime_error on failure.
std::vector<btVector3> load_mesh_vertices(const std::string& path);

}  // namespace corniche::sim
