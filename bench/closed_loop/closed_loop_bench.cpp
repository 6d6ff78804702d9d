// The whole closed loop as corniche-server runs it (server/core's Loop with the Bullet plant and
// the whole-body brain, fast clock), without DDS, HTTP or rendering: the realtime factor and
// where a physics step's time goes.
//
//   BM_ClosedLoopPrefix/<scene>  the first kPrefixSeconds of the scene per iteration (usable
//                                with --benchmark_repetitions)
//   BM_ClosedLoopFull/<scene>    the whole scene to its end, once (--until-done)
//   BM_ClosedLoopPrefixCpuSplit/<scene>, BM_ClosedLoopFullCpuSplit/<scene>  the same with the
//                                physics and brain wrappers also read in thread CPU time
//
// Counters (per physics step, wall time, µs): physics_us (plant command + step + measure),
// wbc_us (whole-body step: model update + QP build + solve, from the controller's own timer),
// preview_us (replans), brain_rest_us (the rest of the brain: state machine, references,
// command integration), loop_rest_us (figures, events, snapshots); on a loaded machine read
// them as fractions of step_us. rtf = simulated s per CPU s of the loop thread (one core),
// rtf_wall = simulated s per wall s, loop_cpu_us = the loop thread's CPU time per step (one
// read before and after the run).
// Why the CPU split is not the default: a thread CPU clock read (clock_gettime of
// CLOCK_THREAD_CPUTIME_ID) is a system call, not a vDSO read like steady_clock. On this
// machine it costs ~1.5 µs of CPU (and ~9 µs of wall time when loaded) against ~0.1 µs, and
// the split read it 8 times per 1 ms step, which made the carry's rtf read 5-15 % under the
// server's (the *CpuSplit runs measure that cost: physics_cpu_us, brain_cpu_us).
// The whole-body rate is the default (ControllerConfig::wbc_period_steps) unless the
// environment variable CORNICHE_WBC_PERIOD=N is set; CORNICHE_ELIMINATE_TORQUES=1/0 picks the
// reduced QP / eq. (18) (default: ControllerConfig's).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>

#include "server/core/loop.hpp"
#include "server/core/world_factory.hpp"

namespace cc = corniche::core;

namespace {

constexpr double kPrefixSeconds = 5.0;
using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}

struct Split {
  bool cpu = false;  // also read the thread CPU clock around each call
  double physics_us = 0.0, brain_us = 0.0, physics_cpu_us = 0.0, brain_cpu_us = 0.0;
};

// Times one call: wall always, thread CPU only with split.cpu.
template <class F>
void timed(Split& split, double& wall_us, double& cpu_total_us, F&& f) {
  const auto t0 = Clock::now();
  const double c0 = split.cpu ? cpu_us() : 0.0;
  f();
  if (split.cpu) cpu_total_us += cpu_us() - c0;
  wall_us += us_since(t0);
}

// The plant and brain of the server, each call timed (steady_clock: a vDSO call, ~20 ns).
class TimedPlant final : public cc::Plant {
 public:
  TimedPlant(std::unique_ptr<cc::Plant> p, Split& s) : p_(std::move(p)), s_(s) {}
  const cc::RobotLayout& layout() const override { return p_->layout(); }
  double dt() const override { return p_->dt(); }
  void reset() override { p_->reset(); }
  void command(const cc::JointTargets& t) override {
    timed(s_, s_.physics_us, s_.physics_cpu_us, [&] { p_->command(t); });
  }
  void step() override {
    timed(s_, s_.physics_us, s_.physics_cpu_us, [&] { p_->step(); });
  }
  void measure(cc::PlantState& out) const override {
    timed(s_, s_.physics_us, s_.physics_cpu_us, [&] { p_->measure(out); });
  }

 private:
  std::unique_ptr<cc::Plant> p_;
  Split& s_;
};

class TimedBrain final : public cc::Brain {
 public:
  TimedBrain(std::unique_ptr<cc::Brain> b, Split& s) : b_(std::move(b)), s_(s) {}
  void reset(const cc::PlantState& m) override { b_->reset(m); }
  void update(const cc::PlantState& m, double t, cc::JointTargets& out) override {
    timed(s_, s_.brain_us, s_.brain_cpu_us, [&] { b_->update(m, t, out); });
  }
  const cc::BrainStatus& status() const override { return b_->status(); }
  std::shared_ptr<const cc::StanceSequenceView> stances() const override { return b_->stances(); }
  cc::Reply apply(const cc::Command& c, std::uint64_t step,
                  const cc::PlantState& measured) override {
    return b_->apply(c, step, measured);
  }
  cc::BrainTimings timings() const override { return b_->timings(); }

 private:
  std::unique_ptr<cc::Brain> b_;
  Split& s_;
};

cc::WorldSpec spec() {
  cc::WorldSpec s;
  s.assets_dir = CORNICHE_SOURCE_DIR "/assets";
  if (const char* n = std::getenv("CORNICHE_WBC_PERIOD"); n != nullptr)
    s.controller.wbc_period_steps = std::max(1, std::atoi(n));
  if (const char* e = std::getenv("CORNICHE_ELIMINATE_TORQUES"); e != nullptr)
    s.controller.eliminate_torques = std::atoi(e) != 0;
  return s;
}

struct Totals {
  double sim_s = 0.0, wall_s = 0.0, steps = 0.0;
  double physics_us = 0.0, brain_us = 0.0, wbc_us = 0.0, preview_us = 0.0;
  double physics_cpu_us = 0.0, brain_cpu_us = 0.0, loop_cpu_us = 0.0;
  bool cpu_split = false;
  bool all_completed = true, any_fell = false;
};

