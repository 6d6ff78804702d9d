#include "control/wholebody/generators.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "control/scene/geometry.hpp"

namespace corniche::wholebody {

namespace {

// Unit edges of the pyramid inscribed in the cone |f_t| ≤ μ f_z, at 45° so that the pyramid is
// the square |f_x|, |f_y| ≤ μ/√2 f_z (conservative against Coulomb's circular cone).
Eigen::Vector3d cone_edge(int j, double mu) {
  const double a = mu / std::sqrt(2.0);
  const double sx = (j == 0 || j == 3) ? 1.0 : -1.0;
  const double sy = (j < 2) ? 1.0 : -1.0;
  return Eigen::Vector3d(sx * a, sy * a, 1.0).normalized();
}

}  // namespace

void contact_generators(const Eigen::Ref<const Eigen::Matrix2Xd>& vertices, double mu,
                        Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> W) {
  const int nv = static_cast<int>(vertices.cols());
  for (int k = 0; k < nv; ++k) {
    const Eigen::Vector3d p(vertices(0, k), vertices(1, k), 0.0);
    for (int j = 0; j < kConeEdges; ++j) {
      const Eigen::Vector3d f = cone_edge(j, mu);
      W.col(kConeEdges * k + j).head<3>() = f;
      W.col(kConeEdges * k + j).tail<3>() = p.cross(f);
    }
  }
}

void point_contact_generators(double mu, Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> W) {
  for (int j = 0; j < kConeEdges; ++j) {
    W.col(j).head<3>() = cone_edge(j, mu);
    W.col(j).tail<3>().setZero();
  }
}

bool wrench_in_contact_cone(const Eigen::Matrix<double, 6, 1>& w,
                            const Eigen::Ref<const Eigen::Matrix2Xd>& vertices, double mu,
                            double tol) {
  const double fz = w(2);
  if (fz <= 0.0) return false;
  const double scale = tol * std::max(fz, 1.0);
  if (std::hypot(w(0), w(1)) > mu * fz + scale) return false;
  // CoP of a planar contact about the frame origin: (-m_y, m_x) / f_z.
  const Eigen::Vector2d cop(-w(4) / fz, w(3) / fz);
  const double len_tol = tol * 10.0 + 1e-4;  // metres of slack on the CoP (sensor noise)
  return scene::inside_convex_polygon(cop, vertices, len_tol);
}

}  // namespace corniche::wholebody
