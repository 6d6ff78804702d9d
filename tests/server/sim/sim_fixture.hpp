// Shared set-up of the simulation tests: Mistral (or JVRC-1) and inline scenes.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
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

/// The largest differences between two runs of one scene (run_both).
struct RunGap {
  double q = 0.0, v = 0.0, force = 0.0, object = 0.0;  // rad or m, rad/s or m/s, N or N m, m
};

/// Steps both worlds `steps` times with the same PD targets (`targets` (nj), default the
/// initial joints; with `tap` the right hip and knee flex with a 0.4 s period, so the right
/// sole leaves and touches the floor) and returns the largest differences of q, v, the
/// surfaces' wrenches and the objects' positions.
inline RunGap run_both(World& a, World& b, int steps, bool tap,
                       const Eigen::VectorXd* targets = nullptr) {
  const model::Model& m = a.robot().model;
  const int hip = m.jointId("r_hip_pitch"), knee = m.jointId("r_knee");
  const Eigen::VectorXd q0 = targets != nullptr ? *targets : a.initial_q().tail(m.nj);
  Eigen::VectorXd q_ref = q0, v_ref = Eigen::VectorXd::Zero(m.nj);
  RunGap g;
  for (int k = 0; k < steps; ++k) {
    const double s = !tap ? 0.0 : std::max(0.0, std::sin(2.0 * M_PI * 1e-3 * k / 0.4));
    q_ref[hip] = q0[hip] - 0.15 * s;
    q_ref[knee] = q0[knee] + 0.3 * s;
    a.set_position_targets(q_ref, v_ref);
    b.set_position_targets(q_ref, v_ref);
    a.step();
    b.step();
    g.q = std::max(g.q, (a.q() - b.q()).cwiseAbs().maxCoeff());
    g.v = std::max(g.v, (a.v() - b.v()).cwiseAbs().maxCoeff());
    for (std::size_t c = 0; c < a.contacts().size(); ++c)
      g.force = std::max(g.force,
                         (a.contacts()[c].wrench - b.contacts()[c].wrench).cwiseAbs().maxCoeff());
    for (std::size_t o = 0; o < a.objects().size(); ++o)
      g.object =
          std::max(g.object, (a.objects()[o].pose.translation() - b.objects()[o].pose.translation())
                                 .cwiseAbs()
                                 .maxCoeff());
  }
  return g;
}

}  // namespace corniche::sim::testing
