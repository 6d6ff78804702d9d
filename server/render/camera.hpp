// An orbit camera: looks at a target from a distance, azimuth and elevation; z is up.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

namespace corniche::render {

/// Camera parameters. The eye sits at target + distance * (cos el cos az, cos el sin az, sin el).
struct Camera {
  Eigen::Vector3f target = Eigen::Vector3f(0.0f, 0.0f, 0.8f);  // (3) m, world
  float distance = 3.5f;                                       // m, > 0
  float azimuth = 0.6f;                                        // rad, about world z
  float elevation = 0.35f;                                     // rad, in (-pi/2, pi/2)
  float fovy = 0.8f;                                           // vertical field of view, rad
  float near_clip = 0.05f;                                     // m
  float far_clip = 100.0f;                                     // m

  /// World position of the eye.
  Eigen::Vector3f eye() const;
  /// World-to-camera transform (OpenGL convention: camera looks down its -z), (4x4).
  Eigen::Matrix4f view() const;
  /// Perspective projection for a viewport of the given aspect (width / height), (4x4).
  Eigen::Matrix4f projection(float aspect) const;
  /// Pixel (x right, y down, origin top-left) where a world point lands in a width x height
  /// image, or empty when the point is behind the camera.
  std::optional<Eigen::Vector2f> project(const Eigen::Vector3f& p_world, int width,
                                         int height) const;

  /// Rotates about the target by the given angles (rad); elevation is kept within +-1.5 rad.
  void orbit(float d_azimuth, float d_elevation);
  /// Multiplies the distance by `factor` (> 1 moves away), kept within [0.3, 50] m.
  void zoom(float factor);
};

}  // namespace corniche::render
