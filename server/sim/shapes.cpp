#include "server/sim/shapes.hpp"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <stdexcept>

namespace corniche::sim {
namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             std::vector<btVector3>& out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[k]];
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D p = X * mesh->mVertices[i];
      out.emplace_back(p.x, p.y, p.z);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], X, out);
}

// Bullet's default 4 cm margin is rounded into boxes and cylinders; small robot parts need less.
btCollisionShape* with_margin(btCollisionShape* s) {
  s->setMargin(0.002);
  return s;
}

}  // namespace

std::vector<btVector3> load_mesh_vertices(const std::string& path) {
  Assimp::Importer importer;
  // URDF meshes are in the link frame as written; assimp would otherwise rotate Z_UP files to
  // Y_UP. The COLLADA <unit> scale is still applied (to the root node transform).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw std::runtime_error(path + ": cannot read mesh: " + importer.GetErrorString());
  std::vector<btVector3> out;
  collect(scene, scene->mRootNode, aiMatrix4x4(), out);
  if (out.empty()) throw std::runtime_error(path + ": mesh has no vertices");
  return out;
}

btCollisionShape* ShapeStore::keep(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

const std::vector<btVector3>& ShapeStore::mesh_vertices(const std::string& path) {
  for (const auto& m : meshes_)
    if (m.first == path) return m.second;
  meshes_.emplace_back(path, load_mesh_vertices(path));
  return meshes_.back().second;
}

btCollisionShape* ShapeStore::mesh_hull(const std::string& path, const Eigen::Vector3d& scale) {
  const auto& verts = mesh_vertices(path);
  btConvexHullShape full;
  for (const btVector3& v : verts)
    full.addPoint(btVector3(v.x() * scale.x(), v.y() * scale.y(), v.z() * scale.z()), false);
  full.recalcLocalAabb();
  full.setMargin(0.0);
  // Reduce to the exact hull's own vertices (btConvexHullComputer): cheaper collision and the
  // same convex set. btShapeHull is not: it samples 42 directions and kept 1 of the 8 sole
  // corners of JVRC-1's foot (the others 3-5 mm higher), so the foot stood on one corner.
  auto shape = std::make_unique<btConvexHullShape>(&full.getUnscaledPoints()[0].getX(),
                                                   full.getNumPoints(), sizeof(btVector3));
  shape->optimizeConvexHull();
  shape->recalcLocalAabb();
  shape->setMargin(0.001);
  return keep(std::move(shape));
}

btCollisionShape* ShapeStore::geometry(const model::Geometry& g) {
  using T = model::Geometry::Type;
  switch (g.type) {
    case T::Box:
      return with_margin(keep(std::make_unique<btBoxShape>(
          btVector3(0.5 * g.size.x(), 0.5 * g.size.y(), 0.5 * g.size.z()))));
    case T::Cylinder:
      return with_margin(
          keep(std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, 0.5 * g.length))));
    case T::Sphere:
      return keep(std::make_unique<btSphereShape>(g.radius));
    case T::Mesh:
      return mesh_hull(g.mesh_path, g.scale);
  }
  return nullptr;
}

}  // namespace corniche::sim
