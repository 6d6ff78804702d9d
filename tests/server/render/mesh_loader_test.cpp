#include <gtest/gtest.h>

#include <filesystem>

#include "server/render/mesh_data.hpp"

namespace corniche::render {
namespace {

const std::filesystem::path kJvrcMeshes = CORNICHE_SHARED_DIR "/robots/jvrc1/meshes";

TEST(MeshLoader, JvrcMeshesHaveTheDocumentedTriangleCounts) {
  if (!std::filesystem::exists(kJvrcMeshes)) GTEST_SKIP() << "no JVRC-1 in ../shared";
  // ../shared/robots/jvrc1/README.md: 35 files, 52 to 1,341 triangles each, 8,733 in total.
  std::size_t files = 0, total = 0, smallest = SIZE_MAX, largest = 0;
  for (const auto& e : std::filesystem::directory_iterator(kJvrcMeshes)) {
    if (e.path().extension() != ".dae") continue;
    const MeshData m = load_mesh(e.path());
    const std::size_t tris = m.indices.size() / 3;
    ++files;
    total += tris;
    smallest = std::min(smallest, tris);
    largest = std::max(largest, tris);
    ASSERT_EQ(m.positions.size(), m.normals.size());
    for (std::uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
  }
  EXPECT_EQ(files, 35u);
  EXPECT_EQ(total, 8733u);
  EXPECT_EQ(smallest, 52u);
  EXPECT_EQ(largest, 1341u);
}

TEST(MeshLoader, JvrcThighIsInMetresAndZUp) {
  const auto file = kJvrcMeshes / "L_KNEE_S.dae";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no JVRC-1 in ../shared";
  const MeshData m = load_mesh(file);
  Eigen::Vector3f lo = m.positions[0], hi = m.positions[0];
  for (const auto& p : m.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3f extent = hi - lo;
  // A shank of a 1.6 m humanoid: tens of centimetres, longest along the link's z (Z_UP kept).
  EXPECT_GT(extent.maxCoeff(), 0.2f);
  EXPECT_LT(extent.maxCoeff(), 0.6f);
  EXPECT_GT(extent.z(), extent.x());
  EXPECT_GT(extent.z(), extent.y());
}

TEST(MeshLoader, MissingFileNamesTheFile) {
  try {
    load_mesh("/nonexistent/thing.dae");
    FAIL() << "expected MeshError";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/thing.dae"), std::string::npos);
  }
}

}  // namespace
}  // namespace corniche::render
