// Fixed-length run of the physics step, for instruction counts that do not depend on the
// machine's load: 500 warm-up steps of Mistral standing, then N steps (standing, or with the
// right foot tapping), with this step or the stock one (Bullet's solver, narrow phase and
// limit constraints). Per-step instructions = (Ir(N) - Ir(0)) / N, e.g.
//   valgrind --tool=callgrind build-sim/bin/sim_step_driver new 1000 [tap]
//   valgrind --tool=callgrind build-sim/bin/sim_step_driver new 0
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "control/model/robot_description.hpp"
#include "control/scene/parse.hpp"
#include "server/sim/world.hpp"

int main(int argc, char** argv) {
  using namespace corniche;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s new|stock STEPS [tap]\n", argv[0]);
    return 2;
  }
  const bool stock = std::string(argv[1]) == "stock";
  const int n = std::atoi(argv[2]);
  const bool tap = argc > 3;
  const model::RobotDescription robot =
      model::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  const scene::Scene floor =
      scene::parse_scene("terrain:\n  - {type: plane, name: floor, friction: 0.8}\n", "flat.yaml",
                         std::filesystem::path(CORNICHE_SOURCE_DIR) / "assets/scenes");
  sim::WorldOptions o;
  o.shared_contact_basis = o.skip_far_plane_pairs = o.limit_rows = !stock;
  sim::World w(robot, floor, o);
  const model::Model& m = robot.model;
  const int hip = m.jointId("r_hip_pitch"), knee = m.jointId("r_knee");
  const Eigen::VectorXd q0 = w.initial_q().tail(m.nj);
  Eigen::VectorXd q_ref = q0, v_ref = Eigen::VectorXd::Zero(m.nj);
  for (int k = 0; k < 500; ++k) w.step();
  long iterations = 0;
  for (int k = 0; k < n; ++k) {
    if (tap) {
      const double s = std::max(0.0, std::sin(2.0 * M_PI * 1e-3 * k / 0.4));
      q_ref[hip] = q0[hip] - 0.15 * s;
      q_ref[knee] = q0[knee] + 0.3 * s;
      w.set_position_targets(q_ref, v_ref);
    }
    w.step();
    iterations += w.last_step_stats().solver_iterations;
  }
  std::printf("%s: %d steps, base z %.6f, %.1f solver iterations per step\n", argv[1], n, w.q()[2],
              n > 0 ? static_cast<double>(iterations) / n : 0.0);
  return 0;
}
