// Mesh files through assimp. COLLADA's Z_UP is kept as authored (URDF meshes are written in
// the link frame; assimp would otherwise rotate them to Y_UP), the file's unit scale is applied,
// and node transforms are baked into the vertices.
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <memory>

#include "server/render/mesh_data.hpp"

namespace corniche::render {
namespace {

struct PropertyStoreDeleter {
  void operator()(aiPropertyStore* p) const { aiReleasePropertyStore(p); }
};
struct SceneDeleter {
  void operator()(const aiScene* s) const { aiReleaseImport(s); }
};

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 MeshData& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  aiMatrix3x3 R(X);
  R.Inverse().Transpose();  // normals transform with the inverse transpose
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[i]];
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D p = X * m.mVertices[v];
      out.positions.emplace_back(p.x, p.y, p.z);
      aiVector3D n = m.mNormals ? R * m.mNormals[v] : aiVector3D(0, 0, 1);
      n.Normalize();
      out.normals.emplace_back(n.x, n.y, n.z);
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) append_node(scene, *node.mChildren[c], X, out);
}

}  // namespace

MeshData load_mesh(const std::filesystem::path& file) {
  std::unique_ptr<aiPropertyStore, PropertyStoreDeleter> props(aiCreatePropertyStore());
  aiSetImportPropertyInteger(props.get(), AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_GenSmoothNormals | aiProcess_SortByPType;
  std::unique_ptr<const aiScene, SceneDeleter> scene(
      aiImportFileExWithProperties(file.c_str(), flags, nullptr, props.get()));
  if (!scene || !scene->mRootNode)
    throw MeshError(file.string() + ": cannot load mesh: " + aiGetErrorString());
  MeshData out;
  out.source = file.string();
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), out);
  if (out.indices.empty()) throw MeshError(file.string() + ": mesh has no triangles");
  return out;
}

}  // namespace corniche::render
