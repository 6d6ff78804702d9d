// Preview replan time (build + solve) in receding horizon on the paper's kinds of scenes:
// walking (20 samples over 3 s, 2 feet), the corniche (2 feet + a hand), carrying (mass change
// inside the window), 40 samples with 4 contacts, and walking with the default 4 contact slots
// (case 4: how the closed loop sizes the controller, 2 slots padded). structured:0 is the
// reference path (H formed, dense Cholesky). Each iteration replans 0.1 s later from
// the previous plan's state, warm-started; counters give the median and p99 per replan.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "control/preview/controller.hpp"
#include "tests/control/preview/scenarios.hpp"
#ifdef CORNICHE_BENCH_IPOPT
#include "control/qp/reference/ipopt_reference.hpp"
#endif

namespace corniche::preview {
namespace {

struct Case {
  Schedule schedule;
  Settings settings;
};

Case make_case(int which) {
  using namespace testing;
  Case c;
  std::vector<stance::Stance> st;
  switch (which) {
    case 0:
    case 2:
      st = walking_stances(8);
      c.settings.max_contacts = 2;
      break;
    case 4:  // walking with the default 4 slots, as the closed loop's controller is sized
      st = walking_stances(8);
      break;
    case 1:
      st = corniche_stances(4);
      c.settings.max_contacts = 3;
      break;
    default:
      st = four_contact_stances();
      c.settings.max_contacts = 4;
      c.settings.samples = 40;
      break;
  }
  std::vector<stance::Pickup> pickups;
  stance::StanceSequence seq = timed(std::move(st));
  if (which == 2) pickups.push_back({"box", 1.05, 2.0, {0.5, 0.0, 0.9}});
  c.schedule = make_schedule(seq, kMass, {0, 0, -9.81}, pickups);
  return c;
}

void record(benchmark::State& state, const char* name, std::vector<double>& ms, bool p99) {
  std::sort(ms.begin(), ms.end());
  if (ms.empty()) return;
  state.counters[std::string(name) + "_median_ms"] = ms[ms.size() / 2];
  if (p99)
    state.counters[std::string(name) + "_p99_ms"] =
        ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
}

void BM_Replan(benchmark::State& state) {
  Case c = make_case(static_cast<int>(state.range(0)));
  c.settings.structured_qp = state.range(1) != 0;  // 0: the dense reference path
  PreviewController ctl(c.settings);
  PreviewPlan plan = ctl.make_plan();
  MeasuredState m;
  m.com = c.schedule.com_reference.points.front();
  const double end = c.schedule.final_time + 1.0;
  std::vector<double> ms, build, solve;
  ms.reserve(1 << 16), build.reserve(1 << 16), solve.reserve(1 << 16);
  double t = 0.0;
  int failures = 0;
  for (auto _ : state) {
    const auto a = std::chrono::steady_clock::now();
    const ReplanResult r = ctl.replan(c.schedule, t, m, plan);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    failures += !r.ok();
    build.push_back(r.build_ms);
    solve.push_back(r.solve_ms);
    state.PauseTiming();
    t += 0.1;
    if (t > end) t = 0.0;
    const PlanPoint q = plan.sample(t);
    m.com = t == 0.0 ? c.schedule.com_reference.points.front() : q.com;
    m.com_velocity = t == 0.0 ? Eigen::Vector3d::Zero() : q.com_velocity;
    m.angular_momentum = t == 0.0 ? Eigen::Vector3d::Zero() : q.angular_momentum;
    state.ResumeTiming();
  }
  record(state, "replan", ms, true);
  record(state, "build", build, false);
  record(state, "solve", solve, false);
  state.counters["failures"] = failures;
  state.counters["variables"] = ctl.last_problem().g.size();
}

BENCHMARK(BM_Replan)
    ->ArgNames({"case", "structured"})
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 0}})
    ->Unit(benchmark::kMillisecond);

#ifdef CORNICHE_BENCH_IPOPT
// The same receding-horizon problems solved by IPOPT: iteration time = our build + IPOPT solve.
void BM_ReplanIpopt(benchmark::State& state) {
  const Case c = make_case(static_cast<int>(state.range(0)));
  PreviewController ctl(c.settings);
  PreviewPlan plan = ctl.make_plan();
  qp::reference::IpoptQp ipopt(1e-8);
  MeasuredState m;
  m.com = c.schedule.com_reference.points.front();
  const double end = c.schedule.final_time + 1.0;
  std::vector<double> ms;
  double t = 0.0;
  int failures = 0;
  for (auto _ : state) {
    const ReplanResult r = ctl.replan(c.schedule, t, m, plan);
    const qp::reference::IpoptResult ref = ipopt.solve(ctl.last_problem());
    failures += !ref.optimal;
    const double total = r.build_ms + ref.solve_ms;
    ms.push_back(total);
    state.SetIterationTime(total * 1e-3);
    t += 0.1;
    if (t > end) t = 0.0;
    const PlanPoint q = plan.sample(t);
    m.com = t == 0.0 ? c.schedule.com_reference.points.front() : q.com;
    m.com_velocity = t == 0.0 ? Eigen::Vector3d::Zero() : q.com_velocity;
    m.angular_momentum = t == 0.0 ? Eigen::Vector3d::Zero() : q.angular_momentum;
  }
  record(state, "ipopt_build_solve", ms, true);
  state.counters["failures"] = failures;
}

BENCHMARK(BM_ReplanIpopt)
    ->ArgName("case")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
#endif

}  // namespace
}  // namespace corniche::preview

BENCHMARK_MAIN();
