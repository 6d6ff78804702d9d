// Triangle mesh geometry in CPU memory, as loaded from a file once and uploaded to the GPU once.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace corniche::render {

/// Indexed triangles with per-vertex normals, in metres in the mesh's own frame.
struct MeshData {
  std::vector<Eigen::Vector3f> positions;  // (n) m
  std::vector<Eigen::Vector3f> normals;    // (n) unit
  std::vector<std::uint32_t> indices;      // (3 * triangles)
  std::string source;                      // file it came from, for messages
};

/// A mesh file that cannot be used; what() names the file and the reason.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads every triangle of a mesh file (COLLADA, STL, OBJ, ...) with assimp, applying the
/// file's node transforms and unit scale so the result is in metres. Throws MeshError.
MeshData load_mesh(const std::filesystem::path& file);

}  // namespace corniche::render
