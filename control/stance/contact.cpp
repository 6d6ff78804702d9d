#include "control/stance/contact.hpp"

#include <cmath>

namespace corniche::stance {

std::vector<CopRow> cop_rows(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<CopRow> rows(polygon.size());
  const std::size_t n = polygon.size();
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector2d& v = polygon[j];
    const Eigen::Vector2d e = polygon[(j + 1) % n] - v;
    rows[j].coeffs = Eigen::Vector3d(e.x(), e.y(), e.y() * v.x() - e.x() * v.y());
  }
  return rows;
}

std::string check_polygon(const std::vector<Eigen::Vector2d>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return "a contact polygon needs at least 3 vertices";
  double area2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!polygon[j].allFinite()) return "polygon vertex is not finite";
    const Eigen::Vector2d& a = polygon[j];
    const Eigen::Vector2d& b = polygon[(j + 1) % n];
    const Eigen::Vector2d& c = polygon[(j + 2) % n];
    area2 += a.x() * b.y() - b.x() * a.y();
    const double turn = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
    if (turn < -1e-12) return "polygon is not convex and counter-clockwise";
  }
  if (area2 <= 1e-12) return "polygon has no area or is clockwise";
  return {};
}

bool same_contact(const Contact& a, const Contact& b) {
  if (a.robot_surface != b.robot_surface || a.environment_surface != b.environment_surface)
    return false;
  if ((a.pose.translation() - b.pose.translation()).norm() > 1e-3) return false;
  const Eigen::AngleAxisd d(a.pose.linear().transpose() * b.pose.linear());
  return std::abs(d.angle()) <= 1e-3;
}

}  // namespace corniche::stance
