#include "server/render/camera.hpp"

#include <algorithm>
#include <cmath>

namespace corniche::render {

Eigen::Vector3f Camera::eye() const {
  const float ce = std::cos(elevation);
  return target + distance * Eigen::Vector3f(ce * std::cos(azimuth), ce * std::sin(azimuth),
                                             std::sin(elevation));
}

Eigen::Matrix4f Camera::view() const {
  // Camera axes: back (+z) points from target to eye, right = up x back, up' = back x right.
  const Eigen::Vector3f e = eye();
  const Eigen::Vector3f back = (e - target).normalized();
  Eigen::Vector3f right = Eigen::Vector3f::UnitZ().cross(back);
  if (right.squaredNorm() < 1e-12f) right = Eigen::Vector3f::UnitX();
  right.normalize();
  const Eigen::Vector3f up = back.cross(right);
  Eigen::Matrix4f V = Eigen::Matrix4f::Identity();
  V.block<1, 3>(0, 0) = right.transpose();
  V.block<1, 3>(1, 0) = up.transpose();
  V.block<1, 3>(2, 0) = back.transpose();
  V(0, 3) = -right.dot(e);
  V(1, 3) = -up.dot(e);
  V(2, 3) = -back.dot(e);
  return V;
}

Eigen::Matrix4f Camera::projection(float aspect) const {
  const float f = 1.0f / std::tan(0.5f * fovy);
  Eigen::Matrix4f P = Eigen::Matrix4f::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (far_clip + near_clip) / (near_clip - far_clip);
  P(2, 3) = 2.0f * far_clip * near_clip / (near_clip - far_clip);
  P(3, 2) = -1.0f;
  return P;
}

std::optional<Eigen::Vector2f> Camera::project(const Eigen::Vector3f& p_world, int width,
                                               int height) const {
  const Eigen::Vector4f clip = projection(static_cast<float>(width) / static_cast<float>(height)) *
                               view() * p_world.homogeneous();
  if (clip.w() <= 0.0f) return std::nullopt;
  const float ndc_x = clip.x() / clip.w(), ndc_y = clip.y() / clip.w();
  return Eigen::Vector2f(0.5f * (ndc_x + 1.0f) * width, 0.5f * (1.0f - ndc_y) * height);
}

void Camera::orbit(float d_azimuth, float d_elevation) {
  azimuth = std::remainder(azimuth + d_azimuth, 2.0f * static_cast<float>(M_PI));
  elevation = std::clamp(elevation + d_elevation, -1.5f, 1.5f);
}

void Camera::zoom(float factor) {
  if (!(factor > 0.0f)) return;
  distance = std::clamp(distance * factor, 0.3f, 50.0f);
}

}  // namespace corniche::render
