// Internal: unit meshes for the primitive shapes, built once per renderer.
#pragma once

#include "server/render/mesh_data.hpp"

namespace corniche::render {

/// Box with full extents 1 centred at the origin (flat normals, 12 triangles).
MeshData unit_box();
/// Cylinder of radius 1 and length 1 along z centred at the origin, with caps.
MeshData unit_cylinder(int segments);
/// Sphere of radius 1 at the origin.
MeshData unit_sphere(int rings, int segments);
/// Cone of radius 1 with its base at z = 0 and its tip at z = 1.
MeshData unit_cone(int segments);
/// Square with side 1 in the xy plane centred at the origin, normal +z.
MeshData unit_square();

}  // namespace corniche::render
