// The whole-body step (model update + QP build + solve) on Mistral with two sole contacts,
// as the controller runs it every cycle (warm-started, state changing a little each cycle).
#include <benchmark/benchmark.h>

#include <cmath>

#include "control/model/center_of_mass.hpp"
#include "control/wholebody/wholebody_controller.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;

namespace {

struct Fixture {
  cm::RobotDescription robot =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  cw::WholeBodyReference ref;
  Eigen::VectorXd q, v;
  Fixture() {
    q = robot.q_half_sitting;
    v = Eigen::VectorXd::Zero(robot.model.nv);
    cm::Data d(robot.model);
    ref.com = cm::centerOfMass(robot.model, d, q) + Eigen::Vector3d(0.01, 0.0, 0.0);
    ref.posture = q;
    ref.n_contacts = 2;
    ref.contacts[0].surface = 0;
    ref.contacts[1].surface = 1;
  }
};

void BM_WholeBodyStepTwoContacts(benchmark::State& state) {
  static Fixture f;
  cw::WholeBodyController wbc(f.robot.model, f.robot, cw::ControllerConfig{});
  Eigen::VectorXd v = f.v;
  long i = 0;
  for (auto _ : state) {
    v.tail(f.robot.model.nj).setConstant(1e-3 * static_cast<double>(i++ % 7));
    const auto r = wbc.step(f.q, v, f.ref, 1e-3);
    benchmark::DoNotOptimize(r.status);
  }
}
BENCHMARK(BM_WholeBodyStepTwoContacts)->Unit(benchmark::kMicrosecond);

void BM_WholeBodyStepSwing(benchmark::State& state) {
  static Fixture f;
  cw::WholeBodyController wbc(f.robot.model, f.robot, cw::ControllerConfig{});
  cw::WholeBodyReference ref = f.ref;
  ref.n_contacts = 1;
  ref.n_targets = 1;
  ref.targets[0].frame = f.robot.contacts[1].frame_id;
  ref.targets[0].position = Eigen::Vector3d(0.05, -0.09, 0.05);
  ref.targets[0].position_weight = 20.0;
  ref.targets[0].orientation_weight = 150.0;
  for (auto _ : state) {
    const auto r = wbc.step(f.q, f.v, ref, 1e-3);
    benchmark::DoNotOptimize(r.status);
  }
}
BENCHMARK(BM_WholeBodyStepSwing)->Unit(benchmark::kMicrosecond);

// As in closed loop: the configuration moves every cycle (M, J, H change: no factor reuse);
// arg 1 = τ eliminated (the reduced QP), 0 = eq. (18) with τ variables (the reference).
void BM_WholeBodyStepMovingTwoContacts(benchmark::State& state) {
  static Fixture f;
  cw::ControllerConfig config;
  config.eliminate_torques = state.range(0) != 0;
  cw::WholeBodyController wbc(f.robot.model, f.robot, config);
  Eigen::VectorXd q = f.q, v = f.v;
  long i = 0;
  for (auto _ : state) {
    const double s = 1e-3 * static_cast<double>(i++ % 11);
    for (int j = 0; j < f.robot.model.nj; ++j) q(7 + j) = f.q(7 + j) + s * std::sin(1.0 + j);
    v.tail(f.robot.model.nj).setConstant(s);
    const auto r = wbc.step(q, v, f.ref, 5e-3);
    benchmark::DoNotOptimize(r.status);
  }
}
BENCHMARK(BM_WholeBodyStepMovingTwoContacts)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