// One run of `scene` (duration_s > 0: that prefix, else until done), outside the timer except
// the loop itself.
void run_once(benchmark::State& state, const std::string& scene, double duration_s, Totals& tot) {
  state.PauseTiming();
  Split split;
  split.cpu = tot.cpu_split;
  const cc::WorldFactory inner = cc::make_world_factory(spec());
  cc::WorldFactory timed = [&inner, &split](const std::filesystem::path& f) {
    cc::World w = inner(f);
    w.plant = std::make_unique<TimedPlant>(std::move(w.plant), split);
    w.brain = std::make_unique<TimedBrain>(std::move(w.brain), split);
    return w;
  };
  cc::LoopConfig cfg;
  cfg.clock = cc::ClockMode::Fast;
  cfg.duration_s = duration_s;
  cfg.until_done = duration_s <= 0.0;
  auto loop = std::make_unique<cc::Loop>(cfg, timed, cc::resolve_scene(scene, spec().assets_dir));
  split = Split{};  // building the world ran nothing timed, but be sure
  split.cpu = tot.cpu_split;
  state.ResumeTiming();
  const double cpu0 = cpu_us();
  const cc::RunResult r = loop->run();
  tot.loop_cpu_us += cpu_us() - cpu0;
  state.PauseTiming();
  tot.sim_s += r.sim_time_s;
  tot.wall_s += r.wall_s;
  tot.steps += static_cast<double>(r.ticks);
  tot.physics_us += split.physics_us;
  tot.brain_us += split.brain_us;
  tot.physics_cpu_us += split.physics_cpu_us;
  tot.brain_cpu_us += split.brain_cpu_us;
  tot.wbc_us += 1e3 * r.timings.wbc_ms_total;
  tot.preview_us += 1e3 * r.timings.preview_ms_total;
  tot.all_completed = tot.all_completed && (duration_s > 0.0 || r.completed);
  tot.any_fell = tot.any_fell || r.fell;
  loop.reset();  // the world's destruction is not the loop's time
  state.ResumeTiming();
}

void report(benchmark::State& state, const Totals& t) {
  const double n = std::max(1.0, t.steps);
  state.counters["rtf"] = benchmark::Counter(t.sim_s, benchmark::Counter::kIsRate);
  state.counters["rtf_wall"] = t.wall_s > 0.0 ? t.sim_s / t.wall_s : 0.0;
  state.counters["sim_s"] = t.sim_s / static_cast<double>(state.iterations());
  state.counters["physics_us"] = t.physics_us / n;
  state.counters["wbc_us"] = t.wbc_us / n;
  state.counters["preview_us"] = t.preview_us / n;
  state.counters["brain_rest_us"] = (t.brain_us - t.wbc_us - t.preview_us) / n;
  state.counters["loop_rest_us"] = (1e6 * t.wall_s - t.physics_us - t.brain_us) / n;
  state.counters["step_us"] = 1e6 * t.wall_s / n;
  state.counters["loop_cpu_us"] = t.loop_cpu_us / n;
  if (t.cpu_split) {
    state.counters["physics_cpu_us"] = t.physics_cpu_us / n;
    state.counters["brain_cpu_us"] = t.brain_cpu_us / n;
  }
  if (!t.all_completed || t.any_fell)
    state.SkipWithError(t.any_fell ? "the robot fell" : "the scene did not complete");
}

void prefix(benchmark::State& state, const char* scene, bool cpu_split) {
  Totals t;
  t.cpu_split = cpu_split;
  for (auto _ : state) run_once(state, scene, kPrefixSeconds, t);
  report(state, t);
}

void full(benchmark::State& state, const char* scene, bool cpu_split) {
  Totals t;
  t.cpu_split = cpu_split;
  for (auto _ : state) run_once(state, scene, 0.0, t);
  report(state, t);
}

void BM_ClosedLoopPrefix(benchmark::State& state, const char* scene) {
  prefix(state, scene, false);
}
void BM_ClosedLoopFull(benchmark::State& state, const char* scene) {
  full(state, scene, false);
}
void BM_ClosedLoopPrefixCpuSplit(benchmark::State& state, const char* scene) {
  prefix(state, scene, true);
}
void BM_ClosedLoopFullCpuSplit(benchmark::State& state, const char* scene) {
  full(state, scene, true);
}

#define CORNICHE_SCENE_BENCH(scene)                             \
  BENCHMARK_CAPTURE(BM_ClosedLoopPrefix, scene, #scene)         \
      ->Unit(benchmark::kMillisecond)                           \
      ->Iterations(1);                                          \
  BENCHMARK_CAPTURE(BM_ClosedLoopFull, scene, #scene)           \
      ->Unit(benchmark::kMillisecond)                           \
      ->Iterations(1)                                           \
      ->Repetitions(1);                                         \
  BENCHMARK_CAPTURE(BM_ClosedLoopPrefixCpuSplit, scene, #scene) \
      ->Unit(benchmark::kMillisecond)                           \
      ->Iterations(1);                                          \
  BENCHMARK_CAPTURE(BM_ClosedLoopFullCpuSplit, scene, #scene)   \
      ->Unit(benchmark::kMillisecond)                           \
      ->Iterations(1)                                           \
      ->Repetitions(1)

CORNICHE_SCENE_BENCH(flat);
CORNICHE_SCENE_BENCH(flat_long);
CORNICHE_SCENE_BENCH(corniche);
CORNICHE_SCENE_BENCH(carry);

}  // namespace
BENCHMARK_MAIN();
