// Shared set-up of the simulation tests: Mistral (or JVRC-1) and inline scenes.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>

#include "control/model/robot_description.hpp"
#include "control/scene/parse.hpp"
#include "server/sim/world.hpp"

namespace corniche::sim::testing {

inline std::string source(const std::string& rel) {
  return (std::filesystem::path(CORNICHE_SOURCE_DIR) / rel).string();
}

/// Mistral's description, loaded once per test binary.
inline const model::RobotDescription& mistral() {
  static const model::RobotDescription r =
      model::loadRobotDescription(source("assets/robots/mistral.yaml"));
  return r;
}

/// A scene parsed from text, resolved as if it sat in assets/scenes/.
inline scene::Scene scene_from(const std::string& yaml) {
  return scene::parse_scene(yaml, "inline.yaml", source("assets/scenes"));
}

/// Flat floor, robot at the origin.
inline scene::Scene flat_floor() {
  return scene_from("terrain:\n  - {type: plane, name: floor, friction: 0.8}\n");
}

/// Flat floor and a 2 kg, 6 cm box resting on the left foot's top (it lands there from 1 cm).
inline scene::Scene box_on_left_foot() {
  return scene_from(R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
objects:
  - {name: box, size: [0.06, 0.06, 0.06], mass: 2, position: [0.09, 0.11, 0.09], friction: 0.6}
)");
}

/// A random configuration (nq): base within 1 m of (0, 0, 1), any orientation, joints
/// uniform within their limits clipped to +-2 rad.
inline Eigen::VectorXd random_q(const model::Model& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(m.nq);
  q.head<3>() << u(rng), u(rng), 1.0 + u(rng);
  Eigen::Quaterniond r(u(rng), u(rng), u(rng), u(rng));
  r.normalize();
  q.segment<4>(3) << r.x(), r.y(), r.z(), r.w();
  for (int j = 0; j < m.nj; ++j) {
    const double lo = std::max(m.q_lower[j], -2.0), hi = std::min(m.q_upper[j], 2.0);
    q[7 + j] = lo + (hi - lo) * 0.5 * (1.0 + u(rng));
  }
  return q;
}

}  // namespace corniche::sim::testing
