#include "server/render/primitives.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

namespace corniche::render {
namespace {

constexpr float kTwoPi = 6.28318530717958647692f;

// Appends one vertex and returns its index.
std::uint32_t add(MeshData& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  return static_cast<std::uint32_t>(m.positions.size() - 1);
}

void tri(MeshData& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A flat disc cap at height z with normal (0, 0, nz).
void cap(MeshData& m, int segments, float z, float nz) {
  const std::uint32_t centre = add(m, {0, 0, z}, {0, 0, nz});
  const std::uint32_t first = static_cast<std::uint32_t>(m.positions.size());
  for (int i = 0; i < segments; ++i) {
    const float a = kTwoPi * i / segments;
    add(m, {std::cos(a), std::sin(a), z}, {0, 0, nz});
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t j = first + i, k = first + (i + 1) % segments;
    if (nz > 0)
      tri(m, centre, j, k);
    else
      tri(m, centre, k, j);
  }
}

}  // namespace

MeshData unit_box() {
  MeshData m;
  m.source = "unit box";
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      const Eigen::Vector3f u = Eigen::Vector3f::Unit((axis + 1) % 3);
      const Eigen::Vector3f v = n.cross(u);
      const Eigen::Vector3f c = 0.5f * n;
      const std::uint32_t a = add(m, c - 0.5f * u - 0.5f * v, n);
      const std::uint32_t b = add(m, c + 0.5f * u - 0.5f * v, n);
      const std::uint32_t d = add(m, c + 0.5f * u + 0.5f * v, n);
      const std::uint32_t e = add(m, c - 0.5f * u + 0.5f * v, n);
      tri(m, a, b, d);
      tri(m, a, d, e);
    }
  }
  return m;
}

MeshData unit_cylinder(int segments) {
  MeshData m;
  m.source = "unit cylinder";
  for (int i = 0; i <= segments; ++i) {
    const float a = kTwoPi * i / segments;
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0.0f);
    add(m, {n.x(), n.y(), -0.5f}, n);
    add(m, {n.x(), n.y(), 0.5f}, n);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    tri(m, b0, b1, t1);
    tri(m, b0, t1, t0);
  }
  cap(m, segments, 0.5f, 1.0f);
  cap(m, segments, -0.5f, -1.0f);
  return m;
}

MeshData unit_sphere(int rings, int segments) {
  MeshData m;
  m.source = "unit sphere";
  for (int r = 0; r <= rings; ++r) {
    const float polar = static_cast<float>(M_PI) * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const float a = kTwoPi * s / segments;
      const Eigen::Vector3f p(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a),
                              std::cos(polar));
      add(m, p, p);
    }
  }
  const std::uint32_t row = segments + 1;
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const std::uint32_t a = r * row + s, b = a + row;
      tri(m, a, b, b + 1);
      tri(m, a, b + 1, a + 1);
    }
  }
  return m;
}

MeshData unit_cone(int segments) {
  MeshData m;
  m.source = "unit cone";
  const float k = 1.0f / std::sqrt(2.0f);  // slope normal of a 45-degree cone
  for (int i = 0; i < segments; ++i) {
    const float a0 = kTwoPi * i / segments, a1 = kTwoPi * (i + 1) / segments;
    const float am = 0.5f * (a0 + a1);
    const std::uint32_t p0 =
        add(m, {std::cos(a0), std::sin(a0), 0}, {k * std::cos(a0), k * std::sin(a0), k});
    const std::uint32_t p1 =
        add(m, {std::cos(a1), std::sin(a1), 0}, {k * std::cos(a1), k * std::sin(a1), k});
    const std::uint32_t tip = add(m, {0, 0, 1}, {k * std::cos(am), k * std::sin(am), k});
    tri(m, p0, p1, tip);
  }
  cap(m, segments, 0.0f, -1.0f);
  return m;
}

MeshData unit_square() {
  MeshData m;
  m.source = "unit square";
  const Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  add(m, {-0.5f, -0.5f, 0}, n);
  add(m, {0.5f, -0.5f, 0}, n);
  add(m, {0.5f, 0.5f, 0}, n);
  add(m, {-0.5f, 0.5f, 0}, n);
  tri(m, 0, 1, 2);
  tri(m, 0, 2, 3);
  return m;
}

}  // namespace corniche::render
