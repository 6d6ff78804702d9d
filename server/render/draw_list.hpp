// What one frame shows, as plain data: shapes with world poses and colours, arrows, line
// strips and footprints. Built by the scene adapter (or a test) and drawn by a Renderer; it
// knows nothing about GL, the robot model or the simulation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "server/render/mesh_data.hpp"

namespace corniche::render {

/// Linear RGBA colour, each channel in [0, 1].
struct Color {
  float r = 0.7f, g = 0.7f, b = 0.7f, a = 1.0f;
};

/// Kinds of solid shape; primitives are centred on their frame, cylinder and capsule along z.
enum class ShapeKind { Box, Cylinder, Sphere, Capsule, Mesh };

/// One solid: a primitive sized by `size` or a mesh scaled by `size`, placed at `X_world_shape`.
struct Shape {
  ShapeKind kind = ShapeKind::Box;
  /// (3) Box: full extents; Cylinder/Capsule: (radius, radius, length of the straight part);
  /// Sphere: (radius, radius, radius); Mesh: per-axis scale applied in the mesh frame.
  Eigen::Vector3f size = Eigen::Vector3f::Ones();
  Eigen::Isometry3f X_world_shape = Eigen::Isometry3f::Identity();
  Color color;
  /// Mesh geometry (kind == Mesh). The renderer uploads it once, keyed by this pointer.
  std::shared_ptr<const MeshData> mesh;
  /// Draw a world-aligned checkerboard (0.5 m squares) instead of a flat colour (ground).
  bool checker = false;
};

/// An arrow from `origin` along `vector` (its length is the arrow's length), e.g. a force.
struct Arrow {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();   // (3) m, world
  Eigen::Vector3f vector = Eigen::Vector3f::UnitZ();  // (3) m, world
  float radius = 0.01f;                               // shaft radius, m
  Color color{0.9f, 0.2f, 0.1f, 1.0f};
};

/// A polyline through world points, e.g. the planned CoM trajectory.
struct LineStrip {
  std::vector<Eigen::Vector3f> points;  // (n) m, world
  Color color{0.1f, 0.4f, 0.9f, 1.0f};
  float width = 2.0f;  // pixels
};

/// A flat rectangle lying in the xy plane of `X_world_footprint`, e.g. a stance contact.
struct Footprint {
  Eigen::Isometry3f X_world_footprint = Eigen::Isometry3f::Identity();
  Eigen::Vector2f size = Eigen::Vector2f(0.2f, 0.1f);  // (2) full extents along local x, y, m
  Color color{0.2f, 0.8f, 0.3f, 0.6f};
};

/// Everything drawn in one frame. Clear and refill it each frame; vectors keep their capacity.
struct DrawList {
  std::vector<Shape> shapes;
  std::vector<Arrow> arrows;
  std::vector<LineStrip> lines;
  std::vector<Footprint> footprints;
  Color background{0.88f, 0.91f, 0.95f, 1.0f};

  /// Empties every list, keeping capacity.
  void clear() {
    shapes.clear();
    arrows.clear();
    lines.clear();
    footprints.clear();
  }
};

}  // namespace corniche::render
