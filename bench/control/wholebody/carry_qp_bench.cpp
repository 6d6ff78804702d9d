// The whole-body QP (build + solve, WholeBodyQp::solve) on the real carry states: the carry
// scene runs in closed loop (server/core's Loop, Bullet plant, whole-body brain, fast clock)
// until the box has been held for kSkip whole-body cycles, its next kKeep QP inputs are
// recorded (WholeBodyQp::set_solve_observer), and the benchmarks replay them in order through
// one WholeBodyQp, as the controller runs it (warm-started from the previous cycle).
//
//   BM_CarryQp/1   the reduced QP (τ eliminated, the default)
//   BM_CarryQp/0   eq. (18), τ as variables (the reference formulation)
//
// Time: manual, around solve() only (copying the recorded input in is not the controller's
// cost). Counters: iterations (working-set changes per solve), n, n_eq (mean sizes),
// four_contacts (fraction of cycles with feet and palms in contact), fixed_forces / rounds (mean
// forces taken out as idle and solver rounds per cycle: WholeBodyQp::fixed_forces and
// elimination_rounds).
// carry_qp_record (this file with CORNICHE_CARRY_RECORD, linking the server's worlds) records;
// carry_qp_bench (the whole-body library only) replays a recording from CORNICHE_CARRY_FILE.
// The recorded window: CORNICHE_CARRY_SKIP / CORNICHE_CARRY_KEEP (cycles) override the defaults.
// CORNICHE_CARRY_FILE=PATH: load the recording from PATH if it exists, else record and save it
// there (so a recording made with one build of the simulator can be replayed by another).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <vector>

#include "control/wholebody/wholebody_qp.hpp"
#ifdef CORNICHE_CARRY_RECORD
#include "server/core/loop.hpp"
#include "server/core/world_factory.hpp"
namespace cc = corniche::core;
#endif

namespace cw = corniche::wholebody;

namespace {

struct Recording {
  cw::WholeBodySizes sizes;
  std::vector<cw::WholeBodyInput> inputs;
  int skip = 400, keep = 400, held = 0, calls = 0;
};

#ifdef CORNICHE_CARRY_RECORD
void record(const cw::WholeBodyQp& qp, const corniche::qp::Result&, void* user) {
  auto& rec = *static_cast<Recording*>(user);
  ++rec.calls;
  if (!qp.input().has_object) return;
  if (rec.held++ < rec.skip || static_cast<int>(rec.inputs.size()) >= rec.keep) return;
  rec.sizes = qp.sizes();
  rec.inputs.push_back(qp.input());
}
#endif

int env_int(const char* name, int fallback) {
  const char* s = std::getenv(name);
  return s != nullptr ? std::atoi(s) : fallback;
}

// Binary dump of the recorded inputs (doubles and ints in a fixed order, native endianness).
class Io {
 public:
  Io(std::fstream& f, bool write) : f_(f), write_(write) {}
  void num(int& v) { raw(&v, sizeof v); }
  void num(double& v) { raw(&v, sizeof v); }
  void flag(bool& v) {
    int i = v ? 1 : 0;
    num(i);
    v = i != 0;
  }
  template <typename Derived>
  void mat(Eigen::PlainObjectBase<Derived>& m) {
    int r = static_cast<int>(m.rows()), c = static_cast<int>(m.cols());
    num(r);
    num(c);
    if (!write_) m.resize(r, c);
    raw(m.data(), sizeof(typename Derived::Scalar) * static_cast<std::size_t>(m.size()));
  }
  bool ok() const { return static_cast<bool>(f_); }

