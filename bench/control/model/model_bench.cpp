// Timings of the rigid-body algorithms on Mistral and JVRC-1 (Google Benchmark).
// Random states are prepared once, outside the timed loops; each iteration takes the next one.
// Run: build/bin/model_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "control/model/all_terms.hpp"
#include "control/model/center_of_mass.hpp"
#include "control/model/centroidal.hpp"
#include "control/model/configuration.hpp"
#include "control/model/crba.hpp"
#include "control/model/forward_dynamics.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/rnea.hpp"
#include "control/model/robot_description.hpp"

namespace cm = corniche::model;

namespace {

struct Fixture {
  cm::RobotDescription desc;
  std::vector<Eigen::VectorXd> q, v, a;
  std::vector<int> contact_frames;  // 4: both soles, both palms
  explicit Fixture(const std::string& yaml) : desc(cm::loadRobotDescription(yaml)) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 64; ++k) {
      q.push_back(cm::randomConfiguration(desc.model, rng));
      Eigen::VectorXd x(desc.model.nv), y(desc.model.nv);
      for (int i = 0; i < x.size(); ++i) x(i) = u(rng), y(i) = u(rng);
      v.push_back(x);
      a.push_back(y);
    }
    for (const char* c : {"left_foot", "right_foot", "left_hand", "right_hand"})
      contact_frames.push_back(desc.contact(c)->frame_id);
  }
};

// One fixture per robot, loaded on first use; nullptr when the robot is absent.
Fixture* fixture(const std::string& robot) {
  static std::map<std::string, std::unique_ptr<Fixture>> cache;
  auto it = cache.find(robot);
  if (it != cache.end()) return it->second.get();
  std::string yaml =
      robot == "mistral"
          ? std::string(CORNICHE_SOURCE_DIR) + "/assets/robots/mistral.yaml"
          : std::string(CORNICHE_SOURCE_DIR) + "/tests/control/model/data/jvrc1.yaml";
  if (robot != "mistral" &&
      !std::filesystem::exists(std::string(CORNICHE_SHARED_DIR) + "/robots/jvrc1/urdf/jvrc1.urdf"))
    return cache[robot] = nullptr, nullptr;
  return (cache[robot] = std::make_unique<Fixture>(yaml)).get();
}

template <class F>
void run(benchmark::State& state, const std::string& robot, F&& body) {
  Fixture* f = fixture(robot);
  if (!f) {
    state.SkipWithError("JVRC-1 not found in ../shared/robots/jvrc1");
    return;
  }
  cm::Data data(f->desc.model);
  size_t k = 0;
  for (auto _ : state) {
    body(*f, data, k);
    benchmark::ClobberMemory();
    k = (k + 1) % f->q.size();
  }
  state.counters["nv"] = f->desc.model.nv;
}

void Rnea(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(cm::rnea(f.desc.model, d, f.q[k], f.v[k], f.a[k]).data());
  });
}
void Crba(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(cm::crba(f.desc.model, d, f.q[k]).data());
  });
}
void NonLinearEffects(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(cm::nonLinearEffects(f.desc.model, d, f.q[k], f.v[k]).data());
  });
}
void ContactJacobians4(benchmark::State& s, std::string robot) {
  cm::Matrix6Xd J(6, fixture(robot) ? fixture(robot)->desc.model.nv : 6);
  run(s, robot, [&](Fixture& f, cm::Data& d, size_t k) {
    cm::computeJointJacobians(f.desc.model, d, f.q[k]);
    for (int c : f.contact_frames) {
      cm::frameJacobian(f.desc.model, d, c, cm::ReferenceFrame::LocalWorldAligned, J);
      benchmark::DoNotOptimize(J.data());
    }
  });
}
void ComJacobian(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(cm::jacobianCenterOfMass(f.desc.model, d, f.q[k]).data());
  });
}
void CentroidalWithBias(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(
        cm::computeCentroidalMomentumTimeVariation(f.desc.model, d, f.q[k], f.v[k]).data());
  });
}
void ForwardDynamicsCholesky(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(cm::forwardDynamics(f.desc.model, d, f.q[k], f.v[k], f.a[k]).data());
  });
}
void Aba(benchmark::State& s, std::string robot) {
  run(s, robot, [](Fixture& f, cm::Data& d, size_t k) {
    benchmark::DoNotOptimize(cm::aba(f.desc.model, d, f.q[k], f.v[k], f.a[k]).data());
  });
}
// Everything one whole-body control cycle needs: M, h, CoM + Jacobian + bias, A_G + bias,
// and the Jacobians and J_dot v of the 4 contact frames.
void WholeBodyCycle(benchmark::State& s, std::string robot) {
  cm::Matrix6Xd J(6, fixture(robot) ? fixture(robot)->desc.model.nv : 6);
  run(s, robot, [&](Fixture& f, cm::Data& d, size_t k) {
    cm::computeAllTerms(f.desc.model, d, f.q[k], f.v[k]);
    for (int c : f.contact_frames) {
      cm::frameJacobian(f.desc.model, d, c, cm::ReferenceFrame::LocalWorldAligned, J);
      cm::Vector6d b =
          cm::frameAccelerationBias(f.desc.model, d, c, cm::ReferenceFrame::LocalWorldAligned);
      benchmark::DoNotOptimize(J.data());
      benchmark::DoNotOptimize(b.data());
    }
  });
}

#define CORNICHE_BENCH(fn)                                \
  BENCHMARK_CAPTURE(fn, mistral, std::string("mistral")); \
  BENCHMARK_CAPTURE(fn, jvrc1, std::string("jvrc1"))

CORNICHE_BENCH(Rnea);
CORNICHE_BENCH(Crba);
CORNICHE_BENCH(NonLinearEffects);
CORNICHE_BENCH(ContactJacobians4);
CORNICHE_BENCH(ComJacobian);
CORNICHE_BENCH(CentroidalWithBias);
CORNICHE_BENCH(ForwardDynamicsCholesky);
CORNICHE_BENCH(Aba);
CORNICHE_BENCH(WholeBodyCycle);

}  // namespace

BENCHMARK_MAIN();
