// Physics step time at a 1 ms step: Mistral (primitive shapes) standing, Mistral tapping a
// foot (contacts made and broken every 0.4 s), and JVRC-1 (mesh hulls) standing; each also with
// the stock step (Bullet's own solver, narrow phase and limit constraints) as the reference.
// Run: build*/bin/bench_sim --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "control/model/robot_description.hpp"
#include "control/scene/parse.hpp"
#include "server/sim/world.hpp"

namespace {

using namespace corniche;

const scene::Scene& floor_scene() {
  static const scene::Scene s =
      scene::parse_scene("terrain:\n  - {type: plane, name: floor, friction: 0.8}\n", "bench.yaml",
                         std::filesystem::path(CORNICHE_SOURCE_DIR) / "assets/scenes");
  return s;
}

const model::RobotDescription& mistral() {
  static const model::RobotDescription r =
      model::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  return r;
}

// This step's options, or the stock step's (Bullet's solver, narrow phase and limit
// constraints, as before the shortcuts of contact_solver/near_phase/joint_limits).
sim::WorldOptions step_options(bool stock) {
  sim::WorldOptions o;
  o.shared_contact_basis = !stock;
  o.skip_far_plane_pairs = !stock;
  o.limit_rows = !stock;
  return o;
}

void run_standing(benchmark::State& state, const model::RobotDescription& r, int iterations,
                  bool limits, sim::WorldOptions o = {}) {
  o.solver_iterations = iterations;
  o.joint_limits = limits;
  sim::World w(r, floor_scene(), o);
  for (int k = 0; k < 500; ++k) w.step();  // settled contacts, warm caches
  for (auto _ : state) w.step();
  state.counters["sim_s_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * o.dt,
                                                     benchmark::Counter::kIsRate);
}

void BM_MistralStanding(benchmark::State& state) {
  run_standing(state, mistral(), static_cast<int>(state.range(0)), state.range(1) != 0);
}
BENCHMARK(BM_MistralStanding)
    ->Args({30, 1})
    ->Args({10, 1})
    ->Args({30, 0})
    ->Unit(benchmark::kMicrosecond);

// The step as it was before the shortcuts: the same-process reference for the figures above.
void BM_MistralStandingStock(benchmark::State& state) {
  run_standing(state, mistral(), 30, true, step_options(true));
}
BENCHMARK(BM_MistralStandingStock)->Unit(benchmark::kMicrosecond);

void BM_MistralFootTapping(benchmark::State& state) {
  // the right leg flexes at hip and knee with a 0.4 s period: the right sole leaves and
  // touches the floor again every cycle
  sim::World w(mistral(), floor_scene(), step_options(state.range(0) == 0));
  const model::Model& m = mistral().model;
  const int hip = m.jointId("r_hip_pitch"), knee = m.jointId("r_knee");
  const Eigen::VectorXd q0 = w.initial_q().tail(m.nj);
  Eigen::VectorXd q_ref = q0, v_ref = Eigen::VectorXd::Zero(m.nj);
  long k = 0;
  for (auto _ : state) {
    const double s = std::max(0.0, std::sin(2.0 * M_PI * 0.001 * static_cast<double>(k) / 0.4));
    q_ref[hip] = q0[hip] - 0.15 * s;
    q_ref[knee] = q0[knee] + 0.3 * s;
    w.set_position_targets(q_ref, v_ref);
    w.step();
    if (++k == 2000) {  // reset before the robot drifts off balance
      state.PauseTiming();
      w.reset();
      k = 0;
      state.ResumeTiming();
    }
  }
}
// 1: this step, 0: the stock step
BENCHMARK(BM_MistralFootTapping)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

void BM_JvrcStanding(benchmark::State& state) {
  const std::string yaml = CORNICHE_SOURCE_DIR "/tests/control/model/data/jvrc1.yaml";
  if (!std::filesystem::exists(CORNICHE_SHARED_DIR "/robots/jvrc1/urdf/jvrc1.urdf")) {
    state.SkipWithError("JVRC-1 not found in ../shared/robots/jvrc1");
    return;
  }
  static const model::RobotDescription r = model::loadRobotDescription(yaml);
  run_standing(state, r, 30, true, step_options(state.range(0) == 0));
}
// 1: this step, 0: the stock step
BENCHMARK(BM_JvrcStanding)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