 private:
  void raw(void* p, std::size_t n) {
    if (write_)
      f_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
    else
      f_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
  }
  std::fstream& f_;
  bool write_;
};

void serialize(Io& io, Recording& r) {
  cw::WholeBodySizes& s = r.sizes;
  for (int* v : {&s.nv, &s.max_contacts, &s.max_generators, &s.max_tasks, &s.max_dampers})
    io.num(*v);
  int count = static_cast<int>(r.inputs.size());
  io.num(count);
  r.inputs.resize(static_cast<std::size_t>(count));
  for (cw::WholeBodyInput& in : r.inputs) {
    for (auto* m : {&in.M}) io.mat(*m);
    for (auto* v :
         {&in.h, &in.qdd_lo, &in.qdd_hi, &in.tau_max, &in.posture_rhs, &in.posture_weight})
      io.mat(*v);
    int nc = static_cast<int>(in.contacts.size()), nt = static_cast<int>(in.tasks.size()),
        nd = static_cast<int>(in.dampers.size());
    io.num(nc);
    io.num(nt);
    io.num(nd);
    in.contacts.resize(static_cast<std::size_t>(nc));
    in.tasks.resize(static_cast<std::size_t>(nt));
    in.dampers.resize(static_cast<std::size_t>(nd));
    for (cw::ContactInput& c : in.contacts) {
      io.mat(c.J);
      io.mat(c.Jdot_v);
      io.mat(c.twist);
      io.mat(c.W);
      io.num(c.n_gen);
      io.flag(c.on_object);
      io.mat(c.J_object);
      io.mat(c.Jdot_v_object);
      io.mat(c.twist_object);
      for (double* v : {&c.normal_force_target, &c.normal_force_weight, &c.force_weight})
        io.num(*v);
    }
    for (cw::TaskInput& t : in.tasks) {
      io.num(t.rows);
      io.mat(t.J);
      io.mat(t.rhs);
      io.mat(t.weight);
      io.flag(t.active);
    }
    for (cw::DamperRow& d : in.dampers) {
      io.mat(d.J);
      io.num(d.lower);
    }
    io.num(in.n_contacts);
    io.num(in.n_dampers);
    io.flag(in.has_object);
    io.flag(in.eliminate_torques);
    io.mat(in.M_object);
    io.mat(in.h_object);
    for (double* v :
         {&in.object_acc_weight, &in.lambda_reg, &in.tau_reg, &in.qdd_reg, &in.contact_damping})
      io.num(*v);
  }
}

void run_carry(Recording& r);

const Recording& carry_recording() {
  static const std::unique_ptr<Recording> rec = [] {
    auto r = std::make_unique<Recording>();
    r->skip = env_int("CORNICHE_CARRY_SKIP", r->skip);
    r->keep = env_int("CORNICHE_CARRY_KEEP", r->keep);
    const char* file = std::getenv("CORNICHE_CARRY_FILE");
    if (file != nullptr) {
      std::fstream in(file, std::ios::in | std::ios::binary);
      if (in) {
        Io io(in, false);
        serialize(io, *r);
        std::fprintf(stderr, "carry: %zu held whole-body cycles loaded from %s%s\n",
                     r->inputs.size(), file, io.ok() ? "" : " (truncated)");
        if (!io.ok()) r->inputs.clear();
        return r;
      }
    }
    run_carry(*r);
    if (file != nullptr && !r->inputs.empty()) {
      std::fstream out(file, std::ios::out | std::ios::binary | std::ios::trunc);
      Io io(out, true);
      serialize(io, *r);
    }
    return r;
  }();
  return *rec;
}

void run_carry(Recording& rec) {
  Recording* r = &rec;
#ifndef CORNICHE_CARRY_RECORD
  (void)r;
  std::fprintf(stderr,
               "carry: no recording (set CORNICHE_CARRY_FILE to one carry_qp_record made)\n");
#else
  {
    cc::WorldSpec spec;
    spec.assets_dir = CORNICHE_SOURCE_DIR "/assets";
    cc::LoopConfig cfg;
    cfg.clock = cc::ClockMode::Fast;
    cfg.duration_s = 20.0;
    cw::WholeBodyQp::set_solve_observer(&record, r);
    {
      cc::Loop loop(cfg, cc::make_world_factory(spec), cc::resolve_scene("carry", spec.assets_dir));
      const cc::RunResult res = loop.run();
      std::fprintf(stderr, "carry: %.2f s simulated, %d whole-body solves%s\n", res.sim_time_s,
                   r->calls, res.fell ? " (fell)" : "");
    }
    cw::WholeBodyQp::set_solve_observer(nullptr, nullptr);
    std::fprintf(stderr, "carry: recorded %zu held whole-body cycles (after %d)\n",
                 r->inputs.size(), r->skip);
  }
#endif
}

void BM_CarryQp(benchmark::State& state) {
  const Recording& rec = carry_recording();
  if (rec.inputs.empty()) {
    state.SkipWithError("no held cycle recorded");
    return;
  }
  cw::WholeBodyQp qp(rec.sizes);
  std::size_t i = 0;
  double iterations = 0.0, n = 0.0, n_eq = 0.0, four = 0.0, solves = 0.0, fixed = 0.0, rounds = 0.0;
  for (auto _ : state) {
    qp.input() = rec.inputs[i];
    qp.input().eliminate_torques = state.range(0) != 0;
    i = (i + 1) % rec.inputs.size();
    const auto t0 = std::chrono::steady_clock::now();
    const corniche::qp::Result r = qp.solve();
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (r.status != corniche::qp::Status::Optimal) {
      state.SkipWithError(r.message);
      return;
    }
    iterations += r.iterations;
    fixed += qp.fixed_forces();
    rounds += qp.elimination_rounds();
    n += static_cast<double>(qp.problem().H.rows());
    n_eq += static_cast<double>(qp.problem().A_eq.rows());
    four += qp.input().n_contacts >= 4 ? 1.0 : 0.0;
    solves += 1.0;
  }
  state.counters["iterations"] = iterations / solves;
  state.counters["n"] = n / solves;
  state.counters["n_eq"] = n_eq / solves;
  state.counters["four_contacts"] = four / solves;
  state.counters["fixed_forces"] = fixed / solves;
  state.counters["rounds"] = rounds / solves;
}
BENCHMARK(BM_CarryQp)->Arg(1)->Arg(0)->UseManualTime()->Unit(benchmark::kMicrosecond);

// The reduced QP's solution against eq. (18)'s on every recorded input (not a timing):
// max_rel_diff = max over cycles of ‖x_reduced − x_full‖∞ / (1 + ‖x_full‖∞) over q̈, q̈_o, λ, τ;
// max_rel_diff_whole: the reduced QP (solved with its idle forces taken out) against the same
// assembled problem solved whole by a second, warm solver, on [λ, q̈, q̈_o].
void BM_CarryQpAgreement(benchmark::State& state) {
  const Recording& rec = carry_recording();
  cw::WholeBodyQp reduced(rec.sizes), full(rec.sizes);
  std::unique_ptr<corniche::qp::Solver> whole;
  double worst = 0.0, worst_whole = 0.0;
  for (auto _ : state) {
    for (const cw::WholeBodyInput& in : rec.inputs) {
      reduced.input() = in;
      reduced.input().eliminate_torques = true;
      full.input() = in;
      full.input().eliminate_torques = false;
      if (reduced.solve().status != corniche::qp::Status::Optimal ||
          full.solve().status != corniche::qp::Status::Optimal) {
        state.SkipWithError("a solve failed");
        return;
      }
      const auto& a = reduced.x();
      const auto& b = full.x();
      const int n = full.layout().n();
      worst = std::max(worst, (a.head(n) - b.head(n)).lpNorm<Eigen::Infinity>() /
                                  (1.0 + b.head(n).lpNorm<Eigen::Infinity>()));
      const corniche::qp::Problem& p = reduced.problem();
      if (!whole) {  // sized for the largest reduced problem of these sizes
        const cw::WholeBodySizes& z = rec.sizes;
        corniche::qp::Dimensions d;
        d.n = z.max_contacts * z.max_generators + z.nv + 6;
        d.n_eq = 12 + 6 * z.max_contacts;
        d.n_ineq = z.nv - 6 + z.max_dampers;
        whole = std::make_unique<corniche::qp::Solver>(d);
      }
      if (whole->solve(p).status != corniche::qp::Status::Optimal) {
        state.SkipWithError("the whole reduced problem failed");
        return;
      }
      const cw::VariableLayout& L = reduced.layout();
      Eigen::VectorXd y(p.dimensions().n);
      y.head(L.n_lambda) = a.segment(L.lambda(), L.n_lambda);
      y.tail(L.n_accel()) = a.head(L.n_accel());
      const auto w = whole->x();
      worst_whole = std::max(
          worst_whole, (y - w).lpNorm<Eigen::Infinity>() / (1.0 + w.lpNorm<Eigen::Infinity>()));
    }
  }
  state.counters["max_rel_diff"] = worst;
  state.counters["max_rel_diff_whole"] = worst_whole;
}
BENCHMARK(BM_CarryQpAgreement)->Iterations(1)->Unit(benchmark::kMillisecond);

// One pass over the default recording (400 cycles), for instruction counts:
//   valgrind --tool=callgrind --toggle-collect='corniche::wholebody::WholeBodyQp::solve()'
//     carry_qp_bench --benchmark_filter=CarryQpPass/1
void BM_CarryQpPass(benchmark::State& state) {
  BM_CarryQp(state);
}
BENCHMARK(BM_CarryQpPass)
    ->Arg(1)
    ->Arg(0)
    ->Iterations(400)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
