// Cost of the collision velocity dampers (control/wholebody/collision.hpp) on Mistral with its
// 9 self pairs and the forearms against the corniche terrain (10 environment pairs): one
// update() per whole-body step in half-sitting (no pair within the interval), and with
// the left hand 2-4 cm from the chest (one more row); the pairs keep their last normal to
// warm-start GJK, as in the closed loop; plus single GJK queries.
#include <benchmark/benchmark.h>

#include "control/model/all_terms.hpp"
#include "control/scene/parse.hpp"
#include "control/wholebody/collision.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;

namespace {

struct Fixture {
  cm::RobotDescription robot =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  corniche::scene::Scene scene =
      corniche::scene::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/corniche.yaml");
  Eigen::VectorXd q_rest, q_near, v;
  Fixture() {
    const cm::Model& m = robot.model;
    q_rest = q_near = robot.q_half_sitting;
    v = Eigen::VectorXd::Constant(m.nv, 0.01);
    cw::CollisionDampers col(m, robot, cw::DamperSettings{});
    cm::Data d(m);
    int pair = 0;  // l_hand-chest is the first self pair of mistral.yaml
    double dist = 1.0;
    for (double pitch = -1.5; pitch <= -0.3 && !(dist < 0.04 && dist > 0.02); pitch += 0.05)
      for (double elbow = -2.2; elbow <= -0.5 && !(dist < 0.04 && dist > 0.02); elbow += 0.05) {
        q_near(7 + m.jointId("l_shoulder_pitch")) = pitch;
        q_near(7 + m.jointId("l_shoulder_yaw")) = -0.8;
        q_near(7 + m.jointId("l_elbow")) = elbow;
        cm::computeAllTerms(m, d, q_near, v);
        dist = col.pair_distance(d, pair).distance;
      }
  }
};

void run_update(benchmark::State& state, bool near) {
  static Fixture f;
  const cm::Model& m = f.robot.model;
  cw::CollisionDampers col(m, f.robot, cw::DamperSettings{});
  col.set_environment(f.scene, f.scene.stances);
  cm::Data d(m);
  cm::computeAllTerms(m, d, near ? f.q_near : f.q_rest, f.v);
  int rows = 0;
  for (auto _ : state) {
    rows = col.update(d, f.v, 1e-3);
    benchmark::DoNotOptimize(rows);
  }
  state.counters["pairs"] = static_cast<double>(col.pairs().size());
  state.counters["rows"] = rows;
}

void BM_CollisionUpdateHalfSitting(benchmark::State& state) {
  run_update(state, false);
}
BENCHMARK(BM_CollisionUpdateHalfSitting)->Unit(benchmark::kMicrosecond);

void BM_CollisionUpdateHandNearChest(benchmark::State& state) {
  run_update(state, true);
}
BENCHMARK(BM_CollisionUpdateHandNearChest)->Unit(benchmark::kMicrosecond);

Eigen::Isometry3d placed(const Eigen::Vector3d& p, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// One GJK query between two placed shapes (no warm start), the query the dampers make per pair.
void run_gjk(benchmark::State& state, const cw::ConvexShape& a, const Eigen::Isometry3d& Xa,
             const cw::ConvexShape& b, const Eigen::Isometry3d& Xb) {
  int it = 0;
  for (auto _ : state) {
    const auto r = cw::distance(a, Xa, b, Xb);
    it = r.iterations;
    benchmark::DoNotOptimize(r.distance);
  }
  state.counters["iterations"] = it;
}

void BM_GjkBoxBox(benchmark::State& state) {
  run_gjk(state, cw::ConvexShape::box(Eigen::Vector3d(0.08, 0.04, 0.1)),
          placed(Eigen::Vector3d(0.2, 0.1, 0.05), 0.7, Eigen::Vector3d(1, 2, 3)),
          cw::ConvexShape::box(Eigen::Vector3d(0.2, 0.28, 0.34)),
          placed(Eigen::Vector3d::Zero(), 0.2, Eigen::Vector3d(0, 0, 1)));
}
BENCHMARK(BM_GjkBoxBox)->Unit(benchmark::kNanosecond);

void BM_GjkCylinderBox(benchmark::State& state) {
  run_gjk(state, cw::ConvexShape::cylinder(0.04, 0.12),
          placed(Eigen::Vector3d(0.1, 0.05, 0.1), 1.2, Eigen::Vector3d(1, 0.3, 0)),
          cw::ConvexShape::box(Eigen::Vector3d(2.3, 0.16, 0.04)),
          placed(Eigen::Vector3d::Zero(), 0.0, Eigen::Vector3d(0, 0, 1)));
}
BENCHMARK(BM_GjkCylinderBox)->Unit(benchmark::kNanosecond);

}  // namespace
BENCHMARK_MAIN();
